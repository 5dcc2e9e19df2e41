//! The tuned design beside the literal one (`hexadob_study::tuning`,
//! `presets/tuned-*.toml`): Bryson's rule for the LQR weights, the Remark 10
//! observer sweep, and what the observer buys on the tuned presets.

use hexadob_control::mixer::effectiveness;
use hexadob_control::{Mixer, MixerLimits, RotorGeometry};
use hexadob_sim::scenario::{ActuatorModel, ControllerKind, ReferenceKind};
use hexadob_sim::{ControllerDesign, Metrics, Scenario, SimError, Simulation, VehicleParams};
use hexadob_study::tuning::{
    axis_closed_loop_poles, bryson_weights, hexarotor_pseudo_inverse, hover_headroom_rad2_s2,
    max_axis_input_rad2_s2, remark10_sweep, remark10_sweep_with, remark10_tune_each, shortened,
    BrysonSpec, GGrid, StopReason, StopRule, SweepRow, SweepTarget,
};
use nalgebra::{Complex, Matrix4, Vector3, Vector4};

const CASE2_HOVER: &str = include_str!("../presets/tuned-case2-hover.toml");
const CASE3_HOVER: &str = include_str!("../presets/tuned-case3-hover.toml");
const CASE2_AGGRESSIVE: &str = include_str!("../presets/tuned-case2-aggressive.toml");
const CASE3_AGGRESSIVE: &str = include_str!("../presets/tuned-case3-aggressive.toml");
const PAPER_CASE3_HOVER: &str = include_str!("../presets/paper-case3-hover.toml");

const PRESETS: [(&str, &str); 4] = [
    ("tuned-case2-hover", CASE2_HOVER),
    ("tuned-case3-hover", CASE3_HOVER),
    ("tuned-case2-aggressive", CASE2_AGGRESSIVE),
    ("tuned-case3-aggressive", CASE3_AGGRESSIVE),
];

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text).expect("preset parses")
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// The sweep the preset headers document: grid 0.5·2^(k/2) up to 128 rad/s.
fn documented_grid() -> GGrid {
    GGrid::Geometric {
        start: 0.5,
        steps_per_doubling: 2,
        max: 128.0,
    }
}

#[test]
fn bryson_weights_follow_the_formula() {
    let v = VehicleParams::table1();
    let spec = BrysonSpec::project_tuned();
    let hover_sq = v.mass_kg * v.gravity_m_s2 / (6.0 * v.thrust_coeff_n_s2);
    let headroom = (spec.rotor_speed_max_rad_s.powi(2) - hover_sq)
        .min(hover_sq - spec.rotor_speed_min_rad_s.powi(2));
    assert!(rel_close(
        hover_headroom_rad2_s2(&spec, &v).unwrap(),
        headroom,
        1e-14
    ));
    // Largest |M+| per column: 1/3 (roll, rotors 2 and 5), sqrt(3)/6 (pitch), 1/6 (yaw).
    let factors = [3.0, 2.0 * 3f64.sqrt(), 6.0];
    let u_max = max_axis_input_rad2_s2(&spec, &v).unwrap();
    let (q, r) = bryson_weights(&spec, &v).unwrap();
    for j in 0..3 {
        let expect_u = spec.authority_fraction * headroom * factors[j];
        assert!(rel_close(u_max[j], expect_u, 1e-12), "u_max[{j}]");
        assert!(
            rel_close(r[j], 1.0 / (expect_u * expect_u), 1e-12),
            "r[{j}]"
        );
        let e = spec.max_attitude_err_rad[j];
        assert!(rel_close(q[j], 1.0 / (e * e), 1e-14), "q[{j}]");
        let ed = spec.max_rate_err_rad_s[j];
        assert!(rel_close(q[3 + j], 1.0 / (ed * ed), 1e-14), "q[{}]", 3 + j);
        let i = spec.max_integral_rad_s[j];
        assert!(rel_close(q[6 + j], 1.0 / (i * i), 1e-14), "q[{}]", 6 + j);
    }
    // When the top of the range binds, the headroom is the upper one.
    let tight = BrysonSpec {
        rotor_speed_max_rad_s: 3300.0,
        ..spec
    };
    assert!(rel_close(
        hover_headroom_rad2_s2(&tight, &v).unwrap(),
        3300f64.powi(2) - hover_sq,
        1e-14
    ));
    // Doubling every acceptable size quarters Q; doubling the authority quarters r.
    let loose = BrysonSpec {
        max_attitude_err_rad: spec.max_attitude_err_rad.map(|x| 2.0 * x),
        max_rate_err_rad_s: spec.max_rate_err_rad_s.map(|x| 2.0 * x),
        max_integral_rad_s: spec.max_integral_rad_s.map(|x| 2.0 * x),
        authority_fraction: 2.0 * spec.authority_fraction,
        ..spec
    };
    let (q2, r2) = bryson_weights(&loose, &v).unwrap();
    for i in 0..9 {
        assert!(rel_close(q2[i], q[i] / 4.0, 1e-14));
    }
    for j in 0..3 {
        assert!(rel_close(r2[j], r[j] / 4.0, 1e-12));
    }
}

