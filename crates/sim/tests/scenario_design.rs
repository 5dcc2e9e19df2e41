//! The scenario's design built once: K, S, A_H, poles and δ_G of a scenario
//! agree with the design crate's own LQR and robustness functions, and the
//! PID baseline has no CARE solution.

use hexadob_design::lqr::{design_attitude_lqr, InputUnits};
use hexadob_design::riccati::CareSettings;
use hexadob_design::robustness::{delta_g, L1Settings};
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::{ControllerDesign, Scenario};
use nalgebra::{SMatrix, Vector3};

const CASE3_HOVER: &str = include_str!("../../study/presets/paper-case3-hover.toml");

#[test]
fn the_lqr_design_is_the_design_crates_with_its_closed_loop() {
    let scenario = Scenario::from_toml_str(CASE3_HOVER).unwrap();
    let design = ControllerDesign::for_scenario(&scenario).unwrap();
    let c = &scenario.controller;
    let lqr = design_attitude_lqr(
        &scenario.vehicle.v_diag(),
        &SMatrix::<f64, 9, 9>::from_diagonal(&c.q_diag.into()),
        &SMatrix::<f64, 3, 3>::from_diagonal(&c.r_diag.into()),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .unwrap();
    assert_eq!(design.k, lqr.k);
    assert_eq!(design.s, Some(lqr.s));
    assert_eq!(design.b, lqr.b);
    assert_eq!(design.a_h, lqr.closed_loop_matrix());
    assert_eq!(design.closed_loop_poles, lqr.closed_loop_poles);
    assert_eq!(
        design.care_relative_residual,
        Some(lqr.diagnostics.relative_residual)
    );
    assert_eq!(design.care_iterations, Some(lqr.diagnostics.iterations));
    assert_eq!(design.v_nominal, scenario.vehicle.v_diag());

    let settings = L1Settings::default();
    let g = Vector3::from(c.observer_bandwidth_rad_s);
    assert_eq!(design.observer_bandwidth_rad_s, g);
    let expected = delta_g(&lqr.closed_loop_matrix(), &lqr.b, &g, &settings).unwrap();
    assert_eq!(design.delta_g(&settings).unwrap(), expected);
    assert!(expected.value > 0.0 && expected.value.is_finite());
}

#[test]
fn the_pid_baseline_has_a_closed_loop_but_no_care_solution() {
    let mut scenario = Scenario::from_toml_str(CASE3_HOVER).unwrap();
    scenario.controller.kind = ControllerKind::Pid;
    let design = ControllerDesign::for_scenario(&scenario).unwrap();
    assert_eq!(design.s, None);
    assert_eq!(design.care_relative_residual, None);
    assert_eq!(design.care_iterations, None);
    assert_eq!(design.a_h, {
        let lqr_b = design.b;
        let (a, _) = hexadob_design::lqr::attitude_model(&design.v_nominal).unwrap();
        a - lqr_b * design.k
    });
    // A stable closed loop: every pole in the left half plane.
    assert!(design.closed_loop_poles.iter().all(|p| p.re < 0.0));
}
