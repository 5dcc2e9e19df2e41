//! PX4 geometry: PX4's own hexa-X and quad-X airframe files, a QGroundControl
//! export, PX4's defaults, and files that cannot be used.

use hexadob_sim::airframe::{effectiveness, AirframeSettings, Layout};
use hexadob_sim::px4_params::{
    airframe_toml, read_px4_params, Px4Format, Px4ParamsError, MAX_PX4_PARAMS_BYTES,
};
use hexadob_sim::vehicle::VehicleParams;
use hexadob_sim::Scenario;
use nalgebra::Matrix6xX;

// The geometry lines of data/px4/ are copied from PX4-Autopilot
// (https://github.com/PX4/PX4-Autopilot, ROMFS/px4fmu_common/init.d/airframes/
// 4001_quad_x and 6001_hexa_x), Copyright (c) PX4 Development Team,
// BSD-3-Clause licence (data/px4/README.md).
const PX4_4001_QUAD_X: &str = include_str!("data/px4/4001_quad_x");

const PX4_6001_HEXA_X: &str = include_str!("data/px4/6001_hexa_x");

/// E of thrust-up rotors at (x, y) with CT and KM, by hand: column
/// [−CT·y, CT·x, CT·KM, 0, 0, −CT].
fn by_hand(rotors: &[(f64, f64, f64)], ct: f64) -> Matrix6xX<f64> {
    let mut e = Matrix6xX::zeros(rotors.len());
    for (i, &(x, y, km)) in rotors.iter().enumerate() {
        e[(0, i)] = -ct * y;
        e[(1, i)] = ct * x;
        e[(2, i)] = ct * km;
        e[(5, i)] = -ct;
    }
    e
}

fn assert_matrix(got: &Matrix6xX<f64>, want: &Matrix6xX<f64>, tol: f64) {
    assert_eq!(got.shape(), want.shape());
    assert!((got - want).amax() <= tol, "got\n{got}\nwant\n{want}");
}

#[test]
fn px4s_quad_x_file_gives_its_matrix_and_the_quad_x_layout() {
    let g = read_px4_params(PX4_4001_QUAD_X).unwrap();
    assert_eq!(g.format, Px4Format::AirframeScript);
    assert_eq!(g.rotors.len(), 4);
    // CT = 6.5 and KM = 0.05 are PX4's defaults for what the file leaves out.
    let want = by_hand(
        &[
            (0.15, 0.15, 0.05),
            (-0.15, -0.15, 0.05),
            (0.15, -0.15, -0.05),
            (-0.15, 0.15, -0.05),
        ],
        6.5,
    );
    assert_matrix(&g.effectiveness(), &want, 1e-15);
    assert!(g.defaults_used.contains(&"CA_ROTOR0_CT".to_owned()));
    assert!(g.defaults_used.contains(&"CA_ROTOR1_KM".to_owned()));
    assert!(!g.defaults_used.contains(&"CA_ROTOR2_KM".to_owned()));
    // The quad-x layout of the same arm (0.15·√2) and coefficients.
    let layout = AirframeSettings {
        layout: Some(Layout::QuadX),
        arm_m: Some(0.15 * std::f64::consts::SQRT_2),
        thrust_coeff_n_s2: Some(6.5),
        moment_ratio_m: Some(0.05),
        ..AirframeSettings::default()
    };
    let e = effectiveness(&layout.rotors(&VehicleParams::table1()));
    assert_matrix(&e, &want, 1e-14);
}

#[test]
fn px4s_hexa_x_file_gives_its_matrix_and_the_hexa_x_layout() {
    let g = read_px4_params(PX4_6001_HEXA_X).unwrap();
    assert_eq!(g.rotors.len(), 6);
    let want = by_hand(
        &[
            (0.0, 0.5, -0.05),
            (0.0, -0.5, 0.05),
            (0.43, -0.25, -0.05),
            (-0.43, 0.25, 0.05),
            (0.43, 0.25, 0.05),
            (-0.43, -0.25, -0.05),
        ],
        6.5,
    );
    assert_matrix(&g.effectiveness(), &want, 1e-15);
    // PX4 rounds 0.5·√3/2 = 0.4330 to 0.43: the hexa-x layout of arm 0.5 agrees
    // within that rounding, column by column (the same rotor numbering).
    let layout = AirframeSettings {
        layout: Some(Layout::HexaX),
        arm_m: Some(0.5),
        thrust_coeff_n_s2: Some(6.5),
        moment_ratio_m: Some(0.05),
        ..AirframeSettings::default()
    };
    let e = effectiveness(&layout.rotors(&VehicleParams::table1()));
    assert_matrix(&e, &want, 6.5 * 0.0031);
}

