//! Airframes: each layout's effectiveness matrix against one derived by hand,
//! the paper's hexarotor against eq. 9/10, the `[airframe]` section's checks,
//! and the plant flying an airframe.

use hexadob_control::mixer::effectiveness as mixer_effectiveness;
use hexadob_control::RotorGeometry;
use hexadob_sim::airframe::{
    effectiveness, flight_mixer_geometry, paper_hexa, rotor_moments_b_nm, AirframeSettings, Layout,
    Rotor, RotorSpec, MAX_ROTORS,
};
use hexadob_sim::vehicle::{attitude_input_rad2_s2, VehicleParams};
use hexadob_sim::{Scenario, Simulation};
use nalgebra::{Matrix6xX, Vector3};

const EPS: f64 = f64::EPSILON;

/// Per unit arm, by hand: (x, y) of each rotor and its spin (+1 counter-clockwise).
/// Roll lever = −y, pitch lever = +x for thrust up (r × (0, 0, −1) = (−y, x, 0)).
fn hand_layout(layout: Layout) -> Vec<(f64, f64, f64)> {
    let h = 0.866_025_403_784_438_6; // √3/2
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let (c, s) = (0.923_879_532_511_286_7, 0.382_683_432_365_089_8); // cos, sin 22.5°
    match layout {
        // Eq. 9: rotors 2, 5 on the y-axis; 1, 3, 4, 6 at x = ±d√3/2, y = ±d/2.
        Layout::PaperHexa => vec![
            (h, 0.5, 1.0),
            (0.0, 1.0, -1.0),
            (-h, 0.5, 1.0),
            (-h, -0.5, -1.0),
            (0.0, -1.0, 1.0),
            (h, -0.5, -1.0),
        ],
        // PX4 6001_hexa_x: (0, .5) CW, (0, -.5) CCW, (.43, -.25) CW, (-.43, .25) CCW,
        // (.43, .25) CCW, (-.43, -.25) CW.
        Layout::HexaX => vec![
            (0.0, 1.0, -1.0),
            (0.0, -1.0, 1.0),
            (h, -0.5, -1.0),
            (-h, 0.5, 1.0),
            (h, 0.5, 1.0),
            (-h, -0.5, -1.0),
        ],
        Layout::HexaPlus => vec![
            (1.0, 0.0, -1.0),
            (-1.0, 0.0, 1.0),
            (-0.5, -h, -1.0),
            (0.5, h, 1.0),
            (0.5, -h, 1.0),
            (-0.5, h, -1.0),
        ],
        // PX4 4001_quad_x: (.15, .15) CCW, (-.15, -.15) CCW, (.15, -.15) CW, (-.15, .15) CW.
        Layout::QuadX => vec![(q, q, 1.0), (-q, -q, 1.0), (q, -q, -1.0), (-q, q, -1.0)],
        Layout::QuadPlus => vec![
            (0.0, 1.0, 1.0),
            (0.0, -1.0, 1.0),
            (1.0, 0.0, -1.0),
            (-1.0, 0.0, -1.0),
        ],
        Layout::OctaX => vec![
            (c, s, -1.0),
            (-c, -s, -1.0),
            (s, c, 1.0),
            (-c, s, 1.0),
            (c, -s, 1.0),
            (-s, -c, 1.0),
            (s, -c, -1.0),
            (-s, c, -1.0),
        ],
        Layout::OctaPlus => vec![
            (1.0, 0.0, -1.0),
            (-1.0, 0.0, -1.0),
            (q, q, 1.0),
            (-q, q, 1.0),
            (q, -q, 1.0),
            (-q, -q, 1.0),
            (0.0, -1.0, -1.0),
            (0.0, 1.0, -1.0),
        ],
        Layout::CoaxHexa => vec![
            (1.0, 0.0, -1.0),
            (1.0, 0.0, 1.0),
            (-0.5, h, -1.0),
            (-0.5, h, 1.0),
            (-0.5, -h, -1.0),
            (-0.5, -h, 1.0),
        ],
        Layout::Y6 => vec![
            (0.5, h, -1.0),
            (0.5, h, 1.0),
            (-1.0, 0.0, -1.0),
            (-1.0, 0.0, 1.0),
            (0.5, -h, -1.0),
            (0.5, -h, 1.0),
        ],
    }
}

