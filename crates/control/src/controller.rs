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
//! [`AttitudeController::step`] never fails and never panics: non-finite
//! measurements or a bad h raise flags, the previous command is held and no
//! state is updated; limits are enforced and reported in [`Flags`].

use crate::attitude::Attitude;
use crate::error::{check_positive, SettingsError};
use crate::lqr::LqrGain;
use crate::mixer::{Mixer, MixerLimits, RotorGeometry, ROTORS};
use crate::observer::{DisturbanceObserver, ObserverSettings};
use crate::pid::{PidGains, PidLaw};
use crate::prefilter::{FilteredReference, Prefilter};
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
pub struct ControllerSettings<T: Real> {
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
    pub mixer: Option<(RotorGeometry<T>, MixerLimits<T>)>,
}

impl<T: Real> ControllerSettings<T> {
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
        }
    }

    /// Checks every setting; the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.build().map(|_| ())
    }

    fn build(&self) -> Result<Parts<T>, SettingsError> {
        let law = match self.law {
            FeedbackLaw::Lqr(k) => Law::Lqr(LqrGain::new(k)?),
            FeedbackLaw::Pid(g) => Law::Pid(PidLaw::new(g)?),
        };
        let observer = DisturbanceObserver::new(self.observer)?;
        check_positive("state.integral_limit_rad_s", &self.integral_limit_rad_s)?;
        let assembler = ErrorStateAssembler::new(self.integral_limit_rad_s, self.pitch_guard_rad)?;
        let prefilter = match self.prefilter_time_constant_s {
            Some(tau) => Some(Prefilter::new(tau)?),
            None => None,
        };
        let mixer = match &self.mixer {
            Some((geometry, limits)) => Some(Mixer::new(geometry, *limits)?),
            None => None,
        };
        Ok(Parts {
            law,
            observer,
            assembler,
            prefilter,
            mixer,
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

struct Parts<T: Real> {
    law: Law<T>,
    observer: DisturbanceObserver<T>,
    assembler: ErrorStateAssembler<T>,
    prefilter: Option<Prefilter<T>>,
    mixer: Option<Mixer<T>>,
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

    /// The sum of all numbers (finite if they all are, barring overflow).
    #[inline]
    fn sum(&self) -> T {
        match self {
            Reference::Setpoint { p_rad, u_t } => p_rad.sum() + *u_t,
            Reference::Trajectory {
                r_rad,
                r_dot_rad_s,
                u_t,
            } => r_rad.sum() + r_dot_rad_s.sum() + *u_t,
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
    pub saturated_rotors: u8,
    /// The mixer moved the collective away from u_T.
    pub thrust_limited: bool,
    /// The mixer reduced the yaw input.
    pub yaw_limited: bool,
    /// The mixer scaled roll and pitch down.
    pub roll_pitch_limited: bool,
    /// A measurement or reference was not finite: the previous command was held.
    pub invalid_input: bool,
    /// The step size was not positive and finite: no state was advanced.
    pub invalid_dt: bool,
}

impl Flags {
    /// True when no flag is raised.
    pub fn is_nominal(&self) -> bool {
        *self == Flags::default()
    }

    /// True when the mixer limited the torques (not just the thrust).
    pub fn torque_limited(&self) -> bool {
        self.yaw_limited || self.roll_pitch_limited
    }
}

/// The output of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<T: Real> {
    /// u = u_LQR + u_dist (eq. 18) as requested, rad²/s².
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
    pub omega_sq: [T; ROTORS],
    /// Δ̂ = G(s)·Δ = −u_dist (eq. 30), in the units of u; tracked even with the
    /// compensation disabled.
    pub delta_hat: Vector3<T>,
    /// The error state x used in this step.
    pub state: ErrorState<T>,
    /// The reference (r, ṙ, r̈) used in this step.
    pub reference: FilteredReference<T>,
    /// Conditions raised in this step.
    pub flags: Flags,
}

impl<T: Real> Command<T> {
    fn idle(u_t: T) -> Self {
        let z = Vector3::zeros();
        Self {
            u: z,
            u_lqr: z,
            u_dist: z,
            u_applied: z,
            u_t,
            omega_sq: [T::zero(); ROTORS],
            delta_hat: z,
            state: ErrorState::zeros(),
            reference: FilteredReference {
                r_rad: z,
                r_dot_rad_s: z,
                r_ddot_rad_s2: z,
            },
            flags: Flags::default(),
        }
    }
}

/// The robust optimal attitude controller (LQR + disturbance observer) with
/// its prefilter and mixer. No allocation, no panics; `Copy`, so a flight
/// computer can keep a backup of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeController<T: Real> {
    settings: ControllerSettings<T>,
    law: Law<T>,
    observer: DisturbanceObserver<T>,
    assembler: ErrorStateAssembler<T>,
    prefilter: Option<Prefilter<T>>,
    mixer: Option<Mixer<T>>,
    started: bool,
    last: Command<T>,
}

impl<T: Real> AttitudeController<T> {
    /// Builds the controller, validating every setting.
    pub fn new(settings: ControllerSettings<T>) -> Result<Self, SettingsError> {
        let parts = settings.build()?;
        Ok(Self {
            settings,
            law: parts.law,
            observer: parts.observer,
            assembler: parts.assembler,
            prefilter: parts.prefilter,
            mixer: parts.mixer,
            started: false,
            last: Command::idle(T::zero()),
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &ControllerSettings<T> {
        &self.settings
    }

    /// The disturbance observer.
    pub fn observer(&self) -> &DisturbanceObserver<T> {
        &self.observer
    }

    /// The mixer, when rotors are modelled.
    pub fn mixer(&self) -> Option<&Mixer<T>> {
        self.mixer.as_ref()
    }

    /// Sets the prefilter state, e.g. to start a trajectory from the current attitude.
    pub fn reset_prefilter(&mut self, r_rad: Vector3<T>, r_dot_rad_s: Vector3<T>) {
        if let Some(p) = self.prefilter.as_mut() {
            p.reset(r_rad, r_dot_rad_s);
        }
    }

    /// Back to the state after [`AttitudeController::new`]: integral, observer
    /// and prefilter at zero.
    pub fn reset(&mut self) {
        self.assembler.set_integral(Vector3::zeros());
        self.observer.reset();
        self.reset_prefilter(Vector3::zeros(), Vector3::zeros());
        self.started = false;
        self.last = Command::idle(T::zero());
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
    ) -> &Command<T> {
        let attitude = measurement.attitude.resolve();
        let omega = measurement.omega_b_rad_s;
        let dt_ok = dt_s.is_finite() && dt_s > T::zero();
        // One test on the sum of all inputs: it is finite whenever they all
        // are, unless finite values overflow, which the full test then settles.
        let sum = attitude.eta_rad.sum()
            + (attitude.sin_phi + attitude.cos_phi)
            + (attitude.sin_theta + attitude.cos_theta)
            + omega.sum()
            + reference.sum();
        let input_ok = sum.is_finite()
            || (attitude.is_finite()
                && omega.iter().all(|x| x.is_finite())
                && reference.is_finite());
        if !input_ok {
            self.last.flags.invalid_input = true;
            self.last.flags.invalid_dt = !dt_ok;
            return &self.last;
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
        if !self.started {
            if self.settings.observer_start == ObserverStart::Bumpless {
                self.observer.reset_bumpless(&x.x1, &x.x2);
            }
            self.started = true;
        }

        // 3-5. Eq. 18: u = u_LQR + u_dist.
        let u_lqr = self.law.control(&x);
        let delta_hat = self.observer.estimate(&x.x1);
        let u_dist = if self.settings.observer.enabled {
            -delta_hat
        } else {
            Vector3::zeros()
        };
        let u = u_lqr + u_dist;

        // 6. Allocation.
        let u_t_request = reference.u_t();
        let mut flags = Flags {
            near_singularity: state_flags.near_singularity,
            integral_clamped: state_flags.integral_clamped,
            invalid_dt: !dt_ok,
            ..Flags::default()
        };
        let (u_applied, u_t, omega_sq) = match &self.mixer {
            Some(mixer) => {
                let a = mixer.allocate(u_t_request, &u);
                flags.saturated_rotors = a.saturated_rotors;
                flags.thrust_limited = a.thrust_limited;
                flags.yaw_limited = a.yaw_limited;
                flags.roll_pitch_limited = a.roll_pitch_limited;
                (a.u, a.u_t, a.omega_sq)
            }
            None => (u, u_t_request, [T::zero(); ROTORS]),
        };

        // 7. Observer (eqs. 31-32) and integral, with what reached the actuators.
        if dt_ok {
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

    /// The command of the last step (the held one after an invalid input).
    pub fn last_command(&self) -> &Command<T> {
        &self.last
    }
}
