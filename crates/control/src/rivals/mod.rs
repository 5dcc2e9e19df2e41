//! The rival controllers: what a reader flies today, on the same plant and
//! behind the same [`FlightController`](crate::interface::FlightController)
//! interface as the paper's LQR + disturbance observer.
//!
//! | module | controller | reads | flies in |
//! |---|---|---|---|
//! | [`px4`] | PX4's quaternion attitude P + rate PID cascade | attitude, gyro | PX4 (v1.14/v1.15) |
//! | [`indi`] | incremental nonlinear dynamic inversion | attitude, gyro, rotor speeds (optional) | Paparazzi (`stabilization_indi`) |
//! | [`adrc`] | linear active disturbance rejection control per axis | Euler angles | Gao's bandwidth-parameterised LADRC |
//!
//! All of them are `no_std`, allocate nothing, are generic over `f32`/`f64`,
//! validate their settings at build (errors name the field), never fail or
//! panic in `step`, reject a non-finite or out-of-envelope sample with a flag
//! and no state update, keep their integrators and observer states bounded,
//! and command u of eq. 10 in rad²/s² (see [`crate::interface`]).
//!
//! Symbols beyond the crate's: Ω_sp a rate setpoint, τ_n PX4's normalised
//! torque, g its scale to u, α a filtered angular acceleration, G1 (G2) the
//! control (rotor-inertia) effectiveness of INDI, ν a virtual angular
//! acceleration, ω_o and ω_c ADRC's observer and controller bandwidths, b0 its
//! input gain, z = (z1, z2, z3) its ESO states.

pub mod adrc;
pub mod filters;
pub mod indi;
pub mod px4;
pub mod px4_params;
pub mod quat;

pub use adrc::{AdrcController, AdrcSettings, EsoDiscretization};
pub use indi::{IndiController, IndiSettings};
pub use px4::Px4Controller;
pub use px4_params::{px4_torque_scale, ParamError, Px4Params, Px4Settings};

use crate::error::SettingsError;
use crate::mixer::{effectiveness, MixerLimits, RotorGeometry, ROTORS};
use crate::Real;
use nalgebra::Vector3;

/// The largest |u| each axis can get on its own with the collective at mid
/// range: Σᵢ |M_axis,i|·(ω_max² − ω_min²)/2 (eqs. 8–10), rad²/s². A natural
/// bound on a controller's output: beyond it no rotor speeds deliver the axis.
pub fn torque_authority<T: Real>(
    geometry: &RotorGeometry<T>,
    limits: &MixerLimits<T>,
) -> Result<Vector3<T>, SettingsError> {
    limits.validate()?;
    let m = effectiveness(geometry);
    if !m.iter().all(|x| x.is_finite()) {
        return Err(SettingsError::new("mixer.geometry", "must be finite"));
    }
    let lo = limits.speed_min_rad_s.to_f64();
    let hi = limits.speed_max_rad_s.to_f64();
    let half_span = (hi * hi - lo * lo) / 2.0;
    let mut out = Vector3::zeros();
    for axis in 0..3 {
        let sum: f64 = (0..ROTORS).map(|i| m[(axis + 1, i)].to_f64().abs()).sum();
        if !(sum > 0.0) {
            return Err(SettingsError::at(
                "mixer.geometry",
                axis,
                "no rotor acts on this axis",
            ));
        }
        out[axis] = T::lit(sum * half_span);
    }
    Ok(out)
}

/// Whether the delivered input fell short of the request on some axis, by
/// more than rounding (64 ε of the axis' scale).
#[inline]
pub(crate) fn short_of_request<T: Real>(
    requested: &Vector3<T>,
    delivered: &Vector3<T>,
    scale: &Vector3<T>,
) -> bool {
    let tol = T::default_epsilon() * T::lit(64.0);
    (0..3).any(|i| (requested[i] - delivered[i]).abs() > tol * scale[i])
}

/// x clamped to [lo, hi] (NaN stays NaN; callers pass finite values).
#[inline(always)]
pub(crate) fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// Clamps each component to ±limit; returns whether any was clamped.
#[inline]
pub(crate) fn clamp_abs<T: Real>(v: &mut Vector3<T>, limit: &Vector3<T>) -> bool {
    let mut hit = false;
    for i in 0..3 {
        let c = clamp(v[i], -limit[i], limit[i]);
        hit |= c != v[i];
        v[i] = c;
    }
    hit
}

/// Checks that `x` is positive and finite.
pub(crate) fn check_positive_scalar<T: Real>(
    field: &'static str,
    x: T,
) -> Result<(), SettingsError> {
    if x.is_finite() && x > T::zero() {
        Ok(())
    } else {
        Err(SettingsError::new(field, "must be positive and finite"))
    }
}

/// Checks, in `f64`, that a worst-case magnitude computed from the settings
/// stays far (10³×) below the largest finite value of the working type, so
/// no intermediate of the step can overflow to infinity.
pub(crate) fn check_no_overflow<T: Real>(
    field: &'static str,
    worst_case: f64,
) -> Result<(), SettingsError> {
    let max = T::max_value().map(|m| m.to_f64()).unwrap_or(f64::MAX);
    if worst_case.is_finite() && worst_case < max / 1e3 {
        Ok(())
    } else {
        Err(SettingsError::new(
            field,
            "would let the step's intermediate values overflow the number type",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hexarotor_authority_is_row_sums_times_half_span() {
        let limits = MixerLimits {
            speed_min_rad_s: 1000.0_f64,
            speed_max_rad_s: 4000.0,
        };
        let a = torque_authority(&RotorGeometry::hexarotor_eq9(), &limits).unwrap();
        let half = (4000.0f64.powi(2) - 1000.0f64.powi(2)) / 2.0;
        // Row sums of |M| (eq. 10): roll 4*(1/2) + 2*1 = 4, pitch 4*sqrt3/2, yaw 6.
        assert!((a[0] - 4.0 * half).abs() < 1e-6);
        assert!((a[1] - 2.0 * 3f64.sqrt() * half).abs() < 1e-6);
        assert!((a[2] - 6.0 * half).abs() < 1e-6);
    }

    #[test]
    fn overflow_check_depends_on_the_number_type() {
        assert!(check_no_overflow::<f64>("x", 1e306).is_err());
        assert!(check_no_overflow::<f64>("x", 1e300).is_ok());
        assert!(check_no_overflow::<f64>("x", 1e40).is_ok());
        assert!(check_no_overflow::<f32>("x", 1e40).is_err());
        assert!(check_no_overflow::<f32>("x", f64::NAN).is_err());
    }
}
