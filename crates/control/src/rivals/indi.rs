//! Incremental nonlinear dynamic inversion, as Paparazzi's
//! `stabilization_indi` flies it (Smeur, Chu, de Croon, "Adaptive Incremental
//! Nonlinear Dynamic Inversion for Attitude Control of Micro Air Vehicles",
//! JGCD 2016), written from its equations, per axis in the units of u.
//!
//! The plant near the current state is Ω̇ = Ω̇₀ + G1·(u − u₀) (+ G2 on yaw),
//! with G1 = V (eq. 11, rad/s² per rad²/s²): an *increment* of input changes
//! the angular acceleration by G1 times the increment, whatever the
//! disturbances and the model are. Per step, with T the sample period:
//!
//! 1. **Actuator state** u_act (Paparazzi `get_actuator_state`): from measured
//!    rotor speeds, u_act = M_τ·ω² (eqs. 9–10); otherwise a first-order model of
//!    the motors, u_act ← u_act + a·(u_delivered − u_act), a = 1 − e^{−T/τ_m}
//!    (Paparazzi's `ACT_DYN`). Then u_act,f = LPF(u_act).
//! 2. **Angular acceleration**: Ω_f = LPF(Ω) and Ω̇_f = (Ω_f,k − Ω_f,k−1)/T. The
//!    same second-order Butterworth LPF (`FILT_CUTOFF`) on both, so the
//!    increment compares signals with the same delay.
//! 3. **Attitude loop** (`stabilization_indi_attitude_run`): q_e = q⁻¹ ⊗ q_sp
//!    wrapped to w ≥ 0, Ω_ref = (K_att/K_rate) ∘ q_e,xyz + Ω_ff, bounded by
//!    `max_rate_rad_s`; Ω_ff = W(r)⁻¹·ṙ are the body rates of the reference.
//! 4. **Rate loop** (`stabilization_indi_rate_run`): ν = K_rate ∘ (Ω_ref − Ω_fb)
//!    (Ω_fb the raw gyro, or first-order filtered at `FILT_CUTOFF_P/Q/R`).
//! 5. **Increment**: v = ν − Ω̇_f, plus G2_d·Δu_ψ,prev on yaw;
//!    Δu = v/G1 (yaw: v/(G1 + G2_d)); u = u_act,f + Δu, bounded by `u_max`.
//!
//! G2 models the yaw reaction to spinning the rotors up: ω̇_z gains
//! (J_r/J_zz)·Σ sᵢω̇ᵢ ≈ G2·du_ψ/dt with G2 = J_r/(2ω_hover·J_zz) (s·rad/s² per
//! rad²/s²), since d(ωᵢ²) = 2ωᵢdωᵢ. Paparazzi's G2 is per loop sample;
//! here it is the continuous coefficient and G2_d = G2/T.
//!
//! ## Where the port differs from Paparazzi, and why
//! - Per axis in u (as `stabilization_indi_simple`), not per actuator with a
//!   WLS allocation: the increment is allocated by the common mixer, so every
//!   controller shares one allocator. With the mixer's u_delivered as the model
//!   input, saturation is seen as in Paparazzi's actuator-state feedback.
//! - Measured rotor speeds are used in the same sample as the gyro
//!   (Paparazzi copies its RPM reading at the end of its loop, one sample
//!   later); the INDI increment needs both signals synchronised.
//! - The filters start at the first sample (Paparazzi starts them at 0).
//! - `ACT_DYN` is given as a motor time constant; the thrust increment and the
//!   adaptive G1/G2 estimation (LMS) are not ported.

use super::filters::{PprzLowPass1, PprzLowPass2};
use super::quat::{inverse, normalized, wrap_shortest};
use super::{
    check_no_overflow, check_positive_scalar, clamp_abs, short_of_request, torque_authority,
};
use crate::attitude::quaternion_from_euler_zyx;
use crate::controller::Reference;
use crate::error::{check_positive, SettingsError};
use crate::interface::{
    admit, Delivered, EnvelopeFields, FlightController, Output, SensorData, SensorEnvelope,
    StepFlags,
};
use crate::mixer::{effectiveness, MixerLimits, RotorGeometry, ROTORS};
use crate::Real;
use nalgebra::{SMatrix, Vector3};

