//! A port of PX4's multicopter attitude and rate control (PX4 v1.14/v1.15:
//! `mc_att_control/AttitudeControl`, `lib/rate_control`, `mc_rate_control`,
//! and the gyro filtering of `sensors/vehicle_angular_velocity`), written
//! from their equations.
//!
//! Per step, with q the measured attitude, q_d the setpoint, Ω the gyro:
//!
//! 1. **Gyro** (`vehicle_angular_velocity`): Ω_f = LPF2p(Ω) at
//!    `IMU_GYRO_CUTOFF`; α = AlphaFilter((Ω_f − Ω_f,prev)/dt) at
//!    `IMU_DGYRO_CUTOFF` — the D term acts on the derivative of the *filtered* rate.
//! 2. **Attitude** (`AttitudeControl::update`): the tilt part first. With
//!    e_z = R(q)·ẑ and e_z,d = R(q_d)·ẑ, q_red = q(e_z → e_z,d) ⊗ q (the
//!    setpoint with the vehicle's yaw), q_mix = canonical(q_red⁻¹ ⊗ q_d) (a
//!    pure yaw), and the yaw part scaled by w = `MC_YAW_WEIGHT`:
//!    q_d' = q_red ⊗ (cos(w·acos q_mix,w), 0, 0, sin(w·asin q_mix,z)).
//!    Then q_e = q⁻¹ ⊗ q_d', e = 2·canonical(q_e)_xyz and
//!    Ω_sp = e ∘ (K_φ, K_θ, K_ψ/w) + R(q)ᵀẑ·ψ̇_sp, clamped to `MC_*RATE_MAX`
//!    (K = `MC_ROLL_P`, `MC_PITCH_P`, `MC_YAW_P`; the division by w undoes the
//!    yaw weight's scaling of the small-error gain, as PX4 does).
//! 3. **Rate** (`RateControl::update`), parallel form with the `K` gain folded
//!    in as PX4 does (P = K·`MC_*RATE_P`, I = K·`MC_*RATE_I`, D = K·`MC_*RATE_D`):
//!    τ_n = P∘(Ω_sp − Ω_f) + ι − D∘α + FF∘Ω_sp.
//! 4. **Integrator** (`updateIntegral`), after τ_n: per axis, if the allocator
//!    could not deliver the torque in the positive (negative) direction at the
//!    last step, the error is clipped to ≤ 0 (≥ 0), so integration only moves
//!    out of saturation; the gain is reduced for large errors by
//!    f = max(0, 1 − (e/400°/s)²); ι ← clamp(ι + f·I·e·dt, ±`MC_*_INT_LIM`).
//! 5. **Yaw torque** (`mc_rate_control`): τ_n,z ← AlphaFilter(τ_n,z) at `MC_YAW_TQ_CUTOFF`.
//! 6. **To the plant**: u = g ∘ τ_n with g from the allocator's torque
//!    normalisation ([`super::px4_params`]).
//!
//! The direction of saturation is PX4's: the unallocated torque
//! (τ_n,requested − τ_n,delivered) > ε (ε = `FLT_EPSILON`) marks positive
//! saturation, < −ε negative, computed from [`FlightController::delivered`].
//!
//! ## Where the port differs from PX4, and why
//! - PX4 runs the attitude loop in its own module at the estimator rate and the
//!   rate loop at the gyro rate; here both run in one step.
//! - PX4 filters the gyro at the sensor's raw rate (often 1–8 kHz) and
//!   publishes at `IMU_GYRO_RATEMAX`; here there is one gyro sample per step,
//!   and the filters are designed for [`Px4Settings::sample_period_s`]
//!   (re-formed, as PX4 does, when the step size differs by more than 1 %).
//! - PX4 resets its gyro filter to the last published rate (zero at boot); the
//!   port resets it to the first sample it sees (a safe first sample).
//! - No landed state: the integrators always run (PX4 stops them on the ground).
//! - The setpoint: a [`Reference`] setpoint p is the Euler (z-y-x) attitude
//!   setpoint, q_d = q(p), as PX4 builds it from roll, pitch, yaw; a trajectory's
//!   ψ̇_r is PX4's yaw-rate feed-forward (`yaw_sp_move_rate`); PX4 feeds
//!   nothing forward on roll and pitch in this version.
//! - Newer PX4 (after v1.15) adds an attitude reference model (`MC_REF_W_N`,
//!   `MC_REF_FF`) and lowers the `MC_ROLL_P`/`MC_PITCH_P` defaults; not ported.

