//! The attitude controller: one fixed-rate step of the paper's law.
//!
//! Per step, with sample period h:
//!
//! 1. the reference (r, ṙ, r̈) comes from the prefilter of eq. 47 (setpoint
//!    mode) or is given directly (trajectory mode);
//! 2. the error state x = (x1, x2, x3) is assembled (section 3);
//! 3. u_LQR = −K·x (eq. 22) — or the per-axis PID baseline;
//! 4. u_dist = λ·(V^N)⁻¹·(x1 − q2) (eq. 33), zero with the observer disabled;
//! 5. u = u_LQR + u_dist (eq. 18);
//! 6. the mixer (eqs. 8–10) turns (u_T, u) into six ω_i² within the rotor
//!    limits, torques first; the input actually delivered, u_applied, is the
//!    forward map of those ω_i² (with ideal actuation u_applied = u);
//! 7. the observer states advance over h with x1 and u_applied held
//!    (eqs. 31–32, Remark 8), and the integral x3 by the rectangle rule.
//!
//! [`AttitudeController::step`] never fails and never panics; limits are
//! enforced and reported in [`Flags`].
//!
//! ## Samples outside the envelope
//! A measurement or reference outside the input envelope
//! ([`crate::envelope`]: non-finite, or |angle| > 2π, |rate| > 100 rad/s by
//! default) raises `invalid_input` (not finite) or `out_of_envelope` (finite
//! but outside), and the previous command is held. A step size h outside
//! [h_min, h_max] (by default a quarter to four design periods; zero,
//! negative, non-finite or a stall) raises `invalid_dt`; the command is
//! still computed from the (valid) measurement, but over a step of zero
//! length. Either way **no state changes**: not the prefilter, the observer
//! (nor its AB2 history), the integral, nor whether the controller has
//! started. Recovery is therefore immediate: the first accepted sample after
//! any run of rejected ones gets, bit for bit, the command of a controller
//! that never saw them, and rejected samples before the first accepted one
//! leave the controller as fresh as [`AttitudeController::new`] made it.
//!
//! ## Safe idle
//! Until a sample with a valid measurement and reference arrives (after
//! [`AttitudeController::new`] or [`AttitudeController::reset`]) the held
//! command is the *safe idle*, flagged `safe_idle`: u = 0 and, with a mixer,
//! the least collective the rotors give with zero torque ([`Mixer::idle`]:
//! every rotor of a symmetric layout at ω_min, spinning, never stopped);
//! with ideal actuation u_T = 0.
//!
//! ## Bounds
//! Every state and output is bounded inside the envelope
//! ([`crate::bounds`]): the integral by `integral_limit_rad_s`, the estimate
//! |Δ̂| (and so |u_dist|) by the anti-windup bound D = `max_abs_u` (with the
//! compensation on and a mixer: the rotors' authority, if smaller) with
//! back-calculation of the observer state, u by ±`max_abs_u`,
//! and the observer's q1 by a clamp; settings for which any of these would
//! overflow are refused when the controller is built.

use crate::allocation::AllocationMethod;
use crate::attitude::{Attitude, EulerAngles};
use crate::bounds::StepLimits;
use crate::envelope::{clamp_abs, Envelope, InputEnvelope};
use crate::error::{check_positive, SettingsError};
use crate::fault_detection::{FaultDetectionSettings, FaultDetector};
use crate::lqr::LqrGain;
use crate::mixer::{Mixer, MixerLimits, RotorGeometry, ROTORS};
use crate::observer::{DisturbanceObserver, ObserverSettings};
use crate::pid::{PidGains, PidLaw};
use crate::prefilter::{FilteredReference, Prefilter};
use crate::reallocation::ReachableAxes;
use crate::state::{ErrorState, ErrorStateAssembler};
use crate::{Discretization, Real};
use nalgebra::{SMatrix, Vector3};