/// Settings of the INDI controller (Paparazzi's airframe defines in brackets).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndiSettings<T: Real> {
    /// G1 per axis, rad/s² per rad²/s² (`G1_P/Q/R`): V^N of eq. 11.
    pub g1: Vector3<T>,
    /// G2 of yaw, continuous form, s·(rad/s²)/(rad²/s²) (`G2_R`); 0 ignores rotor inertia.
    pub g2_yaw_s: T,
    /// Attitude gain K_att, 1/s² (`REF_ERR_P/Q/R`), on q_e,xyz (half the angle).
    pub ref_err_per_s2: Vector3<T>,
    /// Rate gain K_rate, 1/s (`REF_RATE_P/Q/R`).
    pub ref_rate_per_s: Vector3<T>,
    /// Cutoff of the Butterworth filter on gyro and actuator state, Hz
    /// (`FILT_CUTOFF`; default 8 Hz, `stabilization_indi_simple`'s).
    pub filter_cutoff_hz: T,
    /// Cutoffs of the first-order filter on the rates fed back (`FILT_CUTOFF_P/Q/R`), Hz; `None`: raw gyro.
    pub rate_feedback_cutoff_hz: Option<Vector3<T>>,
    /// Bound on |Ω_ref|, rad/s (default 6 rad/s, Paparazzi's `STABILIZATION_INDI_MAX_RATE`).
    pub max_rate_rad_s: Vector3<T>,
    /// Motor time constant τ_m of the actuator model, s (`ACT_DYN` = 1 − e^{−T/τ_m}).
    pub actuator_time_constant_s: T,
    /// Bound on |u| per axis, rad²/s² (see [`super::torque_authority`]).
    pub u_max: Vector3<T>,
    /// Rotor layout, to turn measured rotor speeds into u_act (eqs. 9–10).
    pub geometry: RotorGeometry<T>,
    /// Sample period the filters and G2_d are formed for, s.
    pub sample_period_s: T,
    /// Accepted sensor envelope.
    pub envelope: SensorEnvelope<T>,
}

impl<T: Real> IndiSettings<T> {
    /// Settings for an airframe: G1 = V^N, u_max from the rotors, and the
    /// reference gains that give the ideal inner loop (Ω̇ = ν) the attitude
    /// response s² + 2ζω_n·s + ω_n² per axis: K_rate = 2ζω_n, K_att = 2ω_n²
    /// (q_e,xyz is half the angle error).
    pub fn for_airframe(
        v_nominal: Vector3<T>,
        geometry: RotorGeometry<T>,
        limits: &MixerLimits<T>,
        natural_frequency_rad_s: Vector3<T>,
        damping: T,
        sample_period_s: T,
    ) -> Result<Self, SettingsError> {
        check_positive("indi.natural_frequency_rad_s", &natural_frequency_rad_s)?;
        check_positive_scalar("indi.damping", damping)?;
        let two = T::lit(2.0);
        Ok(Self {
            g1: v_nominal,
            g2_yaw_s: T::zero(),
            ref_err_per_s2: natural_frequency_rad_s.component_mul(&natural_frequency_rad_s) * two,
            ref_rate_per_s: natural_frequency_rad_s * (two * damping),
            filter_cutoff_hz: T::lit(8.0),
            rate_feedback_cutoff_hz: None,
            max_rate_rad_s: Vector3::repeat(T::lit(6.0)),
            actuator_time_constant_s: T::lit(0.03),
            u_max: torque_authority(&geometry, limits)?,
            geometry,
            sample_period_s,
            envelope: SensorEnvelope::default(),
        })
    }

    /// G2 from the rotor inertia J_r (kg·m²), J_zz and the hover speed ω_h:
    /// J_r/(2·ω_h·J_zz).
    pub fn g2_from_rotor_inertia(rotor_inertia_kg_m2: T, j_zz_kg_m2: T, hover_speed_rad_s: T) -> T {
        rotor_inertia_kg_m2 / (T::lit(2.0) * hover_speed_rad_s * j_zz_kg_m2)
    }