#[test]
fn u_max_is_the_largest_input_the_mixer_delivers_around_hover() {
    let m = effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
    let pinv = hexarotor_pseudo_inverse();
    let d = Matrix4::from_diagonal(&Vector4::new(1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0));
    assert!((pinv - m.transpose() * d).abs().max() < 1e-15);
    assert!((m * pinv - Matrix4::identity()).abs().max() < 1e-14);

    // With f = 1 the rule's u_max is exactly where the mixer starts to clip.
    let v = VehicleParams::table1();
    let spec = BrysonSpec {
        authority_fraction: 1.0,
        ..BrysonSpec::project_tuned()
    };
    let u_max = max_axis_input_rad2_s2(&spec, &v).unwrap();
    let mixer = Mixer::new(
        &RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: spec.rotor_speed_min_rad_s,
            speed_max_rad_s: spec.rotor_speed_max_rad_s,
        },
    )
    .unwrap();
    let u_t = 6.0 * v.hover_rotor_speed_sq_rad2_s2();
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut u = Vector3::zeros();
            u[j] = sign * u_max[j] * (1.0 - 1e-9);
            let inside = mixer.allocate(u_t, &u);
            assert_eq!(inside.saturated_rotors, 0, "axis {j} just inside");
            assert!((inside.u - u).norm() <= 1e-6 * u.norm());
            u[j] = sign * u_max[j] * (1.0 + 1e-6);
            assert_ne!(
                mixer.allocate(u_t, &u).saturated_rotors,
                0,
                "axis {j} just outside"
            );
        }
    }
}

#[test]
fn bryson_spec_is_validated() {
    let v = VehicleParams::table1();
    let good = BrysonSpec::project_tuned();
    assert!(good.validate_for(&v).is_ok());
    let field = |spec: BrysonSpec| match bryson_weights(&spec, &v).unwrap_err() {
        SimError::InvalidParameter { field, .. } => field,
        e => panic!("unexpected {e}"),
    };
    assert_eq!(
        field(BrysonSpec {
            authority_fraction: 0.0,
            ..good
        }),
        "bryson.authority_fraction"
    );
    assert_eq!(
        field(BrysonSpec {
            authority_fraction: 1.5,
            ..good
        }),
        "bryson.authority_fraction"
    );
    assert_eq!(
        field(BrysonSpec {
            max_attitude_err_rad: [0.1, -0.1, 0.1],
            ..good
        }),
        "bryson.max_attitude_err_rad[1]"
    );
    assert_eq!(
        field(BrysonSpec {
            max_integral_rad_s: [0.1, 0.1, f64::NAN],
            ..good
        }),
        "bryson.max_integral_rad_s[2]"
    );
    assert_eq!(
        field(BrysonSpec {
            rotor_speed_min_rad_s: 5000.0,
            ..good
        }),
        "bryson.rotor_speed_max_rad_s"
    );
    // A range that does not contain the hover speed (2946.5 rad/s).
    assert_eq!(
        field(BrysonSpec {
            rotor_speed_max_rad_s: 2900.0,
            ..good
        }),
        "bryson.rotor_speed_max_rad_s"
    );
}