/// The state-feedback part of eq. 18.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FeedbackLaw<T: Real> {
    /// u_LQR = −K·x (eq. 22), K (3×9) from the design tools.
    Lqr(SMatrix<T, 3, 9>),
    /// The per-axis PID baseline on the same error signals.
    Pid(PidGains<T>),
}

/// How the observer states start on the first step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum ObserverStart {
    /// q1 = q2 = 0, as a simulation of eqs. 31–32 from rest starts.
    Zero,
    /// q1, q2 chosen so that Δ̂ = 0 at the first sample (see
    /// [`DisturbanceObserver::reset_bumpless`]): no kick from an initial error.
    #[default]
    Bumpless,
}

/// Everything the controller needs, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerSettings<T: Real, const N: usize = ROTORS> {
    /// The feedback law (LQR gain or PID gains).
    pub law: FeedbackLaw<T>,
    /// The disturbance observer (eqs. 28–34).
    pub observer: ObserverSettings<T>,
    /// How the observer starts. Default: bumpless.
    pub observer_start: ObserverStart,
    /// Anti-windup bound on each |x3|, rad·s. Default 0.5 rad·s.
    pub integral_limit_rad_s: Vector3<T>,
    /// Stop integrating x3 while the mixer limits the torques. Default true.
    pub freeze_integral_on_saturation: bool,
    /// |θ| beyond which W(η) is guarded and the singularity flag rises
    /// (Assumption 2). Default 80°.
    pub pitch_guard_rad: T,
    /// Time constants τ of the setpoint prefilter r = p/(τs + 1)² (eq. 47), s;
    /// `None` passes setpoints through unfiltered. Default `Some(1 s)`.
    pub prefilter_time_constant_s: Option<Vector3<T>>,
    /// The rotor mixer; `None` for ideal actuation (u reaches the vehicle as
    /// commanded, as in the paper). Default `None`.
    pub mixer: Option<(RotorGeometry<T, N>, MixerLimits<T>)>,
    /// The mixer's matrix M (4×N, eqs. 8 and 10) when the airframe is given
    /// by its effectiveness rather than by a [`RotorGeometry`]
    /// ([`Mixer::from_effectiveness`]; the geometry in `mixer` is then not
    /// used, only its limits). Default `None`: M of the geometry.
    pub mixer_effectiveness: Option<SMatrix<T, 4, N>>,
    /// The mixer's allocation algorithm ([`crate::allocation`]). Default
    /// [`AllocationMethod::PseudoInverse`].
    pub allocation: AllocationMethod<T>,
    /// The samples the controller accepts: its design rate and the ranges of
    /// h, angles and rates ([`crate::envelope`]). Default
    /// [`InputEnvelope::at_rate_hz`]`(1000)`.
    pub envelope: InputEnvelope<T>,
    /// Bound on each |u_i| of the command, rad²/s²: u is clipped to it (which
    /// raises `roll_pitch_limited` or `yaw_limited`, and so freezes the
    /// integral like a mixer limit), and it bounds the observer's estimate
    /// |Δ̂_i| (anti-windup; with the compensation on and a mixer, the rotors'
    /// authority if smaller).
    /// Default 10¹² rad²/s² on every axis: no rotorcraft reaches it (six
    /// rotors at 10⁵ rad/s give 2·10¹⁰), so in practice only a bound on
    /// wind-up, far from overflow even in f32.
    pub max_abs_u: Vector3<T>,
    /// Rotor-loss detection from Δ̂ ([`crate::fault_detection`]): a rotor it
    /// isolates is failed in the mixer at once, as if told
    /// ([`AttitudeController::set_failed_rotors`]). Needs a mixer (without one
    /// it does nothing). Default `None`: off.
    pub fault_detection: Option<FaultDetectionSettings<T>>,
}