use super::clamp;
use super::filters::{AlphaFilter, Px4LowPass2p};
use super::px4_params::Px4Settings;
use super::quat::{canonical, dcm_z, from_two_vectors, inverse, normalized, world_z_in_body};
use crate::attitude::quaternion_from_euler_zyx;
use crate::controller::Reference;
use crate::error::SettingsError;
use crate::interface::{admit, Delivered, FlightController, Output, SensorData, StepFlags};
use crate::Real;
use nalgebra::{Quaternion, Vector1, Vector3};

/// The signals of the last step, for logs and tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Px4Diagnostics<T: Real> {
    /// e = 2·q_e,xyz, rad (small-angle attitude error).
    pub attitude_error_rad: Vector3<T>,
    /// Ω_sp after the limits, rad/s.
    pub rate_setpoint_rad_s: Vector3<T>,
    /// Ω_f, the filtered gyro, rad/s.
    pub rate_filtered_rad_s: Vector3<T>,
    /// α, the filtered angular acceleration, rad/s².
    pub angular_accel_rad_s2: Vector3<T>,
    /// τ_n, the normalised torque setpoint (after the yaw filter).
    pub torque_normalized: Vector3<T>,
    /// ι, the rate integrators (normalised torque), after this step's update.
    pub rate_integral: Vector3<T>,
    /// Saturation seen at the last allocation: positive, negative direction.
    pub saturation_positive: [bool; 3],
    /// See `saturation_positive`.
    pub saturation_negative: [bool; 3],
}

impl<T: Real> Px4Diagnostics<T> {
    fn zeros() -> Self {
        let z = Vector3::zeros();
        Self {
            attitude_error_rad: z,
            rate_setpoint_rad_s: z,
            rate_filtered_rad_s: z,
            angular_accel_rad_s2: z,
            torque_normalized: z,
            rate_integral: z,
            saturation_positive: [false; 3],
            saturation_negative: [false; 3],
        }
    }
}

/// PX4's attitude + rate cascade. No allocation, no panics, `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Px4Controller<T: Real> {
    settings: Px4Settings<T>,
    /// Attitude P gains, yaw divided by the yaw weight.
    att_p: Vector3<T>,
    yaw_weight: T,
    rate_limit_rad_s: Vector3<T>,
    gain_p: Vector3<T>,
    gain_i: Vector3<T>,
    gain_d: Vector3<T>,
    gain_ff: Vector3<T>,
    int_limit: Vector3<T>,
    gyro_lpf: Px4LowPass2p<T, 3>,
    /// The step size the gyro filters were formed for, s.
    filter_period_s: T,
    dgyro_lpf: AlphaFilter<T, 3>,
    yaw_torque_lpf: AlphaFilter<T, 1>,
    rate_int: Vector3<T>,
    rate_filtered_prev: Vector3<T>,
    /// The u of the last output and what was delivered of it.
    requested_u: Vector3<T>,
    delivered_u: Vector3<T>,
    started: bool,
    last: Output<T>,
    diagnostics: Px4Diagnostics<T>,
}

impl<T: Real> Px4Controller<T> {
    /// Builds the controller, validating every setting.
    pub fn new(settings: Px4Settings<T>) -> Result<Self, SettingsError> {
        settings.validate()?;
        let p = &settings.params;
        let yaw_weight = p.mc_yaw_weight;
        let mut att_p = Vector3::new(p.mc_roll_p, p.mc_pitch_p, p.mc_yaw_p);
        if yaw_weight > T::lit(1e-4) {
            att_p[2] /= yaw_weight;
        }
        let deg = T::lit(core::f64::consts::PI / 180.0);
        let k = Vector3::new(p.mc_rollrate_k, p.mc_pitchrate_k, p.mc_yawrate_k);
        let h = settings.sample_period_s;
        let (gyro_lpf, dgyro_lpf) = Self::gyro_filters(&settings, h);
        Ok(Self {
            att_p,
            yaw_weight,
            rate_limit_rad_s: Vector3::new(p.mc_rollrate_max, p.mc_pitchrate_max, p.mc_yawrate_max)
                * deg,
            gain_p: k.component_mul(&Vector3::new(
                p.mc_rollrate_p,
                p.mc_pitchrate_p,
                p.mc_yawrate_p,
            )),
            gain_i: k.component_mul(&Vector3::new(
                p.mc_rollrate_i,
                p.mc_pitchrate_i,
                p.mc_yawrate_i,
            )),
            gain_d: k.component_mul(&Vector3::new(
                p.mc_rollrate_d,
                p.mc_pitchrate_d,
                p.mc_yawrate_d,
            )),
            gain_ff: Vector3::new(p.mc_rollrate_ff, p.mc_pitchrate_ff, p.mc_yawrate_ff),
            int_limit: Vector3::new(p.mc_rr_int_lim, p.mc_pr_int_lim, p.mc_yr_int_lim),
            gyro_lpf,
            filter_period_s: h,
            dgyro_lpf,
            yaw_torque_lpf: AlphaFilter::new(p.mc_yaw_tq_cutoff.to_f64()),
            rate_int: Vector3::zeros(),
            rate_filtered_prev: Vector3::zeros(),
            requested_u: Vector3::zeros(),
            delivered_u: Vector3::zeros(),
            started: false,
            last: Output::idle(),
            diagnostics: Px4Diagnostics::zeros(),
            settings,
        })
    }