    /// Checks every setting; the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.build().map(|_| ())
    }

    fn build(&self) -> Result<Derived<T>, SettingsError> {
        check_positive_scalar("indi.sample_period_s", self.sample_period_s)?;
        check_positive("indi.g1", &self.g1)?;
        if !(self.g2_yaw_s.is_finite() && self.g2_yaw_s >= T::zero()) {
            return Err(SettingsError::new(
                "indi.g2_yaw_s",
                "must be finite and non-negative",
            ));
        }
        check_positive("indi.ref_err_per_s2", &self.ref_err_per_s2)?;
        check_positive("indi.ref_rate_per_s", &self.ref_rate_per_s)?;
        let h = self.sample_period_s.to_f64();
        let nyquist = 0.5 / h;
        let fc = self.filter_cutoff_hz.to_f64();
        if !(fc.is_finite() && fc > 0.0 && fc < nyquist) {
            return Err(SettingsError::new(
                "indi.filter_cutoff_hz",
                "must be positive and below half the sample rate",
            ));
        }
        if let Some(c) = self.rate_feedback_cutoff_hz {
            check_positive("indi.rate_feedback_cutoff_hz", &c)?;
            for (i, x) in c.iter().enumerate() {
                if !(x.to_f64() < nyquist) {
                    return Err(SettingsError::at(
                        "indi.rate_feedback_cutoff_hz",
                        i,
                        "must lie below half the sample rate",
                    ));
                }
            }
        }
        check_positive("indi.max_rate_rad_s", &self.max_rate_rad_s)?;
        check_positive_scalar(
            "indi.actuator_time_constant_s",
            self.actuator_time_constant_s,
        )?;
        check_positive("indi.u_max", &self.u_max)?;
        self.envelope.validate(&EnvelopeFields {
            max_rate: "indi.envelope.max_rate_rad_s",
            max_rotor_speed: "indi.envelope.max_rotor_speed_rad_s",
            quaternion_norm_tolerance: "indi.envelope.quaternion_norm_tolerance",
        })?;
        let m = effectiveness(&self.geometry);
        if !m.iter().all(|x| x.is_finite()) {
            return Err(SettingsError::new("indi.geometry", "must be finite"));
        }
        // Worst cases of the step in f64: |ν| and |Ω̇_f| from the envelope,
        // the increment v/G1 and the G2 term, u_act from the fastest rotors.
        let gyro = self.envelope.max_rate_rad_s.to_f64();
        let w_max = self.envelope.max_rotor_speed_rad_s.to_f64();
        let g2_d = self.g2_yaw_s.to_f64() / h;
        for i in 0..3 {
            let rate_max = self.max_rate_rad_s[i].to_f64();
            let v = self.ref_rate_per_s[i].to_f64() * (rate_max + 2.0 * gyro)
                + 8.0 * gyro / h
                + g2_d * 4.0 * self.u_max[i].to_f64();
            check_no_overflow::<T>("indi.g1", v / self.g1[i].to_f64())?;
            check_no_overflow::<T>(
                "indi.ref_err_per_s2",
                self.ref_err_per_s2[i].to_f64() / self.ref_rate_per_s[i].to_f64(),
            )?;
        }
        check_no_overflow::<T>("indi.envelope.max_rotor_speed_rad_s", 6.0 * w_max * w_max)?;
        let mut m_tau = SMatrix::<T, 3, ROTORS>::zeros();
        for axis in 0..3 {
            for i in 0..ROTORS {
                m_tau[(axis, i)] = m[(axis + 1, i)];
            }
        }
        Ok(Derived { m_tau })
    }
}

struct Derived<T: Real> {
    m_tau: SMatrix<T, 3, ROTORS>,
}

/// The signals of the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndiDiagnostics<T: Real> {
    /// Ω_ref after its bound, rad/s.
    pub rate_reference_rad_s: Vector3<T>,
    /// ν, the desired angular acceleration, rad/s².
    pub accel_reference_rad_s2: Vector3<T>,
    /// Ω̇_f, the filtered angular acceleration, rad/s².
    pub angular_accel_rad_s2: Vector3<T>,
    /// u_act,f, the filtered actuator state, rad²/s².
    pub actuator_filtered: Vector3<T>,
    /// Δu, the increment, rad²/s².
    pub increment: Vector3<T>,
}

impl<T: Real> IndiDiagnostics<T> {
    fn zeros() -> Self {
        let z = Vector3::zeros();
        Self {
            rate_reference_rad_s: z,
            accel_reference_rad_s2: z,
            angular_accel_rad_s2: z,
            actuator_filtered: z,
            increment: z,
        }
    }
}

/// Per-sample coefficients that depend on the step size.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StepCoefficients<T: Real> {
    period_s: T,
    inv_period: T,
    /// a = 1 − e^{−T/τ_m}.
    act_dyn: T,
    /// G2/T.
    g2_d: T,
}