impl<T: Real> ControllerSettings<T, ROTORS> {
    /// The paper's controller (Table 2 bandwidths g = (1, 2, 5) rad/s, RK4
    /// observer, prefilter τ = 1 s, ideal actuation) for a given V^N and LQR gain K.
    pub fn hexarotor_default(v_nominal: Vector3<T>, k: SMatrix<T, 3, 9>) -> Self {
        Self {
            law: FeedbackLaw::Lqr(k),
            observer: ObserverSettings {
                g_obs_rad_s: Vector3::new(T::lit(1.0), T::lit(2.0), T::lit(5.0)),
                v_nominal,
                discretization: Discretization::RungeKutta4,
                enabled: true,
            },
            observer_start: ObserverStart::Bumpless,
            integral_limit_rad_s: Vector3::repeat(T::lit(0.5)),
            freeze_integral_on_saturation: true,
            pitch_guard_rad: T::lit(80f64.to_radians()),
            prefilter_time_constant_s: Some(Vector3::repeat(T::one())),
            mixer: None,
            mixer_effectiveness: None,
            allocation: AllocationMethod::PseudoInverse,
            envelope: InputEnvelope::at_rate_hz(T::lit(1000.0)),
            max_abs_u: Vector3::repeat(T::lit(1e12)),
            fault_detection: None,
        }
    }

    /// The same settings for an airframe of N rotors: its mixer's matrix M
    /// (4×N) and rotor limits; every other setting as `self`.
    pub fn with_rotors<const N: usize>(
        &self,
        effectiveness: SMatrix<T, 4, N>,
        limits: MixerLimits<T>,
    ) -> ControllerSettings<T, N> {
        ControllerSettings {
            law: self.law,
            observer: self.observer,
            observer_start: self.observer_start,
            integral_limit_rad_s: self.integral_limit_rad_s,
            freeze_integral_on_saturation: self.freeze_integral_on_saturation,
            pitch_guard_rad: self.pitch_guard_rad,
            prefilter_time_constant_s: self.prefilter_time_constant_s,
            mixer: Some((
                RotorGeometry {
                    angle_rad: [T::zero(); N],
                    arm_ratio: [T::one(); N],
                    spin: [T::one(); N],
                },
                limits,
            )),
            mixer_effectiveness: Some(effectiveness),
            allocation: self.allocation,
            envelope: self.envelope,
            max_abs_u: self.max_abs_u,
            fault_detection: self.fault_detection,
        }
    }
}