    fn gyro_filters(
        settings: &Px4Settings<T>,
        period_s: T,
    ) -> (Px4LowPass2p<T, 3>, AlphaFilter<T, 3>) {
        let fs = 1.0 / period_s.to_f64();
        (
            Px4LowPass2p::new(fs, settings.params.imu_gyro_cutoff.to_f64()),
            AlphaFilter::new(settings.params.imu_dgyro_cutoff.to_f64()),
        )
    }

    /// The settings in use.
    pub fn settings(&self) -> &Px4Settings<T> {
        &self.settings
    }

    /// The signals of the last step.
    pub fn diagnostics(&self) -> &Px4Diagnostics<T> {
        &self.diagnostics
    }

    /// `AttitudeControl::update`: the rate setpoint for attitude `q` and
    /// setpoint `qd` (both unit), with yaw-rate feed-forward `yawspeed_rad_s`.
    /// Returns (Ω_sp, e, whether a limit was active).
    fn attitude_update(
        &self,
        q: &Quaternion<T>,
        qd: &Quaternion<T>,
        yawspeed_rad_s: T,
    ) -> (Vector3<T>, Vector3<T>, bool) {
        let one = T::one();
        let e_z = dcm_z(q);
        let e_z_d = dcm_z(qd);
        let mut qd_red = from_two_vectors(&e_z, &e_z_d);
        let corner = one - T::lit(1e-5);
        if qd_red.i.abs() > corner || qd_red.j.abs() > corner {
            // Thrust axes opposite: full attitude control already gives no yaw input.
            qd_red = *qd;
        } else {
            qd_red *= q;
        }
        let mut q_mix = canonical(&(inverse(&qd_red) * qd));
        q_mix.w = clamp(q_mix.w, -one, one);
        q_mix.k = clamp(q_mix.k, -one, one);
        let w = self.yaw_weight;
        let acos_w = T::frac_pi_2() - q_mix.w.asin_libm();
        let (_, c) = (w * acos_w).sin_cos_libm();
        let (s, _) = (w * q_mix.k.asin_libm()).sin_cos_libm();
        let qd_weighted = qd_red * Quaternion::new(c, T::zero(), T::zero(), s);
        let qe = canonical(&(inverse(q) * qd_weighted));
        let two = T::lit(2.0);
        let e = Vector3::new(qe.i, qe.j, qe.k) * two;
        let mut rate_sp = e.component_mul(&self.att_p) + world_z_in_body(q) * yawspeed_rad_s;
        let limited = super::clamp_abs(&mut rate_sp, &self.rate_limit_rad_s);
        (rate_sp, e, limited)
    }

    /// Saturation direction per axis from the last request and delivery.
    fn saturation(&self) -> ([bool; 3], [bool; 3]) {
        let eps = T::lit(f64::from(f32::EPSILON));
        let mut pos = [false; 3];
        let mut neg = [false; 3];
        for i in 0..3 {
            let unallocated =
                (self.requested_u[i] - self.delivered_u[i]) / self.settings.torque_scale[i];
            pos[i] = unallocated > eps;
            neg[i] = unallocated < -eps;
        }
        (pos, neg)
    }
}