fn layout(layout: Layout, arm_m: f64, ct: f64, km: f64) -> AirframeSettings {
    AirframeSettings {
        layout: Some(layout),
        arm_m: Some(arm_m),
        thrust_coeff_n_s2: Some(ct),
        moment_ratio_m: Some(km),
        ..AirframeSettings::default()
    }
}

fn assert_close(got: &Matrix6xX<f64>, want: &Matrix6xX<f64>, rel: f64, what: &str) {
    assert_eq!(got.shape(), want.shape(), "{what}");
    let scale = want.amax();
    for (g, w) in got.iter().zip(want.iter()) {
        assert!(
            (g - w).abs() <= rel * scale,
            "{what}: got\n{got}\nwant\n{want}"
        );
    }
}

#[test]
fn every_layout_matches_its_hand_derived_matrix() {
    let (d, ct, km) = (0.3, 7.0e-6, 0.016);
    let vehicle = VehicleParams::table1();
    for l in Layout::ALL {
        let hand = hand_layout(l);
        let mut want = Matrix6xX::zeros(hand.len());
        for (i, &(x, y, spin)) in hand.iter().enumerate() {
            // [c_T (r × a) − c_T k_M a; c_T a] with a = (0, 0, −1).
            want[(0, i)] = -ct * d * y;
            want[(1, i)] = ct * d * x;
            want[(2, i)] = ct * km * spin;
            want[(5, i)] = -ct;
        }
        let got = effectiveness(&layout(l, d, ct, km).rotors(&vehicle));
        assert_close(&got, &want, 4.0 * EPS, l.name());
        assert_eq!(
            layout(l, d, ct, km).rotor_count(),
            hand.len(),
            "{}",
            l.name()
        );
    }
}

#[test]
fn layout_positions_are_exact_where_the_numbers_are() {
    // √3/2, 1/2, 1/√2, 0 and 1 exactly as the constants (no sin/cos rounding:
    // a rotor on an axis has exactly 0 in the other); 22.5° within an ulp.
    for l in Layout::ALL {
        let got = l.unit_rotors();
        let hand = hand_layout(l);
        assert_eq!(got.len(), hand.len());
        for (i, (([x, y], spin), &(hx, hy, hs))) in got.iter().zip(&hand).enumerate() {
            let tol = if matches!(l, Layout::OctaX) {
                2.0 * EPS
            } else {
                0.0
            };
            assert!(
                (x - hx).abs() <= tol && (y - hy).abs() <= tol && *spin == hs,
                "{} rotor {}: ({x}, {y}, {spin}) vs ({hx}, {hy}, {hs})",
                l.name(),
                i + 1
            );
        }
    }
}

#[test]
fn layouts_are_balanced_and_have_full_rank_in_roll_pitch_yaw_thrust() {
    let vehicle = VehicleParams::table1();
    for l in Layout::ALL {
        let e = effectiveness(&layout(l, 0.25, 1.0, 0.05).rotors(&vehicle));
        // Equal speeds: no moment (hover is trimmed with every rotor alike).
        let ones = vec![1.0; e.ncols()];
        assert!(rotor_moments_b_nm(&e, &ones).amax() < 1e-15, "{}", l.name());
        let rows = e.select_rows(&[0, 1, 2, 5]);
        assert_eq!(rows.rank(1e-9), 4, "{}", l.name());
    }
}

