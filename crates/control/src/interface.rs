//! The common controller interface: what a simulator (or a flight computer's
//! fixed-rate loop) drives for every attitude controller in this crate.
//!
//! ```text
//!   SensorData ──┐                       ┌──> Output { u, u_T, flags } ──> mixer (eqs. 8–10) ──> ω_i²
//!   Reference ───┼──> FlightController ──┤
//!   dt ──────────┘        ▲              └──────────────────────────────────────────┐
//!                         └──── Delivered { u } (what the rotors produced, next step) ┘
//! ```
//!
//! ## The command: u of eq. 10, in rad²/s²
//! Every controller outputs the attitude input u = (u_φ, u_θ, u_ψ) in
//! rotor-speed-squared units (eq. 10, J⁻¹τ = V·u of eq. 11) and the collective
//! u_T = Σ ω_i² (eq. 8) it was asked for. That is the form the crate's
//! [`Mixer`](crate::Mixer) allocates, the form the paper's LQR + observer
//! produces, and a form each rival reaches without loss:
//! - PX4 computes a normalised torque τ_n (±1 = full normalised authority of its
//!   allocator) and maps it through its allocator's effectiveness scale,
//!   u = g ∘ τ_n ([`crate::rivals::px4`] documents g);
//! - INDI and ADRC invert a control effectiveness in rad/s² per rad²/s², which is
//!   V^N (eq. 11) itself.
//!
//! A normalised torque alone would need every controller to know PX4's
//! scaling; u needs nothing but the airframe's V, which all of them already use.
//!
//! ## Saturation feedback
//! After allocating, the caller may report what the rotors delivered with
//! [`FlightController::delivered`] ([`Delivered::from_allocation`] reads it
//! off the mixer). Controllers use it at their next step: PX4 freezes its rate
//! integrators per axis and direction (its allocator-saturation anti-windup),
//! INDI propagates its actuator model with it, ADRC feeds it to its ESO. Without
//! the call a controller assumes its request was delivered.
//!
//! ## Flags and bad input
//! `step` never fails and never panics. A non-finite or out-of-envelope
//! sample ([`SensorEnvelope`]) or reference raises
//! [`StepFlags::invalid_input`]; a step size that is not finite and positive
//! raises [`StepFlags::invalid_dt`]; either way the previous output is returned
//! and no state advances, so one bad sample cannot poison the controller.
//!
//! The paper's [`AttitudeController`] implements the trait too; it allocates
//! with its own mixer (when configured) inside its step and therefore ignores
//! [`Delivered`].

use crate::attitude::{quaternion_from_euler_zyx, Attitude, EulerAngles};
use crate::controller::{AttitudeController, Measurement, Reference};
use crate::error::SettingsError;
use crate::mixer::{Allocation, ROTORS};
use crate::Real;
use nalgebra::{UnitQuaternion, Vector3};

/// One sensor sample, the same for every controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorData<T: Real> {
    /// Attitude from the estimator (Euler angles or quaternion).
    pub attitude: Attitude<T>,
    /// Body angular velocity Ω from the gyro, rad/s.
    pub omega_b_rad_s: Vector3<T>,
    /// Rotor speeds ω_i measured by the ESCs, rad/s, when they report them
    /// (INDI then takes its actuator state from them).
    pub rotor_speed_rad_s: Option<[T; ROTORS]>,
}

impl<T: Real> From<Measurement<T>> for SensorData<T> {
    fn from(m: Measurement<T>) -> Self {
        Self {
            attitude: m.attitude,
            omega_b_rad_s: m.omega_b_rad_s,
            rotor_speed_rad_s: None,
        }
    }
}

/// Conditions raised in one step. None of them stops the controller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepFlags {
    /// A sensor value or the reference was not finite or lay outside the
    /// [`SensorEnvelope`]: the previous output was returned, no state advanced.
    pub invalid_input: bool,
    /// The step size was not finite and positive (or outside the range the
    /// controller's discretisation accepts): the previous output was returned,
    /// no state advanced.
    pub invalid_dt: bool,
    /// A rate setpoint was clamped to its limit (PX4 `MC_*RATE_MAX`, INDI's maximum rate).
    pub rate_limited: bool,
    /// An integrator or observer state sits at its bound, or integration was
    /// frozen by saturation.
    pub state_limited: bool,
    /// The output was clamped to the controller's own input bound.
    pub output_limited: bool,
    /// The last report of [`FlightController::delivered`] showed a torque
    /// input that the rotors could not deliver.
    pub actuator_saturated: bool,
    /// An Euler-angle law near θ = ±90° (Assumption 2, Remark 5).
    pub near_singularity: bool,
}