/// The INDI attitude controller. No allocation, no panics, `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndiController<T: Real> {
    settings: IndiSettings<T>,
    m_tau: SMatrix<T, 3, ROTORS>,
    /// K_att/K_rate.
    att_over_rate: Vector3<T>,
    coefficients: StepCoefficients<T>,
    rate_lpf: PprzLowPass2<T, 3>,
    actuator_lpf: PprzLowPass2<T, 3>,
    feedback_lpf: Option<PprzLowPass1<T, 3>>,
    actuator_model: Vector3<T>,
    increment_prev: Vector3<T>,
    requested_u: Vector3<T>,
    delivered_u: Vector3<T>,
    started: bool,
    last: Output<T>,
    diagnostics: IndiDiagnostics<T>,
}

impl<T: Real> IndiController<T> {
    /// Builds the controller, validating every setting.
    pub fn new(settings: IndiSettings<T>) -> Result<Self, SettingsError> {
        let derived = settings.build()?;
        let h = settings.sample_period_s.to_f64();
        let z = Vector3::zeros();
        let fc = settings.filter_cutoff_hz.to_f64();
        let mut c = Self {
            m_tau: derived.m_tau,
            att_over_rate: settings
                .ref_err_per_s2
                .component_div(&settings.ref_rate_per_s),
            coefficients: Self::coefficients(&settings, settings.sample_period_s),
            rate_lpf: PprzLowPass2::new(fc, h, z),
            actuator_lpf: PprzLowPass2::new(fc, h, z),
            feedback_lpf: settings
                .rate_feedback_cutoff_hz
                .map(|cut| PprzLowPass1::new(&cut.map(|x| x.to_f64()), h, z)),
            actuator_model: z,
            increment_prev: z,
            requested_u: z,
            delivered_u: z,
            started: false,
            last: Output::idle(),
            diagnostics: IndiDiagnostics::zeros(),
            settings,
        };
        c.reset();
        Ok(c)
    }

    fn coefficients(settings: &IndiSettings<T>, period_s: T) -> StepCoefficients<T> {
        let h = period_s.to_f64();
        StepCoefficients {
            period_s,
            inv_period: T::lit(1.0 / h),
            act_dyn: T::lit(-libm::expm1(
                -h / settings.actuator_time_constant_s.to_f64(),
            )),
            g2_d: T::lit(settings.g2_yaw_s.to_f64() / h),
        }
    }