#[test]
fn the_section_to_paste_is_a_valid_airframe_in_si_units() {
    let g = read_px4_params(PX4_6001_HEXA_X).unwrap();
    let v = VehicleParams::table1();
    let af = g.airframe_settings(Some(v.thrust_coeff_n_s2));
    let text = airframe_toml(&af).unwrap();
    assert!(text.contains("[[airframe.rotor]]"), "{text}");
    assert_eq!(text.matches("[[airframe.rotor]]").count(), 6);
    // Pasted into a scenario with rotors, it parses and gives the file's
    // matrix scaled to SI: b/CT on every entry.
    let scenario = Scenario::from_toml_str(&format!("[actuators]\nmodel = \"rotors\"\n{text}"));
    // Its yaw moments are b·0.05, not the vehicle's k: the mixer's matrix
    // takes them as they are (its yaw row is E's over k, eq. 11's V keeps k).
    let scenario = scenario.expect("KM 0.05 is an airframe the mixer can fly");
    assert_eq!(scenario.airframe.as_ref().map(|a| a.rotor.len()), Some(6));
    let parsed: AirframeSettings = af.clone();
    let si = effectiveness(&parsed.rotors(&v));
    let px4 = g.effectiveness();
    assert_matrix(&si, &(px4 * (v.thrust_coeff_n_s2 / 6.5)), 1e-20);
    // Without an SI scale the rotors take [vehicle]'s b.
    let plain = g.airframe_settings(None);
    assert!(plain.rotor.iter().all(|r| r.thrust_coeff_n_s2.is_none()));
    assert!(!airframe_toml(&plain).unwrap().contains("thrust_coeff_n_s2"));
}

#[test]
fn a_qgroundcontrol_export_is_read_and_set_outranks_set_default() {
    let qgc = "# Onboard parameters for Vehicle 1\n#\n# Vehicle-Id Component-Id Name Value Type\n\
               1\t1\tCA_ROTOR_COUNT\t4\t6\n\
               1\t1\tCA_ROTOR0_PX\t0.150000\t9\n1\t1\tCA_ROTOR0_PY\t0.150000\t9\n\
               1\t1\tCA_ROTOR1_PX\t-0.150000\t9\n1\t1\tCA_ROTOR1_PY\t-0.150000\t9\n\
               1\t1\tCA_ROTOR2_PX\t0.150000\t9\n1\t1\tCA_ROTOR2_PY\t-0.150000\t9\n\
               1\t1\tCA_ROTOR2_KM\t-0.050000\t9\n1\t1\tCA_ROTOR3_PX\t-0.150000\t9\n\
               1\t1\tCA_ROTOR3_PY\t0.150000\t9\n1\t1\tCA_ROTOR3_KM\t-0.050000\t9\n\
               1\t1\tMC_ROLL_P\t6.500000\t9\n";
    let g = read_px4_params(qgc).unwrap();
    assert_eq!(g.format, Px4Format::QgcParams);
    let script = read_px4_params(PX4_4001_QUAD_X).unwrap();
    assert_eq!(g.effectiveness(), script.effectiveness());
    // `param set` wins over `param set-default` before or after it.
    let text = format!(
        "param set CA_ROTOR0_CT 5.0\n{PX4_4001_QUAD_X}param set-default CA_ROTOR0_CT 9.0\n\
         param set CA_ROTOR1_CT 4.0\nparam set CA_ROTOR1_CT 3.0 # later set wins\n"
    );
    let g = read_px4_params(&text).unwrap();
    assert_eq!(g.rotors[0].ct, 5.0);
    assert_eq!(g.rotors[1].ct, 3.0);
    assert_eq!(g.rotors[2].ct, 6.5);
    assert!(!g.equal_thrust_coefficients());
    assert!(script.equal_thrust_coefficients());
    // The SI scale follows each rotor's CT relative to rotor 0's.
    let af = g.airframe_settings(Some(1.0e-6));
    assert_eq!(af.rotor[1].thrust_coeff_n_s2, Some(1.0e-6 * (3.0 / 5.0)));
}

