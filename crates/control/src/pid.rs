//! A per-axis PID law on the same error signals, the classic baseline.
//!
//! u_i = −(k_p,i·x1_i + k_i,i·x3_i + k_d,i·x2_i) for each axis i, with x1, x2,
//! x3 the errors of section 3 (x2 = ẋ1 is the derivative, x3 = ∫x1 the
//! integral). It is a diagonal special case of u = −K·x, but tuned axis by axis
//! without a model of the coupling, as most flight stacks are.
//!
//! [`PidGains::pole_placement`] tunes it from a bandwidth: for the nominal
//! axis ẍ1 = V^N·u, the characteristic polynomial s³ + V·k_d·s² + V·k_p·s +
//! V·k_i is made (s + ω_c)³, i.e. k_d = 3ω_c/V, k_p = 3ω_c²/V, k_i = ω_c³/V.

use crate::error::{check_positive, SettingsError};
use crate::state::ErrorState;
use crate::Real;
use nalgebra::{SMatrix, Vector3};

/// Per-axis PID gains, in rad²/s² of input per rad (k_p), per rad/s (k_d) and per rad·s (k_i).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains<T: Real> {
    /// Proportional gains on x1.
    pub kp: Vector3<T>,
    /// Integral gains on x3.
    pub ki: Vector3<T>,
    /// Derivative gains on x2.
    pub kd: Vector3<T>,
}

impl<T: Real> PidGains<T> {
    /// Places the three closed-loop poles of each nominal axis at −ω_c.
    pub fn pole_placement(
        v_nominal: &Vector3<T>,
        bandwidth_rad_s: &Vector3<T>,
    ) -> Result<Self, SettingsError> {
        check_positive("pid.v_nominal", v_nominal)?;
        check_positive("pid.bandwidth_rad_s", bandwidth_rad_s)?;
        let three = T::lit(3.0);
        let w = bandwidth_rad_s;
        Ok(Self {
            kp: (w.component_mul(w) * three).component_div(v_nominal),
            ki: w.component_mul(w).component_mul(w).component_div(v_nominal),
            kd: (w * three).component_div(v_nominal),
        })
    }

    /// Checks that all gains are finite and non-negative.
    pub fn validate(&self) -> Result<(), SettingsError> {
        for (field, v) in [
            ("pid.kp", &self.kp),
            ("pid.ki", &self.ki),
            ("pid.kd", &self.kd),
        ] {
            for (i, x) in v.iter().enumerate() {
                if !(x.is_finite() && *x >= T::zero()) {
                    return Err(SettingsError::at(
                        field,
                        i,
                        "must be finite and non-negative",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The equivalent 3×9 state-feedback gain K = [diag(k_p), diag(k_d), diag(k_i)].
    pub fn to_gain_matrix(&self) -> SMatrix<T, 3, 9> {
        let mut k = SMatrix::<T, 3, 9>::zeros();
        for i in 0..3 {
            k[(i, i)] = self.kp[i];
            k[(i, i + 3)] = self.kd[i];
            k[(i, i + 6)] = self.ki[i];
        }
        k
    }
}

/// The PID law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidLaw<T: Real> {
    gains: PidGains<T>,
}

impl<T: Real> PidLaw<T> {
    /// A PID law with validated gains.
    pub fn new(gains: PidGains<T>) -> Result<Self, SettingsError> {
        gains.validate()?;
        Ok(Self { gains })
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains<T> {
        &self.gains
    }

    /// u = −(k_p∘x1 + k_i∘x3 + k_d∘x2), rad²/s².
    #[inline]
    pub fn control(&self, x: &ErrorState<T>) -> Vector3<T> {
        -(self.gains.kp.component_mul(&x.x1)
            + self.gains.ki.component_mul(&x.x3)
            + self.gains.kd.component_mul(&x.x2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_placement_gives_a_triple_pole() {
        let v: Vector3<f64> = Vector3::new(2.0e-6, 2.0e-6, 6.0e-9);
        let w: Vector3<f64> = Vector3::new(4.0, 4.0, 2.0);
        let g = PidGains::pole_placement(&v, &w).unwrap();
        for i in 0..3 {
            // s^3 + V kd s^2 + V kp s + V ki evaluated at s = -w must vanish, as must
            // its first two derivatives (a triple root).
            let (a2, a1, a0) = (v[i] * g.kd[i], v[i] * g.kp[i], v[i] * g.ki[i]);
            let s = -w[i];
            let p = s * s * s + a2 * s * s + a1 * s + a0;
            let dp = 3.0 * s * s + 2.0 * a2 * s + a1;
            let ddp = 6.0 * s + 2.0 * a2;
            let scale = w[i].powi(3);
            assert!(p.abs() < 1e-9 * scale && dp.abs() < 1e-9 * scale && ddp.abs() < 1e-9 * scale);
        }
    }

    #[test]
    fn law_equals_its_gain_matrix() {
        let g = PidGains {
            kp: Vector3::new(1.0, 2.0, 3.0),
            ki: Vector3::new(0.1, 0.2, 0.3),
            kd: Vector3::new(5.0, 6.0, 7.0),
        };
        let law = PidLaw::new(g).unwrap();
        let x = ErrorState {
            x1: Vector3::new(0.1, -0.2, 0.3),
            x2: Vector3::new(1.0, 0.5, -0.5),
            x3: Vector3::new(-0.01, 0.02, 0.0),
        };
        assert!((law.control(&x) + g.to_gain_matrix() * x.to_vector()).norm() < 1e-12);
        let mut bad = g;
        bad.kd[2] = -1.0;
        assert_eq!(PidLaw::new(bad).unwrap_err().field, "pid.kd");
    }
}