impl StepFlags {
    /// True when no flag is raised.
    pub fn is_nominal(&self) -> bool {
        *self == StepFlags::default()
    }
}

/// The output of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<T: Real> {
    /// The requested attitude input u = (u_φ, u_θ, u_ψ) of eq. 10, rad²/s².
    pub u: Vector3<T>,
    /// The requested collective u_T = Σ ω_i² (eq. 8), rad²/s², from the reference.
    pub u_t: T,
    /// Conditions raised in this step.
    pub flags: StepFlags,
}

impl<T: Real> Output<T> {
    /// Zero torque input and collective, no flags (before the first step).
    pub fn idle() -> Self {
        Self {
            u: Vector3::zeros(),
            u_t: T::zero(),
            flags: StepFlags::default(),
        }
    }
}

impl<T: Real> Output<T> {
    /// The output held over a rejected step: the same numbers, the
    /// invalid-input and invalid-dt flags set as given.
    pub(crate) fn hold(&mut self, invalid_input: bool, invalid_dt: bool) -> Self {
        self.flags.invalid_input = invalid_input;
        self.flags.invalid_dt = invalid_dt;
        *self
    }
}

/// What the rotors delivered for the last [`Output`], in the units of u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Delivered<T: Real> {
    /// The attitude input the rotor speeds produce (eq. 10 forward), rad²/s².
    pub u: Vector3<T>,
}

impl<T: Real> Delivered<T> {
    /// Reads the delivered input off a mixer allocation.
    pub fn from_allocation<const N: usize>(allocation: &Allocation<T, N>) -> Self {
        Self { u: allocation.u }
    }
}

/// The interface every attitude controller offers to the loop that runs it.
///
/// Settings are validated when a controller is built (each controller's
/// `new` returns a [`SettingsError`] naming the field); after that nothing
/// here can fail.
pub trait FlightController<T: Real> {
    /// A short name for reports ("lqr+dob", "px4", "indi", "adrc").
    fn name(&self) -> &'static str;

    /// One fixed-rate step of length `dt_s` (the sample period). Never fails,
    /// never panics; see [`StepFlags`].
    fn step(&mut self, sensors: &SensorData<T>, reference: &Reference<T>, dt_s: T) -> Output<T>;

    /// Reports what the rotors delivered for the last output; used at the next step.
    fn delivered(&mut self, delivered: &Delivered<T>);

    /// Back to the state after construction.
    fn reset(&mut self);
}

/// The physical envelope of the sensor samples a controller accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorEnvelope<T: Real> {
    /// Gyro full-scale range: |Ω_i| above it is rejected, rad/s. Default 2000 °/s.
    pub max_rate_rad_s: T,
    /// Highest plausible measured rotor speed, rad/s. Default 20 000 rad/s.
    pub max_rotor_speed_rad_s: T,
    /// Largest accepted deviation of a measured quaternion's norm from 1. Default 0.01.
    pub quaternion_norm_tolerance: T,
}

impl<T: Real> Default for SensorEnvelope<T> {
    fn default() -> Self {
        Self {
            max_rate_rad_s: T::lit(2000f64.to_radians()),
            max_rotor_speed_rad_s: T::lit(20_000.0),
            quaternion_norm_tolerance: T::lit(0.01),
        }
    }
}

impl<T: Real> SensorEnvelope<T> {
    /// Checks that every bound is positive and finite (and the quaternion
    /// tolerance below 0.5); errors carry the names in `fields`.
    pub fn validate(&self, fields: &EnvelopeFields) -> Result<(), SettingsError> {
        for (field, x) in [
            (fields.max_rate, self.max_rate_rad_s),
            (fields.max_rotor_speed, self.max_rotor_speed_rad_s),
            (
                fields.quaternion_norm_tolerance,
                self.quaternion_norm_tolerance,
            ),
        ] {
            if !(x.is_finite() && x > T::zero()) {
                return Err(SettingsError::new(field, "must be positive and finite"));
            }
        }
        if !(self.quaternion_norm_tolerance < T::lit(0.5)) {
            return Err(SettingsError::new(
                fields.quaternion_norm_tolerance,
                "must be below 0.5",
            ));
        }
        Ok(())
    }
}

/// The field names a controller's [`SensorEnvelope`] is reported under.
#[derive(Clone, Copy, Debug)]
pub struct EnvelopeFields {
    /// Name of `max_rate_rad_s`.
    pub max_rate: &'static str,
    /// Name of `max_rotor_speed_rad_s`.
    pub max_rotor_speed: &'static str,
    /// Name of `quaternion_norm_tolerance`.
    pub quaternion_norm_tolerance: &'static str,
}