#[test]
fn paper_hexa_reproduces_eq9_and_the_flight_codes_eq10() {
    let v = VehicleParams::table1();
    let e = effectiveness(&paper_hexa(&v));
    let m = mixer_effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
    let (d, b, k) = (v.arm_m, v.thrust_coeff_n_s2, v.torque_coeff_nm_s2);
    for i in 0..6 {
        let mut w = [0.0; 6];
        w[i] = 1.0;
        let tau = v.rotor_torques_b_nm(&w);
        let u = attitude_input_rad2_s2(&w);
        for j in 0..3 {
            // Eq. 9 in N·m: the same numbers to within the rounding of b·d·(√3/2)
            // in another order (2 ulp); zeros exactly.
            assert!(
                (e[(j, i)] - tau[j]).abs() <= 2.0 * EPS * tau[j].abs(),
                "rotor {}, row {j}: {} vs eq. 9 {}",
                i + 1,
                e[(j, i)],
                tau[j]
            );
            assert_eq!(e[(j, i)] == 0.0, tau[j] == 0.0);
            // Eq. 10 (rad²/s² units): E divided by d·b (roll, pitch) and k (yaw).
            let scale = if j < 2 { d * b } else { k };
            assert!((e[(j, i)] / scale - u[j]).abs() <= 4.0 * EPS, "eq. 10");
            assert!(
                (e[(j, i)] / scale - m[(j + 1, i)]).abs() <= 4.0 * EPS,
                "mixer"
            );
        }
        assert_eq!(e[(5, i)], -b);
        assert_eq!((e[(3, i)], e[(4, i)]), (0.0, 0.0));
    }
    // The flight mixer's geometry recovered from the paper's airframe is eq. 9's.
    let g = flight_mixer_geometry(&layout(Layout::PaperHexa, d, b, k / b), &v).unwrap();
    let m2 = mixer_effectiveness(&g);
    assert!((m2 - m).amax() <= 4.0 * EPS, "{m2} vs {m}");
}

#[test]
fn a_tilted_offset_rotor_follows_px4s_formula_by_hand() {
    // r = (0.1, -0.2, 0.05), a = (1, 0, -1)/√2 (normalised from (2, 0, -2)), c_T = 2, k_M = -0.03.
    let spec = AirframeSettings {
        rotor: vec![RotorSpec {
            position_m: [0.1, -0.2, 0.05],
            axis: [2.0, 0.0, -2.0],
            thrust_coeff_n_s2: Some(2.0),
            moment_ratio_m: -0.03,
        }],
        ..AirframeSettings::default()
    };
    spec.validate().unwrap();
    let e = effectiveness(&spec.rotors(&VehicleParams::table1()));
    let s = std::f64::consts::FRAC_1_SQRT_2;
    // r × a = (ry·az − rz·ay, rz·ax − rx·az, rx·ay − ry·ax)
    //       = ((-0.2)(-s) − 0, 0.05 s + 0.1 s, 0 + 0.2 s) = (0.2 s, 0.15 s, 0.2 s).
    let want = [
        2.0 * 0.2 * s - 2.0 * -0.03 * s,
        2.0 * 0.15 * s,
        2.0 * 0.2 * s - 2.0 * -0.03 * -s,
        2.0 * s,
        0.0,
        -2.0 * s,
    ];
    for (j, w) in want.iter().enumerate() {
        assert!(
            (e[(j, 0)] - w).abs() < 1e-15,
            "row {j}: {} vs {w}",
            e[(j, 0)]
        );
    }
}

#[test]
fn rotor_moments_are_the_moment_rows_times_the_speeds() {
    let e = effectiveness(&paper_hexa(&VehicleParams::table1()));
    let w = [1.0e6, 2.0e6, 3.0e6, 4.0e6, 5.0e6, 6.5e6];
    let want = e.fixed_rows::<3>(0) * nalgebra::DVector::from_column_slice(&w);
    let got = rotor_moments_b_nm(&e, &w);
    assert!(
        (got - want).amax() <= 1e-15 * want.amax(),
        "{got} vs {want}"
    );
    assert!(got.amax() > 0.0);
}

#[test]
fn scaled_rotors_scale_arm_thrust_and_reaction_torque() {
    let r = Rotor {
        position_m: Vector3::new(0.2, -0.1, 0.0),
        axis: Vector3::new(0.0, 0.0, -1.0),
        thrust_coeff_n_s2: 3.0,
        moment_ratio_m: 0.02,
    };
    let s = r.scaled(1.5, 2.0, 0.5);
    assert_eq!(s.position_m, Vector3::new(0.2 * 1.5, -0.1 * 1.5, 0.0));
    assert_eq!(s.thrust_coeff_n_s2, 6.0);
    // k = c_T·k_M scales by torque_coeff: 6 · k_M' = 0.5 · 3 · 0.02.
    assert!((s.thrust_coeff_n_s2 * s.moment_ratio_m - 0.5 * 3.0 * 0.02).abs() < 1e-17);
    assert_eq!(s.axis, r.axis);
}

