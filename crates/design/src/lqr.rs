//! LQR for the paper's attitude error model (eqs. 16, 19–24).
//!
//! State x = (x₁; x₂; x₃) ∈ ℝ⁹ with x₁ = η − r (attitude error, roll/pitch/yaw), x₂ = ẋ₁,
//! ẋ₃ = x₁ (section 3). Eq. 16:
//!
//! A = [[0, I, 0], [0, 0, 0], [I, 0, 0]],  B = [0; V^N; 0],
//!
//! and the cost of eq. 20, J = ∫ xᵀQx + uᵀru dt, gives the CARE of eq. 21 and
//! eq. 23: K = r⁻¹BᵀS, u = −Kx (eq. 22), closed loop A_H = A − BK (eqs. 24, 25).
//!
//! **Acceleration units.** With the input a = V^N·u (rad/s²), B' = [0; I; 0] and
//! uᵀru = aᵀ(V⁻¹rV⁻¹)a, so R' = V⁻¹rV⁻¹ (= diag(r_ii/v_i²) for a diagonal r). It is the
//! same optimal control problem in other input coordinates, so S is the same, and
//! K' = R'⁻¹B'ᵀS = V·r⁻¹·V·[0 I 0]·S = V·r⁻¹BᵀS = V·K, i.e. **K = diag(1/v)·K'**.
//! This form is the harder one for textbook solvers (R' up to 2.7·10¹⁹); the solver here
//! balances both forms to the same well-scaled problem.

use nalgebra::{Complex, DMatrix, Matrix3, SMatrix, Vector3};

use crate::error::DesignError;
use crate::riccati::{solve_care, CareDiagnostics, CareSettings};

/// In which input units the CARE is posed (the resulting K is always the paper's, for u in
/// rad²/s²).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputUnits {
    /// The paper's form: B = [0; V^N; 0], R = r (u in rad²/s², eq. 10).
    RotorSpeedSquared,
    /// Acceleration units: B' = [0; I; 0], R' = V⁻¹rV⁻¹ (input V^N·u in rad/s²).
    Acceleration,
}

/// The LQR design of eqs. 20–24 for the attitude error model.
#[derive(Debug, Clone, PartialEq)]
pub struct AttitudeLqr {
    /// Eq. 23: K = r⁻¹BᵀS for u in rad²/s² (what the flight controller applies, u = −Kx).
    pub k: SMatrix<f64, 3, 9>,
    /// K' = V^N·K: the gain for the input in acceleration units (rad/s²).
    pub k_acceleration: SMatrix<f64, 3, 9>,
    /// S of eq. 21 (the same in both input units).
    pub s: SMatrix<f64, 9, 9>,
    /// Eq. 24: the eigenvalues of A − BK, sorted by magnitude.
    pub closed_loop_poles: Vec<Complex<f64>>,
    /// Eq. 16: A.
    pub a: SMatrix<f64, 9, 9>,
    /// Eq. 16: B = [0; V^N; 0].
    pub b: SMatrix<f64, 9, 3>,
    /// Which form was solved.
    pub units: InputUnits,
    /// Solver diagnostics of the form that was solved.
    pub diagnostics: CareDiagnostics,
}

impl AttitudeLqr {
    /// Eq. 25: A_H = A − BK, Hurwitz for a stabilising design.
    pub fn closed_loop_matrix(&self) -> SMatrix<f64, 9, 9> {
        self.a - self.b * self.k
    }
}

fn check_v(v_nominal: &Vector3<f64>) -> Result<(), DesignError> {
    for (i, &v) in v_nominal.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(DesignError::InvalidParameter {
                name: format!("v_nominal[{i}]"),
                value: crate::error::fmt_num(v),
                reason: "the nominal input gains V^N must be positive and finite (Assumption 1)",
            });
        }
    }
    Ok(())
}

/// Eq. 16: A = [[0, I, 0], [0, 0, 0], [I, 0, 0]] and B = [0; V^N; 0] for V^N = diag(`v_nominal`).
pub fn attitude_model(
    v_nominal: &Vector3<f64>,
) -> Result<(SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>), DesignError> {
    check_v(v_nominal)?;
    let mut a = SMatrix::<f64, 9, 9>::zeros();
    let mut b = SMatrix::<f64, 9, 3>::zeros();
    for i in 0..3 {
        a[(i, 3 + i)] = 1.0; // ẋ₁ = x₂
        a[(6 + i, i)] = 1.0; // ẋ₃ = x₁
        b[(3 + i, i)] = v_nominal[i]; // ẋ₂ = V^N u
    }
    Ok((a, b))
}

