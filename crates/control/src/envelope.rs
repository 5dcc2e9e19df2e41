//! The input envelope: which samples [`crate::AttitudeController::step`]
//! accepts.
//!
//! A sample is one call of `step`: a measurement (η with its sines and
//! cosines, Ω), a reference (setpoint p or trajectory r, ṙ, and the
//! collective u_T) and the step size h. It is *accepted* when
//!
//! | quantity | accepted range | default |
//! |---|---|---|
//! | h | [`dt_min_ratio`, `dt_max_ratio`]·(1/f_s), f_s = `rate_hz` | [0.25, 4] design periods |
//! | each of φ, θ, ψ; each setpoint p or trajectory r | ±`max_abs_angle_rad` | ±2π rad |
//! | each Ω_i; each trajectory ṙ_i | ±`max_abs_rate_rad_s` | ±100 rad/s |
//! | sin φ, cos φ, sin θ, cos θ | ±[`TRIG_MAX`] = ±(1 + 2⁻¹⁰) | — |
//! | u_T | finite | — |
//!
//! [`dt_min_ratio`]: InputEnvelope::dt_min_ratio
//! [`dt_max_ratio`]: InputEnvelope::dt_max_ratio
//!
//! Every comparison is written so that NaN fails it, so the envelope also
//! rejects every non-finite number. The defaults: z-y-x Euler angles lie in
//! (−π, π] (θ in [−π/2, π/2]); 2π leaves room for estimators that report
//! angles in [0, 2π) or add noise around ±π. 100 rad/s (5700 °/s) is beyond
//! the full scale of MEMS gyroscopes (±2000 or ±4000 °/s): a larger rate is a
//! broken sensor, not a manoeuvre. A step more than four design periods long
//! is a stall of the loop (integrating the observer and the integral over it
//! with the held input would be wrong); one shorter than a quarter period is a
//! timing fault.
//!
//! What the controller does with a sample outside the envelope is described in
//! [`crate::controller`]: it raises a flag and changes no state. The worst-case
//! magnitudes the envelope admits are what [`crate::bounds`] checks against
//! overflow when the controller is built.

use crate::error::SettingsError;
use crate::Real;

/// The largest |sin| or |cos| accepted in a measurement: 1 + 2⁻¹⁰, room for
/// the rounding of an estimator's own trigonometry, not for garbage.
pub const TRIG_MAX: f64 = 1.0 + 1.0 / 1024.0;

/// Settings of the input envelope, with documented defaults (see the module
/// documentation for the table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputEnvelope<T: Real> {
    /// Design rate f_s, Hz: the rate at which the flight computer steps the
    /// controller. Default 1000 Hz (the paper's and the simulator's).
    pub rate_hz: T,
    /// Shortest accepted step h, in design periods 1/f_s. Default 0.25.
    pub dt_min_ratio: T,
    /// Longest accepted step h, in design periods 1/f_s. Default 4.
    pub dt_max_ratio: T,
    /// Largest accepted |φ|, |θ|, |ψ| of a measurement and of a setpoint or
    /// trajectory, rad. Default 2π.
    pub max_abs_angle_rad: T,
    /// Largest accepted |Ω_i| of a measurement and |ṙ_i| of a trajectory,
    /// rad/s. Default 100 rad/s.
    pub max_abs_rate_rad_s: T,
}

impl<T: Real> InputEnvelope<T> {
    /// The default envelope for a controller stepped at `rate_hz`.
    pub fn at_rate_hz(rate_hz: T) -> Self {
        Self {
            rate_hz,
            dt_min_ratio: T::lit(0.25),
            dt_max_ratio: T::lit(4.0),
            max_abs_angle_rad: T::two_pi(),
            max_abs_rate_rad_s: T::lit(100.0),
        }
    }

    /// Shortest accepted step, s.
    pub fn dt_min_s(&self) -> T {
        self.dt_min_ratio / self.rate_hz
    }

    /// Longest accepted step, s.
    pub fn dt_max_s(&self) -> T {
        self.dt_max_ratio / self.rate_hz
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let positive = |x: T| x.is_finite() && x > T::zero();
        if !positive(self.rate_hz) {
            return Err(SettingsError::new(
                "envelope.rate_hz",
                "must be positive and finite",
            ));
        }
        if !(positive(self.dt_min_ratio) && self.dt_min_ratio <= T::one()) {
            return Err(SettingsError::new(
                "envelope.dt_min_ratio",
                "must lie in (0, 1] (a fraction of the design period)",
            ));
        }
        if !(self.dt_max_ratio.is_finite() && self.dt_max_ratio >= T::one()) {
            return Err(SettingsError::new(
                "envelope.dt_max_ratio",
                "must be finite and at least 1 (design periods)",
            ));
        }
        if !(positive(self.dt_min_s()) && self.dt_max_s().is_finite()) {
            return Err(SettingsError::new(
                "envelope.rate_hz",
                "gives a step range [dt_min_ratio, dt_max_ratio]/rate_hz that is not representable",
            ));
        }
        if !positive(self.max_abs_angle_rad) {
            return Err(SettingsError::new(
                "envelope.max_abs_angle_rad",
                "must be positive and finite",
            ));
        }
        if !positive(self.max_abs_rate_rad_s) {
            return Err(SettingsError::new(
                "envelope.max_abs_rate_rad_s",
                "must be positive and finite",
            ));
        }
        Ok(())
    }
}