impl<T: Real, const N: usize> ControllerSettings<T, N> {
    /// Checks every setting, including that none would overflow in use
    /// inside the envelope ([`crate::bounds`]); the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.build().map(|_| ())
    }

    fn build(&self) -> Result<Parts<T, N>, SettingsError> {
        let law = match self.law {
            FeedbackLaw::Lqr(k) => Law::Lqr(LqrGain::new(k)?),
            FeedbackLaw::Pid(g) => Law::Pid(PidLaw::new(g)?),
        };
        let mut observer = DisturbanceObserver::new(self.observer)?;
        let envelope = Envelope::new(&self.envelope)?;
        check_positive("state.integral_limit_rad_s", &self.integral_limit_rad_s)?;
        let assembler = ErrorStateAssembler::new(self.integral_limit_rad_s, self.pitch_guard_rad)?;
        let prefilter = match self.prefilter_time_constant_s {
            Some(tau) => Some(Prefilter::new(tau)?),
            None => None,
        };
        let mixer = match (&self.mixer, &self.mixer_effectiveness) {
            (Some((_, limits)), Some(m)) => Some(Mixer::from_effectiveness(*m, *limits)?),
            (Some((geometry, limits)), None) => Some(Mixer::new(geometry, *limits)?),
            (None, _) => None,
        };
        let mixer = match mixer {
            Some(mut m) => m.set_allocation(self.allocation).map(|()| m).map(Some)?,
            None => None,
        };
        let limits = crate::bounds::build(self, mixer.as_ref())?;
        observer.set_limits(limits.delta_max, limits.q1_max);
        let detector = match (self.fault_detection, &mixer) {
            (Some(d), Some(_)) => Some(FaultDetector::new(d)?),
            (Some(d), None) => {
                d.validate()?;
                None
            }
            (None, _) => None,
        };
        Ok(Parts {
            law,
            observer,
            assembler,
            prefilter,
            mixer,
            envelope,
            limits,
            detector,
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Law<T: Real> {
    Lqr(LqrGain<T>),
    Pid(PidLaw<T>),
}

impl<T: Real> Law<T> {
    #[inline]
    fn control(&self, x: &ErrorState<T>) -> Vector3<T> {
        match self {
            Law::Lqr(k) => k.control(x),
            Law::Pid(p) => p.control(x),
        }
    }
}

struct Parts<T: Real, const N: usize> {
    law: Law<T>,
    observer: DisturbanceObserver<T>,
    assembler: ErrorStateAssembler<T>,
    prefilter: Option<Prefilter<T>>,
    mixer: Option<Mixer<T, N>>,
    envelope: Envelope<T>,
    limits: StepLimits<T>,
    detector: Option<FaultDetector<T, N>>,
}

/// One sample of the vehicle's state, as the estimator delivers it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<T: Real> {
    /// Attitude (Euler angles or quaternion).
    pub attitude: Attitude<T>,
    /// Body angular velocity Ω, rad/s.
    pub omega_b_rad_s: Vector3<T>,
}

/// What the outer loop asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference<T: Real> {
    /// An attitude setpoint p, shaped by the prefilter of eq. 47 (or used
    /// as r with ṙ = 0 when no prefilter is configured).
    Setpoint {
        /// Setpoint p = (φ, θ, ψ), rad.
        p_rad: Vector3<T>,
        /// Collective u_T = Σ ω_i², rad²/s² (eq. 8), from the altitude loop.
        u_t: T,
    },
    /// A smooth reference trajectory used as given.
    Trajectory {
        /// r, rad.
        r_rad: Vector3<T>,
        /// ṙ, rad/s.
        r_dot_rad_s: Vector3<T>,
        /// Collective u_T, rad²/s².
        u_t: T,
    },
}

impl<T: Real> Reference<T> {
    /// A setpoint `p_rad` with collective `u_t`.
    pub fn hold(p_rad: Vector3<T>, u_t: T) -> Self {
        Reference::Setpoint { p_rad, u_t }
    }

    fn u_t(&self) -> T {
        match self {
            Reference::Setpoint { u_t, .. } | Reference::Trajectory { u_t, .. } => *u_t,
        }
    }

    /// Whether the reference lies in the envelope: |p_i| or |r_i| within the
    /// angle limit, |ṙ_i| within the rate limit, u_T finite.
    #[inline(always)]
    fn in_envelope(&self, env: &Envelope<T>) -> bool {
        match self {
            Reference::Setpoint { p_rad, u_t } => {
                env.angle_ok(p_rad[0])
                    & env.angle_ok(p_rad[1])
                    & env.angle_ok(p_rad[2])
                    & u_t.is_finite()
            }
            Reference::Trajectory {
                r_rad,
                r_dot_rad_s,
                u_t,
            } => {
                env.angle_ok(r_rad[0])
                    & env.angle_ok(r_rad[1])
                    & env.angle_ok(r_rad[2])
                    & env.rate_ok(r_dot_rad_s[0])
                    & env.rate_ok(r_dot_rad_s[1])
                    & env.rate_ok(r_dot_rad_s[2])
                    & u_t.is_finite()
            }
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Reference::Setpoint { p_rad, u_t } => {
                p_rad.iter().all(|x| x.is_finite()) && u_t.is_finite()
            }
            Reference::Trajectory {
                r_rad,
                r_dot_rad_s,
                u_t,
            } => {
                r_rad
                    .iter()
                    .chain(r_dot_rad_s.iter())
                    .all(|x| x.is_finite())
                    && u_t.is_finite()
            }
        }
    }
}

/// Conditions raised during a step. None of them stops the controller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flags {
    /// |θ| beyond the pitch guard (Assumption 2, Remark 5).
    pub near_singularity: bool,
    /// x3 at its anti-windup limit on some axis.
    pub integral_clamped: bool,
    /// Bit i: rotor i+1's unconstrained demand was outside its limits.
    pub saturated_rotors: u16,
    /// The mixer moved the collective away from u_T.
    pub thrust_limited: bool,
    /// The yaw input was reduced: by the mixer, or clipped at `max_abs_u`.
    pub yaw_limited: bool,
    /// Roll and pitch were limited: scaled down together by the mixer, or one
    /// of them clipped at `max_abs_u`.
    pub roll_pitch_limited: bool,
    /// A measurement or reference was not finite: the previous command was
    /// held and no state changed.
    pub invalid_input: bool,
    /// A measurement or reference was finite but outside the input envelope
    /// ([`crate::envelope`]): the previous command was held and no state changed.
    pub out_of_envelope: bool,
    /// The step size h was outside the envelope's [h_min, h_max] (zero,
    /// negative, non-finite, a stall): no state was advanced.
    pub invalid_dt: bool,
    /// The observer's estimate Δ̂ sat at its anti-windup bound on some axis.
    pub disturbance_limited: bool,
    /// No sample has been accepted since the start or the last reset: the
    /// command is the safe idle (see the module documentation).
    pub safe_idle: bool,
    /// Bit i: the controller was told that rotor i+1 has failed
    /// ([`AttitudeController::set_failed_rotors`]) or that its fault detector
    /// isolated it (then also in `detected_rotors`); the mixer allocates
    /// without it.
    pub failed_rotors: u16,
    /// Bit i: the fault detector ([`crate::fault_detection`]) isolated rotor
    /// i+1 (latched: it stays isolated, also through a reset).
    pub detected_rotors: u16,
}

