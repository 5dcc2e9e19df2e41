//! The LQR law (eq. 22): u_LQR = −K·x.
//!
//! K (3×9) is K = r⁻¹·Bᵀ·S (eq. 23) with S the stabilising solution of the
//! Riccati equation (eq. 21). The flight code never solves a Riccati equation:
//! the gain is computed offline (crate `hexadob-design`) and handed in.

use crate::error::{check_finite, SettingsError};
use crate::state::ErrorState;
use crate::Real;
use nalgebra::{SMatrix, Vector3};

/// A state-feedback gain K (3×9) acting on x = (x1; x2; x3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrGain<T: Real> {
    /// K, 3×9: columns 0..3 act on x1, 3..6 on x2, 6..9 on x3.
    k: SMatrix<T, 3, 9>,
}

impl<T: Real> LqrGain<T> {
    /// Wraps K, rejecting non-finite entries.
    pub fn new(k: SMatrix<T, 3, 9>) -> Result<Self, SettingsError> {
        check_finite("lqr.k", &k)?;
        Ok(Self { k })
    }

    /// The gain matrix K (3×9).
    pub fn k(&self) -> &SMatrix<T, 3, 9> {
        &self.k
    }

    /// Eq. 22: u_LQR = −K·x, in rad²/s².
    ///
    /// Summed as (K₃·x3 + K₁·x1) + K₂·x2 with K = [K₁ K₂ K₃]: the integral x3
    /// is known when the step starts and the rate error x2 is ready last.
    #[inline]
    pub fn control(&self, x: &ErrorState<T>) -> Vector3<T> {
        let kx = (self.k.fixed_columns::<3>(6) * x.x3 + self.k.fixed_columns::<3>(0) * x.x1)
            + self.k.fixed_columns::<3>(3) * x.x2;
        -kx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_is_minus_k_times_stacked_state() {
        let k = SMatrix::<f64, 3, 9>::from_fn(|i, j| (i * 9 + j) as f64 * 0.5 - 3.0);
        let gain = LqrGain::new(k).unwrap();
        let x = ErrorState {
            x1: Vector3::new(1.0, -2.0, 0.5),
            x2: Vector3::new(0.1, 0.2, 0.3),
            x3: Vector3::new(-1.0, 4.0, 2.0),
        };
        let expected = -(k * x.to_vector());
        assert!((gain.control(&x) - expected).norm() < 1e-12);
    }

    #[test]
    fn non_finite_gain_is_rejected() {
        let mut k = SMatrix::<f64, 3, 9>::zeros();
        k[(1, 4)] = f64::NAN;
        let e = LqrGain::new(k).unwrap_err();
        assert_eq!(e.field, "lqr.k");
    }
}