impl<T: Real> FlightController<T> for Px4Controller<T> {
    fn name(&self) -> &'static str {
        "px4"
    }

    fn step(&mut self, sensors: &SensorData<T>, reference: &Reference<T>, dt_s: T) -> Output<T> {
        let checked = self.settings.envelope.check(sensors);
        let (s, r) = match admit(&mut self.last, checked, reference, dt_s) {
            Ok(admitted) => admitted,
            Err(held) => return held,
        };
        // mc_rate_control guards dt to [0.125 ms, 20 ms]; vehicle_angular_velocity
        // its differentiation interval to [20 us, 20 ms].
        let dt_rate = clamp(dt_s, T::lit(0.000125), T::lit(0.02));
        let dt_diff = clamp(dt_s, T::lit(0.00002), T::lit(0.02));

        // 1. Gyro filters (re-formed when the rate moves by more than 1 %).
        let off = (dt_s - self.filter_period_s).abs() > T::lit(0.01) * self.filter_period_s;
        if off {
            let (lpf, dlpf) = Self::gyro_filters(&self.settings, dt_s);
            let (rate, accel) = (self.rate_filtered_prev, *self.dgyro_lpf.state());
            self.gyro_lpf = lpf;
            self.dgyro_lpf = dlpf;
            self.filter_period_s = dt_s;
            if self.started {
                self.gyro_lpf.reset(&rate);
                self.dgyro_lpf.reset(&accel);
            }
        }
        let omega = s.omega_b_rad_s;
        let rate_f = if self.started {
            self.gyro_lpf.apply(&omega)
        } else {
            self.dgyro_lpf.reset(&Vector3::zeros());
            self.rate_filtered_prev = omega;
            self.gyro_lpf.reset(&omega)
        };
        let raw_accel = (rate_f - self.rate_filtered_prev) / dt_diff;
        self.rate_filtered_prev = rate_f;
        let period = self.filter_period_s;
        let accel = self.dgyro_lpf.update(&raw_accel, period);
        self.started = true;

        // 2. Attitude loop.
        let q = *s.q_ib.quaternion();
        let qd = normalized(quaternion_from_euler_zyx(&r.r_rad).quaternion());
        let (rate_sp, e, rate_limited) = self.attitude_update(&q, &qd, r.r_dot_rad_s[2]);

        // 3. Rate PID with feed-forward.
        let rate_error = rate_sp - rate_f;
        let mut torque = self.gain_p.component_mul(&rate_error) + self.rate_int
            - self.gain_d.component_mul(&accel)
            + self.gain_ff.component_mul(&rate_sp);

        // 4. Integrator with PX4's allocator-saturation anti-windup.
        let (sat_pos, sat_neg) = self.saturation();
        let i_rate_ref = T::lit(400f64.to_radians());
        let mut state_limited = false;
        for i in 0..3 {
            let mut e_i = rate_error[i];
            if sat_pos[i] && e_i > T::zero() {
                e_i = T::zero();
                state_limited = true;
            }
            if sat_neg[i] && e_i < T::zero() {
                e_i = T::zero();
                state_limited = true;
            }
            let f = e_i / i_rate_ref;
            let i_factor = (T::one() - f * f).max(T::zero());
            let next = self.rate_int[i] + i_factor * self.gain_i[i] * e_i * dt_rate;
            if next.is_finite() {
                self.rate_int[i] = clamp(next, -self.int_limit[i], self.int_limit[i]);
            }
            state_limited |=
                self.rate_int[i].abs() >= self.int_limit[i] && self.gain_i[i] > T::zero();
        }

        // 5. Yaw torque low-pass.
        torque[2] = self
            .yaw_torque_lpf
            .update(&Vector1::new(torque[2]), dt_rate)[0];
        // PX4 publishes 0 for a non-finite torque; with checked inputs and
        // finite gains this never triggers, but keeps the output finite.
        let torque = torque.map(|x| if x.is_finite() { x } else { T::zero() });

        // 6. To the plant.
        let u = torque.component_mul(&self.settings.torque_scale);
        self.requested_u = u;
        self.delivered_u = u;
        self.diagnostics = Px4Diagnostics {
            attitude_error_rad: e,
            rate_setpoint_rad_s: rate_sp,
            rate_filtered_rad_s: rate_f,
            angular_accel_rad_s2: accel,
            torque_normalized: torque,
            rate_integral: self.rate_int,
            saturation_positive: sat_pos,
            saturation_negative: sat_neg,
        };
        self.last = Output {
            u,
            u_t: r.u_t,
            flags: StepFlags {
                rate_limited,
                state_limited,
                actuator_saturated: sat_pos.iter().chain(sat_neg.iter()).any(|b| *b),
                ..StepFlags::default()
            },
        };
        self.last
    }

    fn delivered(&mut self, delivered: &Delivered<T>) {
        if delivered.u.iter().all(|x| x.is_finite()) {
            self.delivered_u = delivered.u;
        }
    }

    fn reset(&mut self) {
        let (lpf, dlpf) = Self::gyro_filters(&self.settings, self.settings.sample_period_s);
        self.gyro_lpf = lpf;
        self.dgyro_lpf = dlpf;
        self.filter_period_s = self.settings.sample_period_s;
        self.yaw_torque_lpf = AlphaFilter::new(self.settings.params.mc_yaw_tq_cutoff.to_f64());
        self.rate_int = Vector3::zeros();
        self.rate_filtered_prev = Vector3::zeros();
        self.requested_u = Vector3::zeros();
        self.delivered_u = Vector3::zeros();
        self.started = false;
        self.last = Output::idle();
        self.diagnostics = Px4Diagnostics::zeros();
    }
}