/// A sensor sample that passed the envelope, with the attitude in the forms
/// the controllers use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CheckedSensors<T: Real> {
    /// Body-to-inertial attitude, normalised.
    pub q_ib: UnitQuaternion<T>,
    /// Ω, rad/s.
    pub omega_b_rad_s: Vector3<T>,
    /// Measured rotor speeds, rad/s.
    pub rotor_speed_rad_s: Option<[T; ROTORS]>,
}

impl<T: Real> SensorEnvelope<T> {
    /// The sample as a quaternion attitude, or `None` when any value is not
    /// finite or lies outside the envelope.
    pub(crate) fn check(&self, s: &SensorData<T>) -> Option<CheckedSensors<T>> {
        if !s
            .omega_b_rad_s
            .iter()
            .all(|w| w.is_finite() && w.abs() <= self.max_rate_rad_s)
        {
            return None;
        }
        if let Some(w) = &s.rotor_speed_rad_s {
            if !w
                .iter()
                .all(|x| x.is_finite() && *x >= T::zero() && *x <= self.max_rotor_speed_rad_s)
            {
                return None;
            }
        }
        let q_ib = match s.attitude {
            Attitude::Quaternion { q_ib } => {
                let q = q_ib.into_inner();
                let n2 = q.norm_squared();
                let tol = self.quaternion_norm_tolerance;
                // |‖q‖ − 1| ≤ tol, tested on ‖q‖² (also rejects NaN).
                let lo = (T::one() - tol) * (T::one() - tol);
                let hi = (T::one() + tol) * (T::one() + tol);
                if !(n2 >= lo && n2 <= hi) {
                    return None;
                }
                UnitQuaternion::new_normalize(q)
            }
            Attitude::Euler { eta_rad } => {
                if !eta_rad.iter().all(|x| x.is_finite()) {
                    return None;
                }
                quaternion_from_euler_zyx(&eta_rad)
            }
            Attitude::Resolved(e) => {
                if !e.is_finite() {
                    return None;
                }
                quaternion_from_euler_zyx(&e.eta_rad)
            }
        };
        Some(CheckedSensors {
            q_ib,
            omega_b_rad_s: s.omega_b_rad_s,
            rotor_speed_rad_s: s.rotor_speed_rad_s,
        })
    }

    /// The sample as z-y-x Euler angles with their sines and cosines, or
    /// `None` when it fails the envelope.
    pub(crate) fn check_euler(&self, s: &SensorData<T>) -> Option<(EulerAngles<T>, Vector3<T>)> {
        let checked = self.check(s)?;
        let euler = match s.attitude {
            Attitude::Euler { eta_rad } => EulerAngles::from_angles(&eta_rad),
            Attitude::Resolved(e) => e,
            Attitude::Quaternion { .. } => EulerAngles::from_quaternion(&checked.q_ib),
        };
        Some((euler, checked.omega_b_rad_s))
    }
}

/// The reference as every rival reads it: r and ṙ (zero for a setpoint) and u_T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ReferenceSample<T: Real> {
    /// r = (φ, θ, ψ), rad.
    pub r_rad: Vector3<T>,
    /// ṙ, rad/s (zero for a setpoint).
    pub r_dot_rad_s: Vector3<T>,
    /// u_T, rad²/s².
    pub u_t: T,
}

impl<T: Real> ReferenceSample<T> {
    /// Reads a [`Reference`]; `None` if any number is not finite.
    pub(crate) fn read(reference: &Reference<T>) -> Option<Self> {
        let s = match *reference {
            Reference::Setpoint { p_rad, u_t } => Self {
                r_rad: p_rad,
                r_dot_rad_s: Vector3::zeros(),
                u_t,
            },
            Reference::Trajectory {
                r_rad,
                r_dot_rad_s,
                u_t,
            } => Self {
                r_rad,
                r_dot_rad_s,
                u_t,
            },
        };
        let finite = s
            .r_rad
            .iter()
            .chain(s.r_dot_rad_s.iter())
            .all(|x| x.is_finite())
            && s.u_t.is_finite();
        finite.then_some(s)
    }
}

/// Whether a step size is usable: finite and positive.
#[inline]
pub(crate) fn dt_ok<T: Real>(dt_s: T) -> bool {
    dt_s.is_finite() && dt_s > T::zero()
}

/// The gate a rival's `step` opens with: the checked sensors `checked` (what
/// its envelope accepted) and the reference, when both are usable and `dt_s`
/// is; otherwise `Err` with the last output held, its flags saying whether
/// the input or the step size was refused.
pub(crate) fn admit<T: Real, S>(
    last: &mut Output<T>,
    checked: Option<S>,
    reference: &Reference<T>,
    dt_s: T,
) -> Result<(S, ReferenceSample<T>), Output<T>> {
    let dt_valid = dt_ok(dt_s);
    match (checked, ReferenceSample::read(reference), dt_valid) {
        (Some(s), Some(r), true) => Ok((s, r)),
        (checked, r, _) => Err(last.hold(checked.is_none() || r.is_none(), !dt_valid)),
    }
}