#[test]
fn presets_fly_the_rules_rotor_range_and_share_their_scenario() {
    let case3_hover = parse(CASE3_HOVER);
    for (name, text) in PRESETS {
        let s = parse(text);
        assert_eq!(s.name, name);
        // The weights are the rule's output (checked bit for bit by
        // `hexadob_study::tuned_presets`); the rotors fly the range it assumed.
        let spec = BrysonSpec::project_tuned();
        // The rotors fly the range the rule assumed, around the Table 1 hover speed.
        assert_eq!(s.actuators.model, ActuatorModel::Rotors);
        assert_eq!(s.actuators.speed_min_rad_s, spec.rotor_speed_min_rad_s);
        assert_eq!(s.actuators.speed_max_rad_s, spec.rotor_speed_max_rad_s);
        let hover = s.vehicle.hover_rotor_speed_rad_s();
        assert!((hover - 2946.5).abs() < 0.1);
        let tw = (s.actuators.speed_max_rad_s / hover).powi(2);
        assert!((1.9..2.1).contains(&tw), "thrust-to-weight {tw}");
        assert!((0.02..=0.04).contains(&s.actuators.motor_time_constant_s));
        // Case 2 is the LQR alone, case 3 adds the observer; otherwise the same scenario.
        let expect_kind = if name.contains("case2") {
            ControllerKind::Lqr
        } else {
            ControllerKind::LqrDob
        };
        assert_eq!(s.controller.kind, expect_kind);
        assert_eq!(
            s.controller.observer_bandwidth_rad_s,
            case3_hover.controller.observer_bandwidth_rad_s
        );
        assert_eq!(s.vehicle, case3_hover.vehicle);
        assert_eq!(s.actuators, case3_hover.actuators);
        assert_eq!(s.uncertainty, case3_hover.uncertainty);
        assert_eq!(s.disturbance, case3_hover.disturbance);
        assert_eq!(s.sensors, case3_hover.sensors);
        assert_eq!(s.simulation, case3_hover.simulation);
        assert_eq!(s.uncertainty.input_gain_scale, [1.9; 3]);
        if name.contains("aggressive") {
            assert_eq!(s.reference.kind, ReferenceKind::Square);
            assert_eq!(s.reference.amplitude_deg, [20.0, 20.0, 5.0]);
            assert_eq!(s.reference.period_s, [8.0, 8.0, 16.0]);
        } else {
            assert_eq!(s.reference.kind, ReferenceKind::Hover);
        }
    }
}

/// Matches two pole sets (each pole of `a` to a distinct, close pole of `b`).
fn same_poles(a: &[Complex<f64>], b: &[Complex<f64>]) -> bool {
    let mut used = vec![false; b.len()];
    a.len() == b.len()
        && a.iter().all(|p| {
            let hit = b
                .iter()
                .enumerate()
                .position(|(i, q)| !used[i] && (p - q).norm() <= 1e-6 * p.norm().max(1e-12));
            hit.map(|i| used[i] = true).is_some()
        })
}

#[test]
fn tuned_nominal_poles_have_the_intended_bandwidth() {
    let tuned = ControllerDesign::for_scenario(&parse(CASE3_HOVER)).unwrap();
    assert!(tuned.care_relative_residual.unwrap() < 1e-10);
    assert_eq!(tuned.closed_loop_poles.len(), 9);
    assert!(tuned.closed_loop_poles.iter().all(|p| p.re < 0.0));
    let axes: Vec<[Complex<f64>; 3]> = (0..3)
        .map(|j| axis_closed_loop_poles(&tuned, j).unwrap())
        .collect();
    let union: Vec<Complex<f64>> = axes.iter().flatten().copied().collect();
    assert!(
        same_poles(&union, &tuned.closed_loop_poles),
        "per-axis poles {union:?} vs {:?}",
        tuned.closed_loop_poles
    );
    let mag = |j: usize| axes[j].map(|p| p.norm());
    for (j, poles) in axes.iter().enumerate().take(2) {
        let m = mag(j);
        // Roll and pitch: every pole between 2 and 10 rad/s, the fastest above 5.
        assert!(
            m.iter().all(|x| (2.0..=10.0).contains(x)),
            "axis {j}: {m:?}"
        );
        assert!(
            m.iter().cloned().fold(0.0, f64::max) >= 5.0,
            "axis {j}: {m:?}"
        );
        // Well damped: no pole pair with damping ratio below 0.6.
        assert!(poles.iter().all(|p| -p.re / p.norm() >= 0.6), "axis {j}");
    }
    // Yaw: slower (its input gain k/J_zz is 360 times below roll's d·b/J_xx), not idle.
    let yaw = mag(2);
    assert!(yaw.iter().all(|x| (0.3..=1.0).contains(x)), "yaw: {yaw:?}");
    // The literal Table 2 design, for contrast: its slowest pole is near 1e-3 rad/s.
    let literal = ControllerDesign::for_scenario(&parse(PAPER_CASE3_HOVER)).unwrap();
    let slowest = literal
        .closed_loop_poles
        .iter()
        .map(|p| p.norm())
        .fold(f64::INFINITY, f64::min);
    assert!(slowest < 1e-2, "{slowest}");
}