impl Flags {
    /// True when no flag is raised.
    pub fn is_nominal(&self) -> bool {
        *self == Flags::default()
    }

    /// True when the mixer or the `max_abs_u` clip limited the torques (not
    /// just the thrust).
    pub fn torque_limited(&self) -> bool {
        self.yaw_limited || self.roll_pitch_limited
    }

    /// True when the sample was rejected or its step size was (invalid or
    /// out-of-envelope input, invalid h).
    pub fn rejected(&self) -> bool {
        self.invalid_input || self.out_of_envelope || self.invalid_dt
    }
}

/// The output of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<T: Real, const N: usize = ROTORS> {
    /// u = u_LQR + u_dist (eq. 18) as requested, clipped to ±`max_abs_u`, rad²/s².
    pub u: Vector3<T>,
    /// u_LQR = −K·x (eq. 22) (or the PID output).
    pub u_lqr: Vector3<T>,
    /// u_dist (eq. 33).
    pub u_dist: Vector3<T>,
    /// The input the rotors deliver after saturation (= u with ideal actuation).
    pub u_applied: Vector3<T>,
    /// The collective the rotors deliver, rad²/s².
    pub u_t: T,
    /// Rotor speeds squared ω_i² from the mixer, rad²/s² (eqs. 8–10
    /// inverted); all zero with ideal actuation, where no rotor is modelled
    /// (a [`Mixer`] allocates (u_T, u) when the numbers are wanted).
    pub omega_sq: [T; N],
    /// Δ̂ = G(s)·Δ = −u_dist (eq. 30), in the units of u, within its
    /// anti-windup bound; tracked even with the compensation disabled.
    pub delta_hat: Vector3<T>,
    /// The error state x used in this step.
    pub state: ErrorState<T>,
    /// The reference (r, ṙ, r̈) used in this step.
    pub reference: FilteredReference<T>,
    /// Conditions raised in this step.
    pub flags: Flags,
}