    fn retune_feedback(&mut self, h: f64) {
        if let (Some(f), Some(c)) = (
            self.feedback_lpf.as_mut(),
            self.settings.rate_feedback_cutoff_hz,
        ) {
            f.retune(&c.map(|x| x.to_f64()), h);
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> &IndiSettings<T> {
        &self.settings
    }

    /// The signals of the last step.
    pub fn diagnostics(&self) -> &IndiDiagnostics<T> {
        &self.diagnostics
    }

    /// Re-forms the filters and per-sample coefficients for another step size
    /// (more than 1 % away from the one in use), keeping the filter histories.
    fn retune(&mut self, dt_s: T) {
        let h = dt_s.to_f64();
        let fc = self.settings.filter_cutoff_hz.to_f64();
        self.rate_lpf.retune(fc, h);
        self.actuator_lpf.retune(fc, h);
        self.retune_feedback(h);
        self.coefficients = Self::coefficients(&self.settings, dt_s);
    }
}

/// Body rates of an Euler-angle trajectory: Ω = W(η)⁻¹·η̇ with
/// W⁻¹ = [[1, 0, −sθ], [0, cφ, sφcθ], [0, −sφ, cφcθ]].
fn body_rates_of_euler_rates<T: Real>(eta_rad: &Vector3<T>, eta_dot: &Vector3<T>) -> Vector3<T> {
    let (sf, cf) = eta_rad[0].sin_cos_libm();
    let (st, ct) = eta_rad[1].sin_cos_libm();
    let (dp, dt, dy) = (eta_dot[0], eta_dot[1], eta_dot[2]);
    Vector3::new(
        dp - st * dy,
        cf * dt + sf * ct * dy,
        -sf * dt + cf * ct * dy,
    )
}

impl<T: Real> FlightController<T> for IndiController<T> {
    fn name(&self) -> &'static str {
        "indi"
    }

    fn step(&mut self, sensors: &SensorData<T>, reference: &Reference<T>, dt_s: T) -> Output<T> {
        let checked = self.settings.envelope.check(sensors);
        let (s, r) = match admit(&mut self.last, checked, reference, dt_s) {
            Ok(admitted) => admitted,
            Err(held) => return held,
        };
        let nominal = self.coefficients.period_s;
        if (dt_s - nominal).abs() > T::lit(0.01) * nominal {
            self.retune(dt_s);
        }
        let c = self.coefficients;
        let omega = s.omega_b_rad_s;

        // 1. Actuator state, synchronised with this gyro sample.
        let actuator = match s.rotor_speed_rad_s {
            Some(w) => {
                let mut w2 = SMatrix::<T, ROTORS, 1>::zeros();
                for i in 0..ROTORS {
                    w2[i] = w[i] * w[i];
                }
                self.m_tau * w2
            }
            None => {
                if self.started {
                    self.actuator_model += (self.delivered_u - self.actuator_model) * c.act_dyn;
                }
                self.actuator_model
            }
        };
        // 2. The same filter on the gyro.
        let (actuator_f, rate_fb) = if self.started {
            let a = self.actuator_lpf.update(&actuator);
            self.rate_lpf.update(&omega);
            let fb = match self.feedback_lpf.as_mut() {
                Some(f) => f.update(&omega),
                None => omega,
            };
            (a, fb)
        } else {
            self.actuator_lpf.reset(&actuator);
            self.rate_lpf.reset(&omega);
            if let Some(f) = self.feedback_lpf.as_mut() {
                f.reset(&omega);
            }
            (actuator, omega)
        };
        self.started = true;
        let angular_accel = self.rate_lpf.difference() * c.inv_period;

        // 3. Attitude loop: rate reference from the quaternion error.
        let q = s.q_ib.quaternion();
        let q_sp = quaternion_from_euler_zyx(&r.r_rad);
        let q_err = wrap_shortest(&normalized(&(inverse(q) * q_sp.quaternion())));
        let mut rate_ref =
            Vector3::new(q_err.i, q_err.j, q_err.k).component_mul(&self.att_over_rate);
        if r.r_dot_rad_s != Vector3::zeros() {
            rate_ref += body_rates_of_euler_rates(&r.r_rad, &r.r_dot_rad_s);
        }
        let rate_limited = clamp_abs(&mut rate_ref, &self.settings.max_rate_rad_s);

        // 4. Rate loop: desired angular acceleration.
        let nu = (rate_ref - rate_fb).component_mul(&self.settings.ref_rate_per_s);

        // 5. Increment and total input.
        let mut v = nu - angular_accel;
        v[2] += c.g2_d * self.increment_prev[2];
        let g = &self.settings.g1;
        let mut du = Vector3::new(v[0] / g[0], v[1] / g[1], v[2] / (g[2] + c.g2_d));
        let du_limit = self.settings.u_max * T::lit(2.0);
        let increment_limited = clamp_abs(&mut du, &du_limit);
        let mut u = actuator_f + du;
        let output_limited = clamp_abs(&mut u, &self.settings.u_max) | increment_limited;
        self.increment_prev = du;

        let saturated =
            short_of_request(&self.requested_u, &self.delivered_u, &self.settings.u_max);
        self.requested_u = u;
        self.delivered_u = u;
        self.diagnostics = IndiDiagnostics {
            rate_reference_rad_s: rate_ref,
            accel_reference_rad_s2: nu,
            angular_accel_rad_s2: angular_accel,
            actuator_filtered: actuator_f,
            increment: du,
        };
        self.last = Output {
            u,
            u_t: r.u_t,
            flags: StepFlags {
                rate_limited,
                output_limited,
                actuator_saturated: saturated,
                ..StepFlags::default()
            },
        };
        self.last
    }

    fn delivered(&mut self, delivered: &Delivered<T>) {
        if delivered.u.iter().all(|x| x.is_finite()) {
            let mut u = delivered.u;
            clamp_abs(&mut u, &self.settings.u_max);
            self.delivered_u = u;
        }
    }

    fn reset(&mut self) {
        // Filters re-formed for the nominal period; their histories are set
        // from the first sample after the reset.
        self.retune(self.settings.sample_period_s);
        let z = Vector3::zeros();
        self.actuator_model = z;
        self.increment_prev = z;
        self.requested_u = z;
        self.delivered_u = z;
        self.started = false;
        self.last = Output::idle();
        self.diagnostics = IndiDiagnostics::zeros();
    }
}