#[test]
fn remark10_sweep_on_the_documented_base_picks_the_preset_g() {
    // The base the headers document: tuned-case3-hover, g reset to 0.5 (done by
    // remark10_tune_each), runs of 10 s with the bound from 3 s.
    let preset = parse(CASE3_HOVER);
    let base = shortened(&preset, 10.0, 3.0);
    let sweeps = remark10_tune_each(&base, &documented_grid(), &StopRule::default()).unwrap();
    for s in &sweeps {
        println!("{}", s.to_markdown());
    }
    let chosen = sweeps[2].chosen_g_rad_s;
    let g = preset.controller.observer_bandwidth_rad_s;
    for j in 0..3 {
        assert!(
            rel_close(chosen[j], g[j], 1e-6),
            "axis {j}: the sweep picks {} rad/s, the preset has {}",
            chosen[j],
            g[j]
        );
    }
    assert_eq!(
        sweeps.each_ref().map(|s| s.stop),
        [
            StopReason::RotorLimits,
            StopReason::RmsGrew,
            StopReason::RotorLimits
        ]
    );
    for (j, s) in sweeps.iter().enumerate() {
        assert_eq!(s.target, SweepTarget::Axis(j));
        assert_eq!(s.rows[0].g_rad_s[j], 0.5);
        // The observer pays off within the sweep: the chosen bound is at least
        // 5x below the one at g = 0.5, with the rotors inside their limits.
        let chosen = &s.rows[s.chosen_row];
        assert!(chosen.ultimate_bound_deg[j] * 5.0 < s.rows[0].ultimate_bound_deg[j]);
        assert!(chosen.rotor_limit_fraction <= 0.01);
        assert_eq!(chosen.g_rad_s, s.chosen_g_rad_s);
    }
}

#[test]
fn remark10_sweep_is_deterministic_and_checks_its_input() {
    let base = shortened(&parse(CASE3_HOVER), 2.0, 1.0);
    let grid = GGrid::Explicit(vec![0.5, 2.0, 8.0, 32.0]);
    let stop = StopRule::default();
    let a = remark10_sweep(&base, SweepTarget::Axis(2), &grid, &stop).unwrap();
    let b = remark10_sweep(&base, SweepTarget::Axis(2), &grid, &stop).unwrap();
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert!(a.rows.len() >= 2);
    for r in &a.rows {
        assert_eq!(
            r.g_rad_s[..2],
            base.controller.observer_bandwidth_rad_s[..2]
        );
    }

    let mut lqr = base.clone();
    lqr.controller.kind = ControllerKind::Lqr;
    let e = remark10_sweep(&lqr, SweepTarget::All, &grid, &stop).unwrap_err();
    assert!(
        matches!(e, SimError::InvalidParameter { ref field, .. } if field == "controller.kind")
    );
    let e = remark10_sweep(&base, SweepTarget::Axis(3), &grid, &stop).unwrap_err();
    assert!(matches!(e, SimError::InvalidParameter { ref field, .. } if field == "target"));
    let bad = GGrid::Explicit(vec![1.0, 1.0]);
    let e = remark10_sweep(&base, SweepTarget::All, &bad, &stop).unwrap_err();
    assert!(matches!(e, SimError::InvalidParameter { ref field, .. } if field == "grid[1]"));
    let lazy = StopRule {
        patience: 0,
        ..stop
    };
    assert!(remark10_sweep(&base, SweepTarget::All, &grid, &lazy).is_err());
}