fn parse_err(toml_text: &str) -> String {
    let text = format!("[actuators]\nmodel = \"rotors\"\n{toml_text}");
    Scenario::from_toml_str(&text)
        .expect_err("refused")
        .to_string()
}

#[test]
fn the_section_refuses_what_it_cannot_use_naming_field_and_reason() {
    let cases: &[(&str, &str)] = &[
        (
            "[[airframe.rotor]]\nposition_m = [inf, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].position_m[0] must be finite",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\naxis = [nan, 0.0, -1.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].axis[0] must be finite",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\naxis = [1e-6, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].axis must be a direction",
        ),
        ("[airframe]\nlayout = \"hexa-x\"\narm_m = 0.2\ncolour = 1\n", "colour"),
        ("[airframe]\nlayout = \"hexa-y\"\narm_m = 0.2\n", "hexa-y"),
        ("[airframe]\nlayout = \"hexa-x\"\n", "airframe.arm_m is required"),
        ("[airframe]\nlayout = \"hexa-x\"\narm_m = -0.2\n", "airframe.arm_m"),
        ("[airframe]\nlayout = \"hexa-x\"\narm_m = 101.0\n", "at most 100"),
        (
            "[airframe]\nlayout = \"hexa-x\"\narm_m = 0.2\nthrust_coeff_n_s2 = 0.0\n",
            "airframe.thrust_coeff_n_s2",
        ),
        (
            "[airframe]\nlayout = \"hexa-x\"\narm_m = 0.2\nmoment_ratio_m = -0.01\n",
            "airframe.moment_ratio_m",
        ),
        (
            "[airframe]\nlayout = \"hexa-x\"\narm_m = 0.2\n[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor cannot be given with airframe.layout",
        ),
        ("[airframe]\narm_m = 0.2\n", "airframe.arm_m belongs to a layout"),
        ("[airframe]\n", "needs a layout"),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0]\nmoment_ratio_m = 0.01\n",
            "expected exactly 3 entries, got 2",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "expected exactly 3 entries, got 4",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\naxis = [0.0, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].axis must be a direction",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\nmoment_ratio_m = 2.0\n",
            "airframe.rotor[0].moment_ratio_m",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [200.0, 0.0, 0.0]\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].position_m is 200 m",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\nthrust_coeff_n_s2 = -1.0\nmoment_ratio_m = 0.01\n",
            "airframe.rotor[0].thrust_coeff_n_s2",
        ),
        (
            "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\nmoment_ratio_m = 0.01\nspin = 1\n",
            "spin",
        ),
    ];
    for (text, needle) in cases {
        let e = parse_err(text);
        assert!(e.contains(needle), "{text}\n→ {e}\n(wanted {needle:?})");
    }
}

#[test]
fn the_limits_themselves_are_accepted() {
    let rotor = RotorSpec {
        position_m: [100.0, 0.0, 0.0],
        axis: [2e-6, 0.0, 0.0],
        thrust_coeff_n_s2: None,
        moment_ratio_m: -1.0,
    };
    let list = AirframeSettings {
        rotor: vec![rotor; MAX_ROTORS],
        ..AirframeSettings::default()
    };
    list.validate().unwrap();
    assert_eq!(list.rotor_count(), MAX_ROTORS);
    layout(Layout::OctaX, 100.0, 1.0, 1.0).validate().unwrap();
}

#[test]
fn more_than_twelve_rotors_are_refused_with_the_limit() {
    let rotor = "[[airframe.rotor]]\nposition_m = [0.1, 0.0, 0.0]\nmoment_ratio_m = 0.01\n";
    let e = parse_err(&rotor.repeat(MAX_ROTORS + 1));
    assert!(e.contains("13 rotors") && e.contains("12"), "{e}");
}

