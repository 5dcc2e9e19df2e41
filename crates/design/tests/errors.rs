//! Every error variant, triggered by the bad input it describes, with a message that says
//! what was wrong.

use hexadob_design::lqr::{attitude_model, design_attitude_lqr, InputUnits};
use hexadob_design::lyapunov::solve_lyapunov;
use hexadob_design::riccati::{solve_care, CareSettings};
use hexadob_design::robustness::{delta_g, l1_norm, log_grid, L1Settings};
use hexadob_design::system::StateSpace;
use hexadob_design::DesignError;
use nalgebra::{DMatrix, Matrix3, SMatrix, Vector3};

fn m(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, data)
}

fn care(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> DesignError {
    solve_care(a, b, q, r, &CareSettings::default()).expect_err("bad input must be rejected")
}

fn i2() -> DMatrix<f64> {
    DMatrix::identity(2, 2)
}

#[test]
fn empty_matrix() {
    let e = care(
        &DMatrix::zeros(0, 0),
        &DMatrix::zeros(0, 1),
        &DMatrix::zeros(0, 0),
        &i2(),
    );
    assert!(
        matches!(e, DesignError::EmptyMatrix { name: "A", .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("matrix A is empty (0×0)"), "{e}");
}

#[test]
fn not_square() {
    let e = care(
        &DMatrix::zeros(2, 3),
        &m(2, 1, &[0.0, 1.0]),
        &i2(),
        &m(1, 1, &[1.0]),
    );
    assert!(
        matches!(
            e,
            DesignError::NotSquare {
                name: "A",
                rows: 2,
                cols: 3
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("must be square, but it is 2×3"),
        "{e}"
    );
}

#[test]
fn dimension_mismatch() {
    let e = care(&i2(), &m(3, 1, &[0.0, 1.0, 2.0]), &i2(), &m(1, 1, &[1.0]));
    assert!(
        matches!(
            e,
            DesignError::DimensionMismatch {
                name: "B",
                rows: 3,
                cols: 1,
                expected_rows: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("B is 3×1, but it must be 2×1"),
        "{e}"
    );
    let e = care(&i2(), &m(2, 1, &[0.0, 1.0]), &i2(), &i2());
    assert!(
        matches!(e, DesignError::DimensionMismatch { name: "R", .. }),
        "{e:?}"
    );
}

#[test]
fn non_finite_entry() {
    let q = m(2, 2, &[1.0, 0.0, 0.0, f64::NAN]);
    let e = care(&i2(), &i2(), &q, &i2());
    assert!(
        matches!(
            e,
            DesignError::NonFinite {
                name: "Q",
                row: 1,
                col: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("non-finite entry NaN at row 1, column 1"),
        "{e}"
    );
}

#[test]
fn not_symmetric() {
    let q = m(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    let e = care(&i2(), &i2(), &q, &i2());
    assert!(
        matches!(e, DesignError::NotSymmetric { name: "Q", .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("Q is not symmetric"), "{e}");
}

#[test]
fn r_not_positive_definite() {
    let r = m(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let e = care(&i2(), &i2(), &i2(), &r);
    match e {
        DesignError::NotPositiveDefinite {
            name: "R",
            min_eigenvalue,
            ..
        } => assert!((min_eigenvalue + 1.0).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    let e = care(&i2(), &m(2, 1, &[0.0, 1.0]), &i2(), &m(1, 1, &[0.0]));
    assert!(e.to_string().contains("R must be positive definite"), "{e}");
}

#[test]
fn q_not_positive_semidefinite() {
    // CAREX 2.5 (Laub 1992, an H∞ problem with ε = 0): Q = [[−11, −5], [−5, −2]] is indefinite;
    // the LQR solver rejects it rather than returning the H∞ solution.
    let a = m(2, 2, &[3.0, 1.0, 4.0, 2.0]);
    let b = m(2, 1, &[1.0, 1.0]);
    let q = m(2, 2, &[-11.0, -5.0, -5.0, -2.0]);
    let e = care(&a, &b, &q, &m(1, 1, &[1.0]));
    assert!(
        matches!(e, DesignError::NotPositiveSemidefinite { name: "Q", .. }),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("Q must be positive semidefinite"),
        "{e}"
    );
}

#[test]
fn not_stabilisable() {
    // The unstable mode at +1 has no input.
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let e = care(&a, &m(2, 1, &[0.0, 1.0]), &i2(), &m(1, 1, &[1.0]));
    match &e {
        DesignError::NotStabilisable { eigenvalue, .. } => {
            assert!((eigenvalue.re - 1.0).abs() < 1e-12 && eigenvalue.im == 0.0)
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("eigenvalue 1+0i is uncontrollable"),
        "{e}"
    );
}

#[test]
fn not_detectable() {
    // The unstable mode at +1 carries no cost: the LQR would leave it unstable.
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let q = m(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    let e = care(&a, &i2(), &q, &i2());
    assert!(matches!(e, DesignError::NotDetectable { .. }), "{e:?}");
    assert!(e.to_string().contains("unobservable through Q"), "{e}");
}

#[test]
fn imaginary_axis_eigenvalue() {
    // An undamped oscillator whose cost barely sees it: the closed-loop poles stay within
    // ~1e-15 of ±i, and the Hamiltonian's eigenvalues sit on the imaginary axis.
    let a = m(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let q = m(2, 2, &[1e-30, 0.0, 0.0, 0.0]);
    let e = care(&a, &m(2, 1, &[0.0, 1.0]), &q, &m(1, 1, &[1.0]));
    match &e {
        DesignError::ImaginaryAxisEigenvalue { eigenvalue, .. } => {
            assert!((eigenvalue.im.abs() - 1.0).abs() < 1e-6, "{eigenvalue}")
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("on the imaginary axis"), "{e}");
}

#[test]
fn no_stabilising_solution() {
    // With the structural checks switched off, the unstabilisable problem is caught by the
    // solver itself.
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let settings = CareSettings {
        structural_checks: false,
        ..CareSettings::default()
    };
    let e = solve_care(
        &a,
        &m(2, 1, &[0.0, 1.0]),
        &i2(),
        &m(1, 1, &[1.0]),
        &settings,
    )
    .expect_err("no stabilising solution");
    assert!(
        matches!(e, DesignError::NoStabilisingSolution { .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("no stabilising solution"), "{e}");
}

#[test]
fn no_convergence() {
    let settings = CareSettings {
        max_sign_iterations: 1,
        ..CareSettings::default()
    };
    let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let e = solve_care(
        &a,
        &m(2, 1, &[0.0, 1.0]),
        &i2(),
        &m(1, 1, &[1.0]),
        &settings,
    )
    .expect_err("one sign step is not enough");
    assert!(
        matches!(e, DesignError::NoConvergence { iterations: 1, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("matrix sign function"), "{e}");
    // A residual demanded below what is reachable without refinement: the
    // residual the sign function alone reaches, halved, must be refused.
    let unrefined = CareSettings {
        max_newton_iterations: 0,
        ..CareSettings::default()
    };
    let (a, b) = (m(2, 2, &[0.3, 1.7, -0.9, 0.2]), m(2, 1, &[0.4, 1.3]));
    let (q, r) = (m(2, 2, &[1.1, 0.0, 0.0, 2.7]), m(1, 1, &[0.7]));
    let reached = solve_care(&a, &b, &q, &r, &unrefined)
        .expect("solvable without refinement")
        .diagnostics
        .relative_residual;
    assert!(reached > 0.0, "a residual of exactly 0 cannot be undercut");
    let settings = CareSettings {
        accept_residual: reached / 2.0,
        ..unrefined
    };
    let e = solve_care(&a, &b, &q, &r, &settings).expect_err("residual above the accepted one");
    assert!(
        matches!(e, DesignError::NoConvergence { iterations: 0, .. }),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains(&format!(
            "the relative residual is {reached:e}, above the accepted {:e}",
            reached / 2.0
        )),
        "{text}"
    );
}

#[test]
fn singular_lyapunov() {
    let a = m(2, 2, &[2.0, 0.0, 0.0, -2.0]);
    let e = solve_lyapunov(&a, &i2()).expect_err("λ₁ + λ₂ = 0");
    assert!(matches!(e, DesignError::SingularLyapunov { .. }), "{e:?}");
    assert!(e.to_string().contains("sum to (nearly) zero"), "{e}");
}

#[test]
fn not_hurwitz() {
    let sys = StateSpace::new(
        m(1, 1, &[0.5]),
        m(1, 1, &[1.0]),
        m(1, 1, &[1.0]),
        m(1, 1, &[0.0]),
    )
    .expect("system");
    let e = l1_norm(&sys, &L1Settings::default()).expect_err("unstable");
    match &e {
        DesignError::NotHurwitz { eigenvalue, .. } => assert!((eigenvalue.re - 0.5).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("is not Hurwitz"), "{e}");
}

#[test]
fn invalid_parameter() {
    let e = attitude_model(&Vector3::new(2e-6, -1.0, 6e-9)).expect_err("negative gain");
    assert!(matches!(e, DesignError::InvalidParameter { .. }), "{e:?}");
    assert!(e.to_string().contains("v_nominal[1] = -1"), "{e}");
    let e = log_grid(10.0, 1.0, 5).expect_err("inverted range");
    assert!(e.to_string().contains("0 < lo < hi"), "{e}");
    let a_h = SMatrix::<f64, 9, 9>::identity() * -1.0;
    let b = SMatrix::<f64, 9, 3>::zeros();
    let e = delta_g(
        &a_h,
        &b,
        &Vector3::new(1.0, 0.0, 1.0),
        &L1Settings::default(),
    )
    .expect_err("zero bandwidth");
    assert!(e.to_string().contains("g[1] = 0"), "{e}");
}

#[test]
fn invalid_settings() {
    let settings = CareSettings {
        sign_tolerance: -1.0,
        ..CareSettings::default()
    };
    let e = design_attitude_lqr(
        &Vector3::new(1.0, 1.0, 1.0),
        &SMatrix::<f64, 9, 9>::identity(),
        &Matrix3::identity(),
        InputUnits::RotorSpeedSquared,
        &settings,
    )
    .expect_err("bad settings");
    assert!(
        matches!(
            e,
            DesignError::InvalidSettings {
                field: "sign_tolerance",
                ..
            }
        ),
        "{e:?}"
    );
    let e = L1Settings {
        rel_tol: 0.0,
        ..L1Settings::default()
    }
    .validate()
    .expect_err("zero tolerance");
    assert!(e.to_string().contains("setting rel_tol = 0"), "{e}");
}