#[test]
fn axes_are_read_and_normalised_like_px4() {
    let text = "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PX 1.0\n\
                param set CA_ROTOR0_AX 0.0\nparam set CA_ROTOR0_AY 3.0\nparam set CA_ROTOR0_AZ -4.0\n";
    let g = read_px4_params(text).unwrap();
    assert_eq!(g.rotors[0].axis, [0.0, 3.0, -4.0]);
    let e = g.effectiveness();
    // a = (0, 0.6, -0.8); r × a = (0·(-0.8) − 0·0.6, 0·0 − 1·(-0.8), 1·0.6 − 0) = (0, 0.8, 0.6);
    // moment = CT·(r × a) − CT·KM·a.
    let want = [
        6.5 * 0.0 - 6.5 * 0.05 * 0.0,
        6.5 * 0.8 - 6.5 * 0.05 * 0.6,
        6.5 * 0.6 - 6.5 * 0.05 * -0.8,
        0.0,
        6.5 * 0.6,
        6.5 * -0.8,
    ];
    for (j, w) in want.iter().enumerate() {
        assert!(
            (e[(j, 0)] - w).abs() < 1e-14,
            "row {j}: {} vs {w}",
            e[(j, 0)]
        );
    }
}

fn err(text: &str) -> Px4ParamsError {
    read_px4_params(text).expect_err("refused")
}

#[test]
fn files_that_cannot_be_used_are_refused_naming_the_line_and_parameter() {
    let cases: &[(&str, &str)] = &[
        (
            "param\nparam set\n",
            "line 2: `param set` needs a name and a value",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_AX 1e-6\nparam set CA_ROTOR0_AZ 0\n",
            "CA_ROTOR0_AX/AY/AZ: give an axis of zero length",
        ),
        (
            "param set-default CA_ROTOR0_PX 0.1\n",
            "CA_ROTOR_COUNT: is not set",
        ),
        (
            "param set CA_ROTOR_COUNT 0\n",
            "line 1: CA_ROTOR_COUNT: must be a whole number from 1 to 12, got 0",
        ),
        ("param set CA_ROTOR_COUNT 13\n", "got 13"),
        ("param set CA_ROTOR_COUNT 2.5\n", "got 2.5"),
        (
            "param set CA_ROTOR_COUNT four\n",
            "line 1: CA_ROTOR_COUNT: \"four\" is not a finite number",
        ),
        (
            "param set CA_ROTOR_COUNT 1\n\nparam set CA_ROTOR0_PX abc\n",
            "line 3: CA_ROTOR0_PX: \"abc\" is not a finite number",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PX inf\n",
            "line 2: CA_ROTOR0_PX: \"inf\" is not a finite number",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR12_PX 0.1\n",
            "line 2: CA_ROTOR12_PX: rotor index 12 is beyond PX4's 12 rotors",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PX 150\n",
            "line 2: CA_ROTOR0_PX: 150 is outside PX4's range [-100, 100]",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_KM 1.5\n",
            "CA_ROTOR0_KM: 1.5 is outside",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_CT 0\n",
            "line 2: CA_ROTOR0_CT: is 0",
        ),
        (
            "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_AZ 0\n",
            "CA_ROTOR0_AX/AY/AZ: give an axis of zero length",
        ),
        (
            "param set CA_ROTOR_COUNT\n",
            "line 1: `param set` needs a name and a value",
        ),
        (
            "param set CA_ROTOR_COUNT 4 extra\n",
            "line 1: CA_ROTOR_COUNT: unexpected text after the value",
        ),
        (
            "1\t1\tCA_ROTOR_COUNT\t4\t6\n1\t1\tCA_ROTOR0_PX\n",
            "line 2: expected 5 tab-separated fields",
        ),
    ];
    for (text, needle) in cases {
        let e = err(text).to_string();
        assert!(e.contains(needle), "{text:?}\n→ {e}\n(wanted {needle:?})");
    }
    let huge = "#".repeat(MAX_PX4_PARAMS_BYTES + 1);
    assert!(matches!(err(&huge), Px4ParamsError::TooLarge { .. }));
    // Exactly at the limit the file is read (and lacks CA_ROTOR_COUNT).
    assert!(matches!(
        err(&"#".repeat(MAX_PX4_PARAMS_BYTES)),
        Px4ParamsError::Geometry { .. }
    ));
    // Rotors beyond the count and other parameters are ignored, as PX4 does.
    let g = read_px4_params(&format!(
        "{PX4_4001_QUAD_X}param set CA_ROTOR7_PX 0.1\nparam set CA_ROTOR0_TILT 1\n"
    ))
    .unwrap();
    assert_eq!(g.rotors.len(), 4);
    // A script whose comment holds a tab is still a script; twelve rotors are PX4's most.
    let g = read_px4_params("#\tcomment\nparam set CA_ROTOR_COUNT 12\n").unwrap();
    assert_eq!(g.format, Px4Format::AirframeScript);
    assert_eq!(g.rotors.len(), 12);
    let g = read_px4_params("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_AX 2e-6\nparam set CA_ROTOR0_AZ 0\nparam set CA_ROTOR0_KM 1\n").unwrap();
    assert_eq!((g.rotors[0].axis, g.rotors[0].km), ([2e-6, 0.0, 0.0], 1.0));
}