impl<T: Real, const N: usize> Command<T, N> {
    /// The safe idle (see the module documentation), flagged `safe_idle`.
    fn safe_idle(mixer: Option<&Mixer<T, N>>) -> Self {
        let z = Vector3::zeros();
        let (u_applied, u_t, omega_sq) = match mixer {
            Some(m) => {
                let a = m.idle();
                (a.u, a.u_t, a.omega_sq)
            }
            None => (z, T::zero(), [T::zero(); N]),
        };
        Self {
            u: z,
            u_lqr: z,
            u_dist: z,
            u_applied,
            u_t,
            omega_sq,
            delta_hat: z,
            state: ErrorState::zeros(),
            reference: FilteredReference {
                r_rad: z,
                r_dot_rad_s: z,
                r_ddot_rad_s2: z,
            },
            flags: Flags {
                safe_idle: true,
                failed_rotors: mixer.map_or(0, Mixer::failed_rotors),
                ..Flags::default()
            },
        }
    }
}

/// The robust optimal attitude controller (LQR + disturbance observer) with
/// its prefilter and mixer. No allocation, no panics; `Copy`, so a flight
/// computer can keep a backup of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeController<T: Real, const N: usize = ROTORS> {
    settings: ControllerSettings<T, N>,
    law: Law<T>,
    observer: DisturbanceObserver<T>,
    assembler: ErrorStateAssembler<T>,
    prefilter: Option<Prefilter<T>>,
    mixer: Option<Mixer<T, N>>,
    envelope: Envelope<T>,
    limits: StepLimits<T>,
    detector: Option<FaultDetector<T, N>>,
    started: bool,
    last: Command<T, N>,
}