impl<T: Real, const N: usize> FlightController<T> for AttitudeController<T, N> {
    fn name(&self) -> &'static str {
        if self.settings().observer.enabled {
            "lqr+dob"
        } else {
            "lqr"
        }
    }

    fn step(&mut self, sensors: &SensorData<T>, reference: &Reference<T>, dt_s: T) -> Output<T> {
        let measurement = Measurement {
            attitude: sensors.attitude,
            omega_b_rad_s: sensors.omega_b_rad_s,
        };
        let u_t = match *reference {
            Reference::Setpoint { u_t, .. } | Reference::Trajectory { u_t, .. } => u_t,
        };
        let c = AttitudeController::step(self, &measurement, reference, dt_s);
        let f = c.flags;
        Output {
            u: c.u,
            u_t: if u_t.is_finite() { u_t } else { c.u_t },
            flags: StepFlags {
                invalid_input: f.invalid_input,
                invalid_dt: f.invalid_dt,
                rate_limited: false,
                state_limited: f.integral_clamped,
                output_limited: false,
                actuator_saturated: f.torque_limited(),
                near_singularity: f.near_singularity,
            },
        }
    }

    /// Ignored: the controller allocates with its own mixer inside its step
    /// (configure [`crate::ControllerSettings::mixer`]).
    fn delivered(&mut self, _delivered: &Delivered<T>) {}

    fn reset(&mut self) {
        AttitudeController::reset(self);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn envelope() -> SensorEnvelope<f64> {
        SensorEnvelope::default()
    }

    #[test]
    fn envelope_rejects_non_finite_and_out_of_range_samples() {
        let ok = SensorData {
            attitude: Attitude::Euler {
                eta_rad: Vector3::new(0.1, -0.2, 3.0),
            },
            omega_b_rad_s: Vector3::new(1.0, -2.0, 0.5),
            rotor_speed_rad_s: Some([1500.0; ROTORS]),
        };
        let c = envelope().check(&ok).unwrap();
        assert!(
            (c.q_ib.into_inner()
                - quaternion_from_euler_zyx(&Vector3::new(0.1, -0.2, 3.0)).into_inner())
            .norm()
                < 1e-15
        );
        let mut bad = ok;
        bad.omega_b_rad_s[1] = f64::NAN;
        assert!(envelope().check(&bad).is_none());
        let mut bad = ok;
        bad.omega_b_rad_s[2] = 35.0; // beyond 2000 deg/s = 34.9 rad/s
        assert!(envelope().check(&bad).is_none());
        let mut bad = ok;
        bad.rotor_speed_rad_s = Some([1500.0, 1500.0, -1.0, 1500.0, 1500.0, 1500.0]);
        assert!(envelope().check(&bad).is_none());
        let mut bad = ok;
        bad.attitude = Attitude::Quaternion {
            q_ib: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.05, 0.0, 0.0, 0.0)),
        };
        assert!(envelope().check(&bad).is_none());
        let mut near = ok;
        near.attitude = Attitude::Quaternion {
            q_ib: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.005, 0.0, 0.0, 0.0)),
        };
        let c = envelope().check(&near).unwrap();
        assert!((c.q_ib.into_inner().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn reference_sample_reads_both_forms_and_rejects_nan() {
        let s = ReferenceSample::read(&Reference::hold(Vector3::new(0.1, 0.2, 0.3), 5.0)).unwrap();
        assert_eq!(s.r_dot_rad_s, Vector3::zeros());
        assert_eq!(s.u_t, 5.0);
        let t = Reference::Trajectory {
            r_rad: Vector3::zeros(),
            r_dot_rad_s: Vector3::new(0.0, f64::INFINITY, 0.0),
            u_t: 1.0,
        };
        assert!(ReferenceSample::read(&t).is_none());
    }

    #[test]
    fn envelope_settings_name_their_field() {
        let fields = EnvelopeFields {
            max_rate: "x.max_rate_rad_s",
            max_rotor_speed: "x.max_rotor_speed_rad_s",
            quaternion_norm_tolerance: "x.quaternion_norm_tolerance",
        };
        let mut e = envelope();
        e.max_rotor_speed_rad_s = 0.0;
        assert_eq!(
            e.validate(&fields).unwrap_err().field,
            "x.max_rotor_speed_rad_s"
        );
        let mut e = envelope();
        e.quaternion_norm_tolerance = 0.7;
        assert_eq!(
            e.validate(&fields).unwrap_err().field,
            "x.quaternion_norm_tolerance"
        );
    }
}