#[test]
fn geometric_grid_is_exact_at_every_octave() {
    let v = documented_grid().values().unwrap();
    assert_eq!(v.len(), 17);
    for (k, g) in v.iter().enumerate() {
        if k % 2 == 0 {
            assert_eq!(*g, 0.5 * 2f64.powi(k as i32 / 2));
        } else {
            assert!(rel_close(*g, 0.5 * 2f64.powf(k as f64 / 2.0), 1e-15));
        }
    }
    assert_eq!(v[16], 128.0);
    assert!(GGrid::Geometric {
        start: 0.5,
        steps_per_doubling: 0,
        max: 8.0
    }
    .values()
    .is_err());
    assert!(GGrid::Explicit(vec![]).values().is_err());
    assert!(GGrid::Explicit(vec![-1.0]).values().is_err());
}

/// A synthetic row: bound and rms on every axis, a rotor-limit share.
fn row(g: [f64; 3], bound: f64, rms: f64, limit: f64) -> SweepRow {
    SweepRow {
        g_rad_s: g,
        ultimate_bound_deg: [bound; 3],
        rms_err_deg: [rms; 3],
        saturation_fraction: 0.0,
        rotor_limit_fraction: limit,
        diverged: None,
    }
}

/// Runs the stop rule on a synthetic curve of (bound, rms, limit share) per grid point.
fn synthetic(
    curve: &[(f64, f64, f64)],
    stop: &StopRule,
) -> Result<hexadob_study::tuning::SweepResult, SimError> {
    let values: Vec<f64> = (0..curve.len()).map(|k| 1.0 + k as f64).collect();
    let grid = GGrid::Explicit(values);
    remark10_sweep_with(SweepTarget::Axis(0), [1.0, 7.0, 9.0], &grid, stop, |g| {
        let k = (g[0] - 1.0).round() as usize;
        let (b, r, l) = curve[k];
        Ok(row(g, b, r, l))
    })
}

#[test]
fn remark10_stop_rule_on_synthetic_curves() {
    let stop = StopRule::default(); // 5 %, 1 %, rms growth, patience 2
                                    // Warm-up: the bound first grows a little (g below the disturbance's
                                    // frequencies), then falls; a single stalled step is tolerated; two stop.
    let r = synthetic(
        &[
            (1.0, 1.0, 0.0),
            (1.02, 1.01, 0.0), // warm-up: worse, ignored
            (0.8, 0.9, 0.0),   // improves: the observer starts to pay off
            (0.78, 0.85, 0.0), // stalled once
            (0.6, 0.7, 0.0),   // improves again
            (0.59, 0.69, 0.0), // stalled
            (0.58, 0.68, 0.0), // stalled twice: stop
            (0.1, 0.1, 0.0),   // never run
        ],
        &stop,
    )
    .unwrap();
    assert_eq!(r.stop, StopReason::ImprovementBelowThreshold);
    assert_eq!(r.rows.len(), 7);
    assert_eq!(r.chosen_row, 4);
    assert_eq!(r.chosen_g_rad_s, [5.0, 7.0, 9.0]);

    // Noise dominates: the rms grows while the bound still falls.
    let r = synthetic(&[(1.0, 1.0, 0.0), (0.5, 0.5, 0.0), (0.3, 0.6, 0.0)], &stop).unwrap();
    assert_eq!((r.stop, r.chosen_row), (StopReason::RmsGrew, 1));
    let no_rms = StopRule {
        stop_on_rms_growth: false,
        ..stop
    };
    let r = synthetic(
        &[(1.0, 1.0, 0.0), (0.5, 0.5, 0.0), (0.3, 0.6, 0.0)],
        &no_rms,
    )
    .unwrap();
    assert_eq!((r.stop, r.chosen_row), (StopReason::GridExhausted, 2));

    // Rotor limits: the saturating g is never chosen, even if its bound is better.
    let r = synthetic(&[(1.0, 1.0, 0.0), (0.5, 0.5, 0.0), (0.3, 0.3, 0.02)], &stop).unwrap();
    assert_eq!((r.stop, r.chosen_row), (StopReason::RotorLimits, 1));

    // Nothing ever improves: the best bound so far.
    let r = synthetic(
        &[
            (1.0, 1.0, 0.0),
            (0.98, 1.0, 0.0),
            (0.99, 1.0, 0.0),
            (1.0, 1.0, 0.5),
        ],
        &stop,
    )
    .unwrap();
    assert_eq!((r.stop, r.chosen_row), (StopReason::RotorLimits, 1));

    // Divergence: later it stops the sweep, at the first g it is an error.
    let grid = GGrid::Explicit(vec![1.0, 2.0, 3.0]);
    let diverge_at = |at: f64| {
        remark10_sweep_with(SweepTarget::All, [0.0; 3], &grid, &stop, move |g| {
            let mut r = row(g, 1.0 / g[0], 1.0 / g[0], 0.0);
            if g[0] >= at {
                r.diverged = Some("unstable".into());
            }
            Ok(r)
        })
    };
    let r = diverge_at(3.0).unwrap();
    assert_eq!((r.stop, r.chosen_row), (StopReason::Diverged, 1));
    assert_eq!(r.chosen_g_rad_s, [2.0; 3]);
    assert!(matches!(diverge_at(1.0), Err(SimError::Diverged { .. })));
}