#[test]
fn airframes_the_flight_mixer_cannot_fly_are_refused_and_the_others_accepted() {
    // Quad and octo airframes fly (tests/rotor_counts.rs); five rotors do not.
    let rotors = "[actuators]\nmodel = \"rotors\"\n";
    for l in [
        "[airframe]\nlayout = \"quad-x\"\narm_m = 0.125\n",
        "[airframe]\nlayout = \"octa-x\"\narm_m = 0.3\n",
    ] {
        Scenario::from_toml_str(&format!("{rotors}{l}")).unwrap();
    }
    let five: String = (0..5)
        .map(|i| {
            let (s, c) = (72.0_f64 * i as f64).to_radians().sin_cos();
            let km = if i % 2 == 0 { 1.5445e-3 } else { -1.5445e-3 };
            format!(
                "[[airframe.rotor]]\nposition_m = [{}, {}, 0.0]\nmoment_ratio_m = {km}\n",
                0.275 * c,
                0.275 * s
            )
        })
        .collect();
    let e = parse_err(&five);
    assert!(
        e.contains("has 5 rotors") && e.contains("4, 6 or 8 rotors"),
        "{e}"
    );
    let ideal = Scenario::from_toml_str("[airframe]\nlayout = \"hexa-x\"\narm_m = 0.275\n")
        .expect_err("ideal actuation")
        .to_string();
    assert!(ideal.contains("actuators.model = \"rotors\""), "{ideal}");
    // A quad whose four rotors spin one way: no yaw, rank 3, with the numbers.
    let same_spin: String = [45.0_f64, -135.0, -45.0, 135.0]
        .iter()
        .map(|a| {
            let (s, c) = a.to_radians().sin_cos();
            format!(
                "[[airframe.rotor]]\nposition_m = [{}, {}, 0.0]\nmoment_ratio_m = 1.5445e-3\n",
                0.125 * c,
                0.125 * s
            )
        })
        .collect();
    let e = parse_err(&same_spin);
    assert!(
        e.contains("airframe") && e.contains("rank 3 of 4") && e.contains("condition number"),
        "{e}"
    );
    // What the six-rotor parametrisation refused, the matrix takes: another
    // thrust coefficient, another moment ratio, a tilted rotor, a rotor on
    // the centre line (its column still adds thrust and yaw).
    for extra in [
        "thrust_coeff_n_s2 = 2.87e-7\n",
        "moment_ratio_m = 1.547e-3\n",
    ] {
        Scenario::from_toml_str(&format!(
            "{rotors}[airframe]\nlayout = \"hexa-x\"\narm_m = 0.275\n{extra}"
        ))
        .unwrap();
    }
    let six = |first: &str| {
        let mut t = String::new();
        t.push_str(first);
        for ang in [60.0_f64, 120.0, 180.0, 240.0, 300.0] {
            let (s, c) = ang.to_radians().sin_cos();
            let km = if (ang / 60.0) as i32 % 2 == 0 {
                1.5445e-3
            } else {
                -1.5445e-3
            };
            t.push_str(&format!(
                "[[airframe.rotor]]\nposition_m = [{}, {}, 0.0]\nmoment_ratio_m = {km}\n",
                0.275 * c,
                0.275 * s
            ));
        }
        t
    };
    for first in [
        "[[airframe.rotor]]\nposition_m = [0.275, 0.0, 0.0]\naxis = [0.1, 0.0, -1.0]\nmoment_ratio_m = 1.5445e-3\n",
        "[[airframe.rotor]]\nposition_m = [0.0, 0.0, 0.1]\nmoment_ratio_m = 1.5445e-3\n",
        "[[airframe.rotor]]\nposition_m = [0.275, 0.0, 0.0]\nmoment_ratio_m = 1.5445e-3\n",
    ] {
        Scenario::from_toml_str(&format!("{rotors}{}", six(first))).unwrap();
    }
}

fn hover_rotors(airframe: &str, extra: &str) -> Scenario {
    Scenario::from_toml_str(&format!(
        "[actuators]\nmodel = \"rotors\"\nspeed_max_rad_s = 6000.0\n{airframe}\n{extra}\n\
         [simulation]\nduration_s = 2.0\ninitial_attitude_deg = [-1.0, 1.0, 0.0]\n"
    ))
    .unwrap()
}