/// The envelope as the step tests it: the limits in the working precision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Envelope<T: Real> {
    dt_min_s: T,
    dt_max_s: T,
    angle: T,
    rate: T,
    trig: T,
}

impl<T: Real> Envelope<T> {
    /// The limits of validated settings.
    pub(crate) fn new(settings: &InputEnvelope<T>) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self {
            dt_min_s: settings.dt_min_s(),
            dt_max_s: settings.dt_max_s(),
            angle: settings.max_abs_angle_rad,
            rate: settings.max_abs_rate_rad_s,
            trig: T::lit(TRIG_MAX),
        })
    }

    /// Whether h lies in [dt_min, dt_max] (false for NaN).
    #[inline(always)]
    pub(crate) fn dt_ok(&self, dt_s: T) -> bool {
        (dt_s >= self.dt_min_s) & (dt_s <= self.dt_max_s)
    }

    /// Whether |x| ≤ the angle limit (false for NaN).
    #[inline(always)]
    pub(crate) fn angle_ok(&self, x: T) -> bool {
        x.abs() <= self.angle
    }

    /// Whether |x| ≤ the rate limit (false for NaN).
    #[inline(always)]
    pub(crate) fn rate_ok(&self, x: T) -> bool {
        x.abs() <= self.rate
    }

    /// Whether |x| ≤ [`TRIG_MAX`] (false for NaN).
    #[inline(always)]
    pub(crate) fn trig_ok(&self, x: T) -> bool {
        x.abs() <= self.trig
    }
}

/// `x` clipped to ±`limit`; NaN becomes 0.
#[inline(always)]
pub(crate) fn clip<T: Real>(x: T, limit: T) -> T {
    if x > limit {
        limit
    } else if x < -limit {
        -limit
    } else if x <= limit {
        x
    } else {
        T::zero()
    }
}

/// `x` clamped to ±`limit` by two comparisons (a NaN passes through: for
/// values that cannot be NaN).
#[inline(always)]
pub(crate) fn clamp_abs<T: Real>(x: T, limit: T) -> T {
    let y = if x > limit { limit } else { x };
    if y < -limit {
        -limit
    } else {
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_limits() {
        let s = InputEnvelope::at_rate_hz(1000.0_f64);
        assert_eq!(s.dt_min_s(), 0.25e-3);
        assert_eq!(s.dt_max_s(), 4.0e-3);
        let e = Envelope::new(&s).unwrap();
        assert!(e.dt_ok(1e-3) && e.dt_ok(0.25e-3) && e.dt_ok(4e-3));
        for bad in [0.0, -1e-3, 4.0001e-3, 0.2e-3, 10.0, f64::NAN, f64::INFINITY] {
            assert!(!e.dt_ok(bad), "{bad}");
        }
        assert!(e.angle_ok(-core::f64::consts::TAU) && !e.angle_ok(6.3) && !e.angle_ok(f64::NAN));
        assert!(e.rate_ok(100.0) && !e.rate_ok(-100.5) && !e.rate_ok(f64::NEG_INFINITY));
        assert!(e.trig_ok(1.0 + 1e-6) && !e.trig_ok(1.01));
    }

    #[test]
    fn bad_settings_name_their_field() {
        let ok = InputEnvelope::at_rate_hz(400.0_f32);
        type Edit = fn(&mut InputEnvelope<f32>);
        // Zero is not positive: a zero angle or rate limit would reject every
        // sample, a zero dt_min_ratio would accept a step of zero length.
        let cases: [(Edit, &str); 9] = [
            (|s| s.rate_hz = 0.0, "envelope.rate_hz"),
            (|s| s.dt_min_ratio = 0.0, "envelope.dt_min_ratio"),
            (|s| s.max_abs_angle_rad = 0.0, "envelope.max_abs_angle_rad"),
            (
                |s| s.max_abs_rate_rad_s = 0.0,
                "envelope.max_abs_rate_rad_s",
            ),
            (|s| s.dt_min_ratio = 1.5, "envelope.dt_min_ratio"),
            (|s| s.dt_max_ratio = 0.5, "envelope.dt_max_ratio"),
            (|s| s.rate_hz = 1e-38, "envelope.rate_hz"),
            (
                |s| s.max_abs_angle_rad = f32::NAN,
                "envelope.max_abs_angle_rad",
            ),
            (
                |s| s.max_abs_rate_rad_s = -1.0,
                "envelope.max_abs_rate_rad_s",
            ),
        ];
        for (edit, field) in cases {
            let mut s = ok;
            edit(&mut s);
            assert_eq!(s.validate().unwrap_err().field, field);
        }
        assert!(ok.validate().is_ok());
    }

    #[test]
    fn clip_bounds_and_zeroes_nan() {
        assert_eq!(clip(5.0_f64, 2.0), 2.0);
        assert_eq!(clip(-5.0_f64, 2.0), -2.0);
        assert_eq!(clip(1.5_f64, 2.0), 1.5);
        assert_eq!(clip(f64::NAN, 2.0), 0.0);
    }

    #[test]
    fn clamp_abs_bounds_and_passes_nan() {
        assert_eq!(clamp_abs(5.0_f64, 2.0), 2.0);
        assert_eq!(clamp_abs(-5.0_f64, 2.0), -2.0);
        assert_eq!(clamp_abs(1.5_f64, 2.0), 1.5);
        assert_eq!(clamp_abs(-1.5_f64, 2.0), -1.5);
        assert!(clamp_abs(f64::NAN, 2.0).is_nan());
    }
}