/// Ratio case 2 / case 3 of the ultimate bound per axis, and both runs' metrics.
fn payoff(case2: &str, case3: &str) -> ([f64; 3], Metrics, Metrics) {
    let run = |text: &str| {
        Simulation::new(&parse(text), &[])
            .unwrap()
            .run(false, |_| {})
            .unwrap()
            .metrics
    };
    let (m2, m3) = (run(case2), run(case3));
    let (a2, a3) = (m2.axes.as_array(), m3.axes.as_array());
    let ratio = std::array::from_fn(|j| a2[j].ultimate_bound_deg / a3[j].ultimate_bound_deg);
    for (name, m) in [("case 2", &m2), ("case 3", &m3)] {
        let a = m.axes.as_array();
        println!(
            "{name}: bound {:.4} {:.4} {:.4} deg, rotor_limit {:.4}, saturation {:.4}",
            a[0].ultimate_bound_deg,
            a[1].ultimate_bound_deg,
            a[2].ultimate_bound_deg,
            m.rotor_limit_fraction,
            m.saturation_fraction
        );
    }
    println!("ratio {ratio:.2?}");
    (ratio, m2, m3)
}

fn rotors_inside_limits(m: &Metrics) {
    assert!(m.rotor_limit_fraction <= 0.01, "{}", m.rotor_limit_fraction);
    assert!(m.saturation_fraction <= 0.01, "{}", m.saturation_fraction);
}

/// Full 30 s runs of the hover presets (the bound from t = 15 s).
///
/// The observer pays off on every axis with the rotors inside their limits
/// for more than 99 % of the run, but the brief's "10× on every axis" holds
/// only for roll. Measured (seed 3 / 11 of the presets): bounds case 2
/// (1.615°, 1.370°, 1.696°), case 3 (0.121°, 0.144°, 0.208°), ratios
/// (13.4, 9.5, 8.2); other noise and gust seeds give 12.8–15.3, 9.1–12.0
/// and 6.8–7.6. Why not 10×:
///
/// - pitch: the case-3 floor is attitude noise fed through the observer
///   (g²σ_η/V: ≈0.04° alone at g_θ = 45 rad/s) plus the turbulence near the
///   LQR's ~6 rad/s bandwidth, where |1 − G(jω)| ≈ 2ω/g ≈ 0.25 (gust alone:
///   0.07° in case 3 against 0.27° in case 2); the 1.2 rad/s sine itself is
///   rejected ~18×. The sweep stops g_θ at 45 because the rms grows at 90.
/// - yaw: V_ψ = 6.1·10⁻⁹ is tiny, so g_ψ²σ_η/V_ψ drives the rotors to
///   their limits in 5.5 % of the steps at g_ψ = 11.3 rad/s; the sweep keeps
///   g_ψ = 8, where the 0.5 rad/s disturbance of eq. 48 is reduced to
///   |1 − G(j0.5)| = 0.125, i.e. at most 8×.
#[test]
fn tuned_observer_pays_off_in_hover() {
    let (ratio, m2, m3) = payoff(CASE2_HOVER, CASE3_HOVER);
    rotors_inside_limits(&m2);
    rotors_inside_limits(&m3);
    assert!(ratio[0] >= 10.0, "roll {ratio:?}");
    assert!(ratio[1] >= 9.0, "pitch {ratio:?}");
    assert!(ratio[2] >= 7.0, "yaw {ratio:?}");
    let a3 = m3.axes.as_array();
    assert!(a3[0].ultimate_bound_deg < 0.2 && a3[1].ultimate_bound_deg < 0.2);
    assert!(a3[2].ultimate_bound_deg < 0.3);
}

