//! When a closed-loop run has diverged, and the error that says when and why.
//!
//! After each controller step the loop of [`crate::run`] checks the plant's
//! state: it diverged when the state stops being finite, when |θ| reaches
//! `max_abs_pitch_deg` (the Euler-angle error model is singular at 90°,
//! Assumption 2, Remark 5), or when a true body rate leaves the flight code's
//! input envelope (`max_abs_rate_rad_s`: beyond it the controller holds its
//! last command, so the loop is open). A fast test runs every step; the
//! reason is worked out only once it fails.

use crate::error::SimError;
use crate::plant::AttitudeState;
use hexadob_design::error::Num;
use nalgebra::Vector3;

/// The limits a run's state must stay within.
#[derive(Debug, Clone, Copy)]
pub(super) struct DivergenceLimits {
    /// |θ| must stay below this, rad.
    pub(super) max_pitch_rad: f64,
    /// Every |Ω_i| must stay at or below this, rad/s.
    pub(super) max_rate_rad_s: f64,
}

impl DivergenceLimits {
    /// `Ok` while `state` (with Euler angles `eta`) is within the limits at
    /// `t_s`; [`SimError::Diverged`] saying why otherwise.
    #[inline]
    pub(super) fn check(
        &self,
        state: &AttitudeState,
        t_s: f64,
        eta: &Vector3<f64>,
    ) -> Result<(), SimError> {
        let (q, w) = (&state.q_ib.coords, &state.omega_b_rad_s);
        // Fast path: the quaternion is finite (its sum is, unless a component is not),
        // every rate is within the envelope (false for NaN) and the pitch is in range.
        let q_sum = q[0] + q[1] + q[2] + q[3];
        if q_sum.is_finite()
            && w[0].abs() <= self.max_rate_rad_s
            && w[1].abs() <= self.max_rate_rad_s
            && w[2].abs() <= self.max_rate_rad_s
            && eta[1].abs() < self.max_pitch_rad
        {
            return Ok(());
        }
        self.divergence(state, t_s, eta)
    }

    /// Why the state failed the fast test of [`DivergenceLimits::check`], if it diverged.
    #[cold]
    fn divergence(
        &self,
        state: &AttitudeState,
        t_s: f64,
        eta: &Vector3<f64>,
    ) -> Result<(), SimError> {
        let finite = state.q_ib.coords.iter().all(|x| x.is_finite())
            && state.omega_b_rad_s.iter().all(|x| x.is_finite());
        if !finite {
            return Err(SimError::Diverged {
                t_s,
                reason: "the vehicle state became non-finite (NaN or infinite): the closed loop is unstable".into(),
            });
        }
        let theta = eta[1];
        if theta.abs() >= self.max_pitch_rad {
            return Err(SimError::Diverged {
                t_s,
                reason: format!(
                    "pitch reached {:.2} deg, beyond max_abs_pitch_deg = {:.2}: the Euler-angle \
                     error model is singular at 90 deg (Assumption 2, Remark 5)",
                    theta.to_degrees(),
                    self.max_pitch_rad.to_degrees()
                ),
            });
        }
        let rate = state.omega_b_rad_s.amax();
        if rate > self.max_rate_rad_s {
            return Err(SimError::Diverged {
                t_s,
                reason: format!(
                    "body rate reached {} rad/s, beyond the {} rad/s of the flight code's input \
                     envelope (it holds its last command from there): the closed loop is lost",
                    Num(rate),
                    Num(self.max_rate_rad_s)
                ),
            });
        }
        Ok(())
    }
}