/// Solves the LQR of eqs. 20–23 for the attitude model of eq. 16.
///
/// `q` (9×9, symmetric PSD) and `r` (3×3, symmetric PD) are the weights of eq. 20 in the
/// paper's units (u in rad²/s²); `units` selects the form in which the CARE is solved.
///
/// ```
/// use hexadob_design::{lqr, paper, riccati::CareSettings};
/// let d = lqr::design_attitude_lqr(
///     &paper::v_nominal(), &paper::q_weight(), &paper::r_weight(),
///     lqr::InputUnits::RotorSpeedSquared, &CareSettings::default())?;
/// assert!(d.diagnostics.relative_residual < 1e-12);
/// assert!(d.closed_loop_poles.iter().all(|p| p.re < 0.0));
/// # Ok::<(), hexadob_design::DesignError>(())
/// ```
pub fn design_attitude_lqr(
    v_nominal: &Vector3<f64>,
    q: &SMatrix<f64, 9, 9>,
    r: &Matrix3<f64>,
    units: InputUnits,
    settings: &CareSettings,
) -> Result<AttitudeLqr, DesignError> {
    let (a, b) = attitude_model(v_nominal)?;
    let a_d = DMatrix::from_column_slice(9, 9, a.as_slice());
    let q_d = DMatrix::from_column_slice(9, 9, q.as_slice());
    let r_d = DMatrix::from_column_slice(3, 3, r.as_slice());
    let (k, k_acc, sol) = match units {
        InputUnits::RotorSpeedSquared => {
            let b_d = DMatrix::from_column_slice(9, 3, b.as_slice());
            let sol = solve_care(&a_d, &b_d, &q_d, &r_d, settings)?;
            let k = SMatrix::<f64, 3, 9>::from_column_slice(sol.k.as_slice());
            let k_acc = SMatrix::<f64, 3, 9>::from_fn(|i, j| v_nominal[i] * k[(i, j)]);
            (k, k_acc, sol)
        }
        InputUnits::Acceleration => {
            let mut b_acc = DMatrix::zeros(9, 3);
            for i in 0..3 {
                b_acc[(3 + i, i)] = 1.0;
            }
            // R' = V⁻¹ r V⁻¹.
            let r_acc = DMatrix::from_fn(3, 3, |i, j| r[(i, j)] / (v_nominal[i] * v_nominal[j]));
            let sol = solve_care(&a_d, &b_acc, &q_d, &r_acc, settings)?;
            let k_acc = SMatrix::<f64, 3, 9>::from_column_slice(sol.k.as_slice());
            // K = V⁻¹ K'.
            let k = SMatrix::<f64, 3, 9>::from_fn(|i, j| k_acc[(i, j)] / v_nominal[i]);
            (k, k_acc, sol)
        }
    };
    Ok(AttitudeLqr {
        k,
        k_acceleration: k_acc,
        s: SMatrix::<f64, 9, 9>::from_column_slice(sol.s.as_slice()),
        closed_loop_poles: sol.closed_loop_poles,
        a,
        b,
        units,
        diagnostics: sol.diagnostics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_structure_matches_eq_16() {
        let (a, b) = attitude_model(&Vector3::new(1.0, 2.0, 3.0)).expect("model");
        assert_eq!(a[(0, 3)], 1.0);
        assert_eq!(a[(8, 2)], 1.0);
        assert_eq!(a.iter().filter(|x| **x != 0.0).count(), 6);
        assert_eq!(b[(5, 2)], 3.0);
        assert_eq!(b.iter().filter(|x| **x != 0.0).count(), 3);
    }

    #[test]
    fn non_positive_gain_is_rejected() {
        assert!(matches!(
            attitude_model(&Vector3::new(1.0, 0.0, 3.0)),
            Err(DesignError::InvalidParameter { .. })
        ));
    }
}