/// Full 30 s runs of the aggressive presets (square waves 20°, 20°, 5°).
///
/// Measured: bounds case 2 (1.627°, 1.368°, 1.840°), case 3 (0.123°,
/// 0.193°, 0.622°), ratios (13.3, 7.1, 3.0); rotors at their limits in
/// 0.19 % of the steps in case 3. Other seeds: 10.8–15.1, 8.4–10.8,
/// 3.3–4.3. Besides the hover limits above, the prefiltered square wave
/// steps r̈ by 2A at every switch; the observer takes ~2/g to pick the step
/// up (45 ms in pitch, 250 ms in yaw) and the slow yaw LQR (poles ≈ 0.65
/// rad/s) lets the error build meanwhile: yaw 0.62° against 0.21° in hover.
#[test]
fn tuned_observer_pays_off_in_the_aggressive_mission() {
    let (ratio, m2, m3) = payoff(CASE2_AGGRESSIVE, CASE3_AGGRESSIVE);
    rotors_inside_limits(&m2);
    rotors_inside_limits(&m3);
    assert!(ratio[0] >= 10.0, "roll {ratio:?}");
    assert!(ratio[1] >= 6.5, "pitch {ratio:?}");
    assert!(ratio[2] >= 2.5, "yaw {ratio:?}");
    let a3 = m3.axes.as_array();
    assert!(a3[0].ultimate_bound_deg < 0.2 && a3[1].ultimate_bound_deg < 0.25);
    assert!(a3[2].ultimate_bound_deg < 0.8);
}

/// |1 − G(jω)| for G = g²/(s + g)² (eq. 29): the share of a disturbance at
/// ω that the observer leaves.
fn residual_of_g(omega_rad_s: f64, g_rad_s: f64) -> f64 {
    let (w, g) = (omega_rad_s, g_rad_s);
    w * (w * w + 4.0 * g * g).sqrt() / (w * w + g * g)
}

/// The physics behind the payoff, not today's numbers: with the sensors
/// perfect and the gust off, what is left of the tuned Case 3's error is
/// eq. 48's sine passed by 1 − G(jω) (eq. 29), so halving g on one axis
/// multiplies that axis' ultimate bound by |1 − G(jω; g/2)| / |1 − G(jω; g)|,
/// about 2 for g ≫ ω. The rotors' 30 ms lag and the loop's own response at
/// ω shift that a little (measured 1.951, 1.972, 1.941 against 1.998,
/// 1.996, 1.980): within 5 %.
#[test]
fn observer_bound_follows_one_minus_g_of_eq29() {
    let mut base = shortened(&parse(CASE3_HOVER), 12.0, 6.0);
    base.sensors = hexadob_sim::SensorSettings::default();
    base.disturbance.gust.clear();
    let g = base.controller.observer_bandwidth_rad_s;
    let omega = base.disturbance.sine[0].frequency_rad_s;
    let bound = |axis: usize, g_axis: f64| {
        let mut s = base.clone();
        s.controller.observer_bandwidth_rad_s[axis] = g_axis;
        let m = Simulation::new(&s, &[])
            .unwrap()
            .run(false, |_| {})
            .unwrap()
            .metrics;
        rotors_inside_limits(&m);
        m.axes.as_array()[axis].ultimate_bound_deg
    };
    for axis in 0..3 {
        let measured = bound(axis, g[axis] / 2.0) / bound(axis, g[axis]);
        let predicted =
            residual_of_g(omega[axis], g[axis] / 2.0) / residual_of_g(omega[axis], g[axis]);
        println!("axis {axis}: bound ratio {measured:.4}, 1 − G predicts {predicted:.4}");
        assert!(
            (measured / predicted - 1.0).abs() < 0.05,
            "axis {axis}: halving g = {} rad/s multiplies the bound by {measured}, eq. 29 predicts {predicted}",
            g[axis]
        );
    }
}
