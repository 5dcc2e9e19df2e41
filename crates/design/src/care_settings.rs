//! Settings of the CARE solver ([`crate::riccati::solve_care`]): tolerances, iteration
//! limits and the size cap, each with its documented default and checked by
//! [`CareSettings::validate`] before a solve starts.

use crate::error::DesignError;

/// Settings of [`solve_care`](crate::riccati::solve_care). All tolerances are relative.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSettings {
    /// Balance the problem (input scaling and symplectic state scaling) before solving.
    /// Default `true`.
    pub balance: bool,
    /// Run the PBH stabilisability/detectability checks before solving. Default `true`.
    /// Without them, such problems still fail, but later and with a less specific error.
    pub structural_checks: bool,
    /// Iteration limit of the matrix sign function. Default 100.
    pub max_sign_iterations: usize,
    /// Convergence tolerance of the sign function (relative change, 1-norm). Default 1e-13.
    pub sign_tolerance: f64,
    /// Iteration limit of the Newton–Kleinman refinement. Default 30.
    pub max_newton_iterations: usize,
    /// Refinement stops once the relative residual (balanced data) is at or below this.
    /// Default 1e-15.
    pub target_residual: f64,
    /// A final relative residual (original data) above this is an error
    /// ([`DesignError::NoConvergence`]) instead of a solution. Default 1e-8.
    pub accept_residual: f64,
    /// Rank tolerance of the PBH tests: σ_min of the scaled PBH matrix relative to ‖Ã‖_F.
    /// Default 1e-10.
    pub rank_tolerance: f64,
    /// Closed-loop poles with a damping ratio −Re λ/|λ| at or below this count as on the
    /// imaginary axis (with their mirror images, eigenvalues of the Hamiltonian).
    /// Default 1e-10.
    pub imaginary_axis_tolerance: f64,
    /// Relative asymmetry tolerated in Q and R. Default 1e-10.
    pub symmetry_tolerance: f64,
    /// Definiteness tolerance on the unit-diagonal scalings of Q (λ_min ≥ −tol) and
    /// R (λ_min > tol). Default 1e-12.
    pub definiteness_tolerance: f64,
    /// Most states n (rows of A) and inputs m (columns of B) accepted. Default
    /// [`MAX_STATES`]. The solve costs O(n³) per sign-function and Newton step, and the
    /// stabilisability and detectability checks one (n + m)-column SVD per eigenvalue of A
    /// with Re λ ≥ 0, i.e. up to O(n⁴): raise it knowingly.
    pub max_states: usize,
}

/// Default [`CareSettings::max_states`]: 100 states (and 100 inputs). A 100-state problem whose
/// eigenvalues all need the structural checks takes a few seconds; the time grows as n⁴.
pub const MAX_STATES: usize = 100;

impl Default for CareSettings {
    fn default() -> Self {
        Self {
            balance: true,
            structural_checks: true,
            max_sign_iterations: 100,
            sign_tolerance: 1e-13,
            max_newton_iterations: 30,
            target_residual: 1e-15,
            accept_residual: 1e-8,
            rank_tolerance: 1e-10,
            imaginary_axis_tolerance: 1e-10,
            symmetry_tolerance: 1e-10,
            definiteness_tolerance: 1e-12,
            max_states: MAX_STATES,
        }
    }
}

fn check_tol(field: &'static str, v: f64, max: f64) -> Result<(), DesignError> {
    if !(v.is_finite() && v >= 0.0 && v < max) {
        return Err(DesignError::InvalidSettings {
            field,
            value: crate::error::fmt_num(v),
            reason: "must be finite, non-negative and below its upper bound",
        });
    }
    Ok(())
}

impl CareSettings {
    /// Checks every field: tolerances finite, in [0, 1) (the accept bound in (0, 1)),
    /// `max_sign_iterations` and `max_states` ≥ 1.
    pub fn validate(&self) -> Result<(), DesignError> {
        if self.max_states == 0 {
            return Err(DesignError::InvalidSettings {
                field: "max_states",
                value: "0".into(),
                reason: "at least one state is needed",
            });
        }
        if self.max_sign_iterations == 0 {
            return Err(DesignError::InvalidSettings {
                field: "max_sign_iterations",
                value: "0".into(),
                reason: "at least one iteration is needed",
            });
        }
        check_tol("sign_tolerance", self.sign_tolerance, 1.0)?;
        check_tol("target_residual", self.target_residual, 1.0)?;
        check_tol("accept_residual", self.accept_residual, 1.0)?;
        if self.accept_residual == 0.0 {
            return Err(DesignError::InvalidSettings {
                field: "accept_residual",
                value: "0".into(),
                reason: "must be positive: no floating-point solution has a zero residual",
            });
        }
        check_tol("rank_tolerance", self.rank_tolerance, 1.0)?;
        check_tol(
            "imaginary_axis_tolerance",
            self.imaginary_axis_tolerance,
            1.0,
        )?;
        check_tol("symmetry_tolerance", self.symmetry_tolerance, 1.0)?;
        check_tol("definiteness_tolerance", self.definiteness_tolerance, 1.0)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tolerance_at_its_upper_bound_is_refused_and_just_below_it_accepted() {
        let at_bound = CareSettings {
            rank_tolerance: 1.0,
            ..CareSettings::default()
        };
        match at_bound.validate() {
            Err(DesignError::InvalidSettings { field, .. }) => assert_eq!(field, "rank_tolerance"),
            other => panic!("expected rank_tolerance refused, got {other:?}"),
        }
        let below = CareSettings {
            rank_tolerance: 1.0 - f64::EPSILON,
            ..CareSettings::default()
        };
        assert!(below.validate().is_ok());
    }
}