#[test]
fn the_paper_layout_flies_as_the_built_in_paper_hexarotor() {
    let builtin = hover_rotors("", "");
    let layout = hover_rotors("[airframe]\nlayout = \"paper-hexa\"\narm_m = 0.275\n", "");
    let a = Simulation::new(&builtin, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    let b = Simulation::new(&layout, &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for j in 0..3 {
            assert!((x.eta_deg[j] - y.eta_deg[j]).abs() < 1e-9, "{x:?} vs {y:?}");
        }
        for j in 0..6 {
            assert!((x.rotor_speed_rad_s[j] - y.rotor_speed_rad_s[j]).abs() < 1e-6);
        }
    }
}

#[test]
fn a_hexa_x_is_flown_by_its_own_rotor_order() {
    // The same hexagon as eq. 9 but PX4's numbering: the plant and mixer both
    // follow the airframe, so the run settles like the paper's; rotor 1 of a
    // hexa-x sits on the right arm (y = +d), where eq. 9 has rotor 2.
    let s = hover_rotors("[airframe]\nlayout = \"hexa-x\"\narm_m = 0.275\n", "");
    let out = Simulation::new(&s, &[]).unwrap().run(true, |_| {}).unwrap();
    let paper = Simulation::new(&hover_rotors("", ""), &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    // Hexa-x rotor 1 ↔ paper rotor 2, 2 ↔ 5, 3 ↔ 6, 4 ↔ 3, 5 ↔ 1, 6 ↔ 4.
    let map = [1, 4, 5, 2, 0, 3];
    for (x, y) in out.samples.iter().zip(&paper.samples).skip(1) {
        for (i, &p) in map.iter().enumerate() {
            assert!(
                (x.rotor_speed_rad_s[i] - y.rotor_speed_rad_s[p]).abs() < 1e-6,
                "t = {}: rotor {} {} vs paper rotor {} {}",
                x.t_s,
                i + 1,
                x.rotor_speed_rad_s[i],
                p + 1,
                y.rotor_speed_rad_s[p]
            );
        }
    }
}

#[test]
fn the_true_airframe_takes_the_uncertainty_scales() {
    // Arm, b and k of the true vehicle scaled: the airframe's plant torques
    // are eq. 9 of the scaled vehicle, as without [airframe].
    let extra = "[uncertainty.vehicle]\narm = 1.2\nthrust_coeff = 0.9\ntorque_coeff = 1.3\n";
    let a = Simulation::new(&hover_rotors("", extra), &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    let b = Simulation::new(
        &hover_rotors(
            "[airframe]\nlayout = \"paper-hexa\"\narm_m = 0.275\n",
            extra,
        ),
        &[],
    )
    .unwrap()
    .run(true, |_| {})
    .unwrap();
    let worst = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| {
            (0..3)
                .map(|j| (x.eta_deg[j] - y.eta_deg[j]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
    // And the scales do change the run (the comparison is not vacuous).
    let nominal = Simulation::new(&hover_rotors("", ""), &[])
        .unwrap()
        .run(true, |_| {})
        .unwrap();
    let moved = a
        .samples
        .iter()
        .zip(&nominal.samples)
        .map(|(x, y)| {
            (0..3)
                .map(|j| (x.eta_deg[j] - y.eta_deg[j]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(moved > 1e3 * worst.max(1e-12), "{moved} vs {worst}");
}

#[test]
fn the_section_survives_writing_the_scenario_back() {
    let s = hover_rotors("[airframe]\nlayout = \"hexa-plus\"\narm_m = 0.3\n", "");
    let text = s.to_toml_string().unwrap();
    assert!(text.contains("layout = \"hexa-plus\""), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    let none = hover_rotors("", "");
    assert!(!none.to_toml_string().unwrap().contains("airframe"));
}

#[test]
fn each_layout_is_named_as_the_scenario_file_spells_it() {
    #[derive(serde::Deserialize)]
    struct One {
        layout: Layout,
    }
    let names = [
        "paper-hexa",
        "hexa-x",
        "hexa-plus",
        "quad-x",
        "quad-plus",
        "octa-x",
        "octa-plus",
        "coax-hexa",
        "y6",
    ];
    for (l, name) in Layout::ALL.iter().zip(names) {
        assert_eq!(l.name(), name);
        let parsed: One = toml::from_str(&format!("layout = \"{name}\"")).unwrap();
        assert_eq!(parsed.layout, *l);
    }
}
