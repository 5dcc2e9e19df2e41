//! Bounded work and short, true messages of the design tools: δ_G refuses what it cannot
//! integrate in bounded time, the CARE solver refuses problems above its size limit with the
//! limit in the message, and numbers in messages are short.

use hexadob_design::lqr::{design_attitude_lqr, InputUnits};
use hexadob_design::paper;
use hexadob_design::riccati::{solve_care, CareSettings, MAX_STATES};
use hexadob_design::robustness::{delta_g, L1Settings, MAX_STIFFNESS};
use hexadob_design::DesignError;
use nalgebra::{DMatrix, Vector3};

fn paper_loop() -> (nalgebra::SMatrix<f64, 9, 9>, nalgebra::SMatrix<f64, 9, 3>) {
    let lqr = design_attitude_lqr(
        &paper::v_nominal(),
        &paper::q_weight(),
        &paper::r_weight(),
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .expect("the paper's design");
    (lqr.closed_loop_matrix(), lqr.b)
}

#[test]
fn delta_g_of_a_vanishing_observer_bandwidth_is_refused_as_too_stiff() {
    let (a_h, b) = paper_loop();
    for g in [1e-16, 1e-300] {
        let e = delta_g(&a_h, &b, &Vector3::new(g, 2.0, 5.0), &L1Settings::default())
            .expect_err("too stiff");
        match &e {
            DesignError::TooStiff {
                slowest_rad_s,
                max_ratio,
                ..
            } => {
                assert!(*slowest_rad_s <= 2.0 * g, "{e}");
                assert_eq!(*max_ratio, MAX_STIFFNESS);
            }
            other => panic!("{other:?}"),
        }
        let text = e.to_string();
        assert!(text.contains("too stiff for the L1 norm"), "{text}");
        assert!(text.len() < 400, "{text}");
    }
    // The paper's own bandwidths are far from the limit.
    let d = delta_g(
        &a_h,
        &b,
        &paper::observer_bandwidths(),
        &L1Settings::default(),
    )
    .expect("δ_G of the paper");
    assert!(d.converged);
}

#[test]
fn the_sample_budget_bounds_all_grids_together() {
    // A budget far below what convergence needs: the norm stops, unconverged, having
    // spent at most the budget over the coarse grid and every refinement together.
    let (a_h, b) = paper_loop();
    let settings = L1Settings {
        max_samples: 1000,
        ..L1Settings::default()
    };
    let d = delta_g(&a_h, &b, &paper::observer_bandwidths(), &settings).expect("runs");
    assert!(!d.converged);
    assert!(d.samples <= 1000, "{} samples on the last grid", d.samples);
}

#[test]
fn the_care_refuses_more_states_than_its_limit_and_says_the_limit() {
    let n = MAX_STATES + 1;
    let a = -DMatrix::<f64>::identity(n, n);
    let b = DMatrix::<f64>::identity(n, 1);
    let q = DMatrix::<f64>::identity(n, n);
    let r = DMatrix::<f64>::identity(1, 1);
    let e = solve_care(&a, &b, &q, &r, &CareSettings::default()).expect_err("too large");
    assert!(
        matches!(e, DesignError::TooLarge { name: "A", size, max, .. } if size == n && max == MAX_STATES),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(text.contains(&format!("has {n} rows")), "{text}");
    assert!(text.contains(&format!("at most {MAX_STATES}")), "{text}");
    // The limit is a setting: raised, the same problem solves (A = −I: S = (√2 − 1)·…).
    let settings = CareSettings {
        max_states: n,
        ..CareSettings::default()
    };
    assert!(solve_care(&a, &b, &q, &r, &settings).is_ok());
    // Inputs are limited alike.
    let wide = DMatrix::<f64>::from_element(2, MAX_STATES + 1, 1.0);
    let e = solve_care(
        &-DMatrix::<f64>::identity(2, 2),
        &wide,
        &DMatrix::identity(2, 2),
        &DMatrix::identity(MAX_STATES + 1, MAX_STATES + 1),
        &CareSettings::default(),
    )
    .expect_err("too many inputs");
    assert!(
        matches!(e, DesignError::TooLarge { name: "B", .. }),
        "{e:?}"
    );
}

#[test]
fn numbers_in_messages_are_short() {
    // A non-positive-definite R of 1e300: its eigenvalues print as 1e300, not 301 digits.
    let r = DMatrix::from_row_slice(2, 2, &[1e300, 2e300, 2e300, 1e300]);
    let e = solve_care(
        &-DMatrix::<f64>::identity(2, 2),
        &DMatrix::identity(2, 2),
        &DMatrix::identity(2, 2),
        &r,
        &CareSettings::default(),
    )
    .expect_err("R indefinite");
    let text = e.to_string();
    assert!(text.contains("smallest eigenvalue -1e300"), "{text}");
    assert!(text.len() < 200, "{text}");
    // A NaN is "not a number", never "NaN".
    let q = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
    let one = DMatrix::from_element(1, 1, 1.0);
    let text = solve_care(&one, &one, &q, &one, &CareSettings::default())
        .expect_err("NaN")
        .to_string();
    assert!(
        text.contains("not a number") && !text.contains("NaN"),
        "{text}"
    );
}