impl<T: Real, const N: usize> AttitudeController<T, N> {
    /// Builds the controller, validating every setting (and refusing those
    /// that would overflow in use, see [`crate::bounds`]).
    pub fn new(settings: ControllerSettings<T, N>) -> Result<Self, SettingsError> {
        let parts = settings.build()?;
        let last = Command::safe_idle(parts.mixer.as_ref());
        Ok(Self {
            settings,
            law: parts.law,
            observer: parts.observer,
            assembler: parts.assembler,
            prefilter: parts.prefilter,
            mixer: parts.mixer,
            envelope: parts.envelope,
            limits: parts.limits,
            detector: parts.detector,
            started: false,
            last,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &ControllerSettings<T, N> {
        &self.settings
    }

    /// The disturbance observer.
    pub fn observer(&self) -> &DisturbanceObserver<T> {
        &self.observer
    }

    /// The mixer, when rotors are modelled.
    pub fn mixer(&self) -> Option<&Mixer<T, N>> {
        self.mixer.as_ref()
    }

    /// Tells the controller which rotors have failed (bit i: rotor i+1; 0:
    /// none), e.g. from a fault detector or, in simulation, an oracle. From
    /// the next step on the mixer allocates on the reduced matrix
    /// ([`Mixer::set_failed_rotors`]: the axes it no longer reaches dropped,
    /// yaw first) and the flags report the mask; the observer is still fed the
    /// input the rotors deliver. No allocation. Returns the axes the torques
    /// are allocated on, or `None` with ideal actuation (no rotors, nothing
    /// changes). Rotors the fault detector isolated stay failed whatever the
    /// mask.
    pub fn set_failed_rotors(&mut self, failed: u16) -> Option<ReachableAxes> {
        let detected = self.detected_rotors();
        let mixer = self.mixer.as_mut()?;
        let axes = mixer.set_failed_rotors(failed | detected);
        let failed = mixer.failed_rotors();
        if !self.started {
            self.last = Command::safe_idle(self.mixer.as_ref());
            self.last.flags.detected_rotors = detected;
        }
        self.last.flags.failed_rotors = failed;
        Some(axes)
    }

    /// The rotors the fault detector has isolated (bit i: rotor i+1; 0
    /// without a detector).
    pub fn detected_rotors(&self) -> u16 {
        self.detector.as_ref().map_or(0, FaultDetector::isolated)
    }

    /// The fault detector, when configured and there is a mixer.
    pub fn fault_detector(&self) -> Option<&FaultDetector<T, N>> {
        self.detector.as_ref()
    }

    /// Sets the prefilter state, e.g. to start a trajectory from the current
    /// attitude. Returns false, and changes nothing, if a value lies outside
    /// the envelope (|r_i| beyond the angle limit, |ṙ_i| beyond the rate
    /// limit, or not finite); true otherwise (also without a prefilter).
    pub fn reset_prefilter(&mut self, r_rad: Vector3<T>, r_dot_rad_s: Vector3<T>) -> bool {
        let env = &self.envelope;
        let ok =
            r_rad.iter().all(|x| env.angle_ok(*x)) && r_dot_rad_s.iter().all(|x| env.rate_ok(*x));
        if ok {
            if let Some(p) = self.prefilter.as_mut() {
                p.reset(r_rad, r_dot_rad_s);
            }
        }
        ok
    }

    /// Back to the state after [`AttitudeController::new`]: integral, observer
    /// and prefilter at zero, the safe idle held. The failed rotors the
    /// controller was told of stay failed (a reset does not repair them).
    pub fn reset(&mut self) {
        self.assembler.set_integral(Vector3::zeros());
        self.observer.reset();
        if let Some(p) = self.prefilter.as_mut() {
            p.reset(Vector3::zeros(), Vector3::zeros());
        }
        self.started = false;
        self.last = Command::safe_idle(self.mixer.as_ref());
        self.last.flags.detected_rotors = self.detected_rotors();
    }

    /// The input envelope in use, as set.
    pub fn envelope(&self) -> &InputEnvelope<T> {
        &self.settings.envelope
    }

    /// One controller step of length `dt_s` (the time until the next step).
    ///
    /// Returns the command, kept in the controller until the next step (no
    /// copy of its forty-odd numbers per call; see also
    /// [`AttitudeController::last_command`]). Always inlined: a fixed-rate
    /// loop calls it from one place.
    #[inline(always)]
    pub fn step(
        &mut self,
        measurement: &Measurement<T>,
        reference: &Reference<T>,
        dt_s: T,
    ) -> &Command<T, N> {
        let attitude = measurement.attitude.resolve();
        let omega = measurement.omega_b_rad_s;
        let env = &self.envelope;
        let dt_ok = env.dt_ok(dt_s);
        // The envelope: a few comparisons, each false for NaN, combined
        // without branches.
        let input_ok = env.angle_ok(attitude.eta_rad[0])
            & env.angle_ok(attitude.eta_rad[1])
            & env.angle_ok(attitude.eta_rad[2])
            & env.trig_ok(attitude.sin_phi)
            & env.trig_ok(attitude.cos_phi)
            & env.trig_ok(attitude.sin_theta)
            & env.trig_ok(attitude.cos_theta)
            & env.rate_ok(omega[0])
            & env.rate_ok(omega[1])
            & env.rate_ok(omega[2])
            & reference.in_envelope(env);
        if !input_ok {
            return self.reject(&attitude, &omega, reference, dt_ok);
        }
        let h = if dt_ok { dt_s } else { T::zero() };

        // 1. Reference (eq. 47).
        let filtered = match (*reference, self.prefilter.as_mut()) {
            (Reference::Setpoint { p_rad, .. }, Some(pf)) => pf.step(&p_rad, h),
            (Reference::Setpoint { p_rad, .. }, None) => FilteredReference {
                r_rad: p_rad,
                r_dot_rad_s: Vector3::zeros(),
                r_ddot_rad_s2: Vector3::zeros(),
            },
            (
                Reference::Trajectory {
                    r_rad, r_dot_rad_s, ..
                },
                _,
            ) => FilteredReference {
                r_rad,
                r_dot_rad_s,
                r_ddot_rad_s2: Vector3::zeros(),
            },
        };

        // 2. Error state (section 3).
        let (x, state_flags) =
            self.assembler
                .assemble(&attitude, &omega, &filtered.r_rad, &filtered.r_dot_rad_s);
        let fresh = !self.started;
        let bumpless = self.settings.observer_start == ObserverStart::Bumpless;
        if fresh && dt_ok {
            if bumpless {
                self.observer.reset_bumpless(&x.x1, &x.x2);
            }
            self.started = true;
        }

        // 3-5. Eq. 18: u = u_LQR + u_dist, within ±max_abs_u.
        let u_lqr = self.law.control(&x);
        let (delta_hat, disturbance_limited) = if fresh && !dt_ok && bumpless {
            // What the bumpless start would give, without starting.
            (Vector3::zeros(), false)
        } else {
            self.observer.bounded_estimate(&x.x1)
        };
        let u_dist = if self.settings.observer.enabled {
            -delta_hat
        } else {
            Vector3::zeros()
        };
        let u_raw = u_lqr + u_dist;
        let lim = &self.limits.max_abs_u;
        let u = Vector3::new(
            clamp_abs(u_raw[0], lim[0]),
            clamp_abs(u_raw[1], lim[1]),
            clamp_abs(u_raw[2], lim[2]),
        );

        // Fault detection (crate::fault_detection) on Δ̂, built under the
        // rotor speeds of the last command; an isolated rotor is failed in
        // the mixer before this step's allocation.
        if let (Some(detector), Some(mixer), true) =
            (self.detector.as_mut(), self.mixer.as_mut(), dt_ok && !fresh)
        {
            let isolated = detector.update(
                &delta_hat,
                mixer.effectiveness(),
                &self.last.omega_sq,
                mixer.failed_rotors(),
                self.last.u_t,
                h,
            );
            if let Some(j) = isolated {
                mixer.set_failed_rotors(mixer.failed_rotors() | (1 << j));
            }
        }

        // 6. Allocation.
        let u_t_request = reference.u_t();
        let mut flags = Flags {
            near_singularity: state_flags.near_singularity,
            integral_clamped: state_flags.integral_clamped,
            invalid_dt: !dt_ok,
            disturbance_limited,
            roll_pitch_limited: (u[0] != u_raw[0]) | (u[1] != u_raw[1]),
            yaw_limited: u[2] != u_raw[2],
            ..Flags::default()
        };
        let (u_applied, u_t, omega_sq) = match &self.mixer {
            Some(mixer) => {
                let a = mixer.allocate(u_t_request, &u);
                flags.saturated_rotors = a.saturated_rotors;
                flags.failed_rotors = mixer.failed_rotors();
                flags.detected_rotors = self.detector.as_ref().map_or(0, FaultDetector::isolated);
                flags.thrust_limited = a.thrust_limited;
                flags.yaw_limited |= a.yaw_limited;
                flags.roll_pitch_limited |= a.roll_pitch_limited;
                (a.u, a.u_t, a.omega_sq)
            }
            None => (u, u_t_request, [T::zero(); N]),
        };

        // 7. Observer (eqs. 31-32) and integral, with what reached the actuators.
        if dt_ok {
            if disturbance_limited {
                self.observer.hold_estimate(&x.x1, &x.x2, &delta_hat);
            }
            self.observer.update(&x.x1, &u_applied, h);
            let saturated = flags.torque_limited();
            if !(saturated && self.settings.freeze_integral_on_saturation) {
                self.assembler.integrate(&x.x1, h);
            }
        }

        self.last = Command {
            u,
            u_lqr,
            u_dist,
            u_applied,
            u_t,
            omega_sq,
            delta_hat,
            state: x,
            reference: filtered,
            flags,
        };
        &self.last
    }

    /// A sample outside the envelope: the last command held, with flags that
    /// say why; nothing else changes.
    #[cold]
    #[inline(never)]
    fn reject(
        &mut self,
        attitude: &EulerAngles<T>,
        omega: &Vector3<T>,
        reference: &Reference<T>,
        dt_ok: bool,
    ) -> &Command<T, N> {
        let finite =
            attitude.is_finite() && omega.iter().all(|x| x.is_finite()) && reference.is_finite();
        let flags = &mut self.last.flags;
        flags.invalid_input = !finite;
        flags.out_of_envelope = finite;
        flags.invalid_dt = !dt_ok;
        &self.last
    }

    /// The command of the last step (the held one after an invalid input).
    pub fn last_command(&self) -> &Command<T, N> {
        &self.last
    }
}
