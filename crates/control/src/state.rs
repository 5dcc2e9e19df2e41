//! Assembly of the tracking-error state x = (x1, x2, x3) (section 3).
//!
//! - x1 = η − r, the attitude tracking error;
//! - x2 = ẋ1 = W(η)·Ω − ṙ, the error rate, with η̇ = W(η)·Ω the Euler-rate
//!   kinematics (see [`crate::attitude`]);
//! - ẋ3 = x1, the integral of the error, kept by a rectangle rule
//!   x3 ← x3 + h·x1 after each step and clamped to ±`integral_limit_rad_s`
//!   (anti-windup). While the actuators are saturated the integral can also be
//!   frozen (conditional integration).
//!
//! These are the states of eq. 17, ẋ = A·x + B·(u + Δ), on which the LQR law
//! (eq. 22) acts.

use crate::attitude::EulerAngles;
use crate::error::{check_positive, SettingsError};
use crate::Real;
use nalgebra::{SVector, Vector3};

/// The 9-state tracking error of section 3, as named fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorState<T: Real> {
    /// x1 = η − r, rad.
    pub x1: Vector3<T>,
    /// x2 = ẋ1 = W(η)·Ω − ṙ, rad/s.
    pub x2: Vector3<T>,
    /// x3 = ∫x1 dt, rad·s.
    pub x3: Vector3<T>,
}

impl<T: Real> ErrorState<T> {
    /// All zero.
    pub fn zeros() -> Self {
        Self {
            x1: Vector3::zeros(),
            x2: Vector3::zeros(),
            x3: Vector3::zeros(),
        }
    }

    /// The stacked vector x = (x1; x2; x3) ∈ ℝ⁹ of eq. 17.
    pub fn to_vector(&self) -> SVector<T, 9> {
        let mut x = SVector::<T, 9>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.x1);
        x.fixed_rows_mut::<3>(3).copy_from(&self.x2);
        x.fixed_rows_mut::<3>(6).copy_from(&self.x3);
        x
    }
}

/// Flags raised while assembling the state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StateFlags {
    /// |θ| exceeded the pitch guard (Assumption 2, Remark 5); W(η) was evaluated
    /// with cos θ floored, so x2 is only approximate.
    pub near_singularity: bool,
    /// Some component of x3 sits at its anti-windup limit.
    pub integral_clamped: bool,
}

/// Keeps the integral x3 and turns measurements and references into [`ErrorState`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStateAssembler<T: Real> {
    integral_limit_rad_s: Vector3<T>,
    cos_theta_min: T,
    x3: Vector3<T>,
}

impl<T: Real> ErrorStateAssembler<T> {
    /// A new assembler with x3 = 0.
    ///
    /// `integral_limit_rad_s`: anti-windup bound on each |x3| (rad·s, positive;
    /// use a large value to disable). `pitch_guard_rad`: |θ| beyond which the
    /// singularity flag rises, in (0, π/2).
    pub fn new(
        integral_limit_rad_s: Vector3<T>,
        pitch_guard_rad: T,
    ) -> Result<Self, SettingsError> {
        check_positive("state.integral_limit_rad_s", &integral_limit_rad_s)?;
        if !(pitch_guard_rad > T::zero() && pitch_guard_rad < T::frac_pi_2()) {
            return Err(SettingsError::new(
                "state.pitch_guard_rad",
                "must lie strictly between 0 and pi/2",
            ));
        }
        Ok(Self {
            integral_limit_rad_s,
            cos_theta_min: pitch_guard_rad.cos(),
            x3: Vector3::zeros(),
        })
    }

    /// Sets the integral state (e.g. to zero on arming).
    pub fn set_integral(&mut self, x3: Vector3<T>) {
        self.x3 = x3;
    }

    /// The current integral x3.
    pub fn integral(&self) -> Vector3<T> {
        self.x3
    }

    /// Builds x from η (with its sines and cosines), Ω and (r, ṙ) without
    /// changing the integral.
    #[inline]
    pub fn assemble(
        &self,
        attitude: &EulerAngles<T>,
        omega_b_rad_s: &Vector3<T>,
        r_rad: &Vector3<T>,
        r_dot_rad_s: &Vector3<T>,
    ) -> (ErrorState<T>, StateFlags) {
        let (eta_dot, near_singularity) = attitude.euler_rates(omega_b_rad_s, self.cos_theta_min);
        let x1 = attitude.eta_rad - r_rad;
        let x2 = eta_dot - r_dot_rad_s;
        let integral_clamped = self
            .x3
            .iter()
            .zip(self.integral_limit_rad_s.iter())
            .any(|(x, l)| x.abs() >= *l);
        (
            ErrorState {
                x1,
                x2,
                x3: self.x3,
            },
            StateFlags {
                near_singularity,
                integral_clamped,
            },
        )
    }

    /// Advances the integral by the rectangle rule x3 ← clamp(x3 + h·x1).
    pub fn integrate(&mut self, x1: &Vector3<T>, h: T) {
        for i in 0..3 {
            let limit = self.integral_limit_rad_s[i];
            let v = self.x3[i] + h * x1[i];
            self.x3[i] = if v > limit {
                limit
            } else if v < -limit {
                -limit
            } else {
                v
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_state_is_eta_minus_r_and_rate_error() {
        let asm = ErrorStateAssembler::new(Vector3::repeat(1.0_f64), 1.4).unwrap();
        let eta = Vector3::new(0.1, 0.0, 0.3);
        let omega = Vector3::new(0.5, 0.2, -0.1);
        let r = Vector3::new(0.05, 0.01, 0.0);
        let r_dot = Vector3::new(0.1, 0.0, 0.0);
        let (x, flags) = asm.assemble(&EulerAngles::from_angles(&eta), &omega, &r, &r_dot);
        assert_eq!(x.x1, eta - r);
        // theta = 0: W = [[1,0,0],[0,c,-s],[0,s,c]] with phi = 0.1
        let (s, c) = 0.1_f64.sin_cos();
        let expected = Vector3::new(0.5, c * 0.2 + s * 0.1, s * 0.2 - c * 0.1) - r_dot;
        assert!((x.x2 - expected).norm() < 1e-15);
        assert!(!flags.near_singularity && !flags.integral_clamped);
        let v = x.to_vector();
        assert_eq!(v[3], x.x2[0]);
        assert_eq!(v[8], x.x3[2]);
    }

    #[test]
    fn integral_is_clamped_and_flagged() {
        let mut asm = ErrorStateAssembler::new(Vector3::new(0.1_f64, 1.0, 1.0), 1.4).unwrap();
        for _ in 0..100 {
            asm.integrate(&Vector3::new(1.0, -0.5, 0.0), 0.01);
        }
        assert_eq!(asm.integral()[0], 0.1);
        assert!((asm.integral()[1] + 0.5).abs() < 1e-12);
        let z = Vector3::zeros();
        assert!(
            asm.assemble(&EulerAngles::from_angles(&z), &z, &z, &z)
                .1
                .integral_clamped
        );
    }

    #[test]
    fn bad_settings_are_rejected_with_their_field() {
        let e = ErrorStateAssembler::new(Vector3::new(1.0_f64, -1.0, 1.0), 1.4).unwrap_err();
        assert_eq!(e.field, "state.integral_limit_rad_s");
        assert_eq!(e.index, Some(1));
        let e = ErrorStateAssembler::new(Vector3::repeat(1.0_f64), 2.0).unwrap_err();
        assert_eq!(e.field, "state.pitch_guard_rad");
    }
}
