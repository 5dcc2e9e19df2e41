//! Worst-case magnitudes inside the input envelope, and the settings they
//! rule out.
//!
//! Every number of a step is bounded once its inputs lie in the envelope of
//! [`crate::envelope`] (|η_i|, |p_i|, |r_i| ≤ A; |Ω_i|, |ṙ_i| ≤ W; |sin|,
//! |cos| ≤ S = [`TRIG_MAX`]; h ≤ h_max = `dt_max_ratio`/f_s). The bounds,
//! per axis, in f64:
//!
//! - reference: without prefilter |r| ≤ A and |ṙ| ≤ W. The prefilter of
//!   eq. 47 has a non-negative impulse response of unit area, so its forced
//!   response stays within max|p| ≤ A; its free response from a state set by
//!   `reset_prefilter` (|r₀| ≤ A, |ṙ₀| ≤ W) adds at most A + τ·W/e to r and
//!   W + A/(e·τ) to ṙ, and the forced ṙ is at most 2A/(e·τ). So
//!   R = 2A + τ_max·W and Ṙ = W + 2A/τ_min bound both modes, and
//!   |r̈_i| ≤ (A + R)/τ_i² + 2Ṙ/τ_i;
//! - x1 = η − r: X1 = A + R;
//! - x2 = W(η)·Ω − ṙ: with 1/cos θ floored at 1/cos θ_guard (Remark 5),
//!   |η̇_i| ≤ W·(1 + 2S²/cos θ_guard), so X2 = W·(1 + 2S²/cos θ_guard) + Ṙ;
//! - x3: X3 = `integral_limit_rad_s` (anti-windup clamp);
//! - u_LQR = −K·x: |u_LQR,i| ≤ L_i = Σ_j |K_ij|·X_j (the PID law alike);
//! - the estimate |Δ̂_i| ≤ D_i, held there by the observer's anti-windup
//!   (see [`crate::observer`]): D_i = `max_abs_u`_i, and with the
//!   compensation applied through a mixer the rotors' authority_i if smaller
//!   (a compensation beyond what the rotors deliver only winds the observer
//!   up; an estimate that is only tracked keeps reporting how large Δ is);
//! - u = clip(u_LQR + u_dist, ±`max_abs_u`), and the input that reaches the
//!   vehicle |u_applied,i| ≤ U_i = the mixer's authority (or `max_abs_u`
//!   with ideal actuation);
//! - observer state q1 (eq. 31) is a first-order filter of
//!   −g²·x1 + V^N·u_applied, (re)started at 0, at x2 − g·x1 (bumpless) or at
//!   x2 − g·x1 − g·e with |g·e| ≤ V^N·D/g (anti-windup), so
//!   |q1_i| ≤ B1_i = X2 + g·X1 + V^N·U/g; it is clamped at 2·B1_i (Euler
//!   steps with g·h ≤ 1 and RK4 steps never reach it: each is a convex
//!   combination of q1 and the filter's fixed point; AB2 can overshoot);
//! - observer state q2 (eq. 32) stays within x1 ± D·V^N/g² after the
//!   anti-windup, so |q2_i| ≤ X1 + D·V^N/g².
//!
//! [`build`] refuses, naming the field, every setting for which one of these
//! bounds, or a product formed from it in the step, is not representable with
//! a margin of [`HEADROOM`] below the largest finite value of the working
//! precision (f32 or f64): a gain of 10³⁰⁰, ω_max = 10²⁰⁰ (ω_max² = ∞), g = 10¹⁶⁰.
//! It also refuses observer bandwidths whose discretisation would be unstable
//! at the longest accepted step: g·h_max must stay below the real-axis
//! stability limit of the method ([`stability_limit`]).
//!
//! [`TRIG_MAX`]: crate::envelope::TRIG_MAX

use crate::controller::{ControllerSettings, FeedbackLaw};
use crate::envelope::TRIG_MAX;
use crate::error::SettingsError;
use crate::mixer::Mixer;
use crate::{Discretization, Real};
use nalgebra::Vector3;

/// How far below the largest finite value of the working precision every
/// worst-case magnitude must stay: 2²⁰ ≈ 10⁶, room for the sums and products
/// the step forms from them (f32: magnitudes up to 3·10³²; f64: 1.7·10³⁰²).
pub const HEADROOM: f64 = 1_048_576.0;

/// The largest g·h for which a method's step of the observer (double pole at
/// −g) is stable: Euler |1 − gh| < 1 → 2; RK4 → 2.78 (its real-axis limit is
/// 2.7853); AB2 with constant steps → 1.
pub const fn stability_limit(method: Discretization) -> f64 {
    match method {
        Discretization::Euler => 2.0,
        Discretization::RungeKutta4 => 2.78,
        Discretization::AdamsBashforth2 => 1.0,
    }
}

/// The bounds the step enforces, in the working precision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StepLimits<T: Real> {
    /// Clip of the command u, rad²/s².
    pub(crate) max_abs_u: Vector3<T>,
    /// Observer anti-windup: |Δ̂_i| ≤ D_i, rad²/s².
    pub(crate) delta_max: Vector3<T>,
    /// Observer state clamp |q1_i| ≤ 2·B1_i, rad/s.
    pub(crate) q1_max: Vector3<T>,
}

/// Whether `x` is a magnitude precision `T` holds with [`HEADROOM`] to spare.
fn fits<T: Real>(x: f64) -> bool {
    let max = T::max_value().map_or(f64::MAX, T::to_f64);
    x.is_finite() && x <= max / HEADROOM
}

/// Whether `x` is a positive magnitude that `T` holds without underflow to zero
/// (and with headroom).
fn fits_positive<T: Real>(x: f64) -> bool {
    fits::<T>(x) && x > 0.0 && T::lit(x) > T::zero()
}

/// Derives the limits of the step from validated settings (and the mixer built
/// from them), refusing settings that would overflow in use.
pub(crate) fn build<T: Real, const N: usize>(
    s: &ControllerSettings<T, N>,
    mixer: Option<&Mixer<T, N>>,
) -> Result<StepLimits<T>, SettingsError> {
    let env = &s.envelope;
    let a = env.max_abs_angle_rad.to_f64();
    let w = env.max_abs_rate_rad_s.to_f64();
    let dt_max = env.dt_max_s().to_f64();
    let trig = TRIG_MAX;
    let cos_guard = s.pitch_guard_rad.cos().to_f64();

    let (r_max, r_dot_max) = match &s.prefilter_time_constant_s {
        Some(tau) => {
            let (mut tau_min, mut tau_max) = (f64::INFINITY, 0.0_f64);
            for (i, t) in tau.iter().enumerate() {
                let t = t.to_f64();
                if !fits::<T>(1.0 / (t * t)) {
                    return Err(SettingsError::at(
                        "prefilter.time_constant_s",
                        i,
                        "is so short that 1/tau^2 overflows",
                    ));
                }
                tau_min = tau_min.min(t);
                tau_max = tau_max.max(t);
            }
            (2.0 * a + tau_max * w, w + 2.0 * a / tau_min)
        }
        None => (a, w),
    };
    // r̈ = a²·(p − r) + 2a·ṙ (eq. 47), with |p − r| ≤ A + R and |ṙ| ≤ Ṙ.
    if let Some(tau) = &s.prefilter_time_constant_s {
        for (i, t) in tau.iter().enumerate() {
            let t = t.to_f64();
            if !fits::<T>((a + r_max) / (t * t) + 2.0 * r_dot_max / t) {
                return Err(SettingsError::at(
                    "prefilter.time_constant_s",
                    i,
                    "is so short that the reference's second derivative overflows within the envelope",
                ));
            }
        }
    }
    let x1 = a + r_max;
    let x2 = w * (1.0 + 2.0 * trig * trig / cos_guard) + r_dot_max;
    if !(fits::<T>(x1) && fits::<T>(x2) && fits::<T>(x1 * dt_max)) {
        return Err(SettingsError::new(
            "envelope",
            "admits errors x1, x2 too large to represent (angle or rate limits, pitch guard, prefilter)",
        ));
    }
    let x_max = |j: usize| match j / 3 {
        0 => x1,
        1 => x2,
        _ => s.integral_limit_rad_s[j % 3].to_f64(),
    };

    // |u_LQR,i| ≤ L_i.
    let mut l = [0.0_f64; 3];
    match &s.law {
        FeedbackLaw::Lqr(k) => {
            // Column-major, as `lqr.k` indices are elsewhere.
            for (idx, kij) in k.iter().enumerate() {
                let (i, j) = (idx % 3, idx / 3);
                let term = kij.to_f64().abs() * x_max(j);
                l[i] += term;
                if !(fits::<T>(term) && fits::<T>(l[i])) {
                    return Err(SettingsError::at(
                        "lqr.k",
                        idx,
                        if j < 6 {
                            "times the largest error x1, x2 the envelope admits overflows"
                        } else {
                            "times the integral bound state.integral_limit_rad_s overflows"
                        },
                    ));
                }
            }
        }
        FeedbackLaw::Pid(g) => {
            for (i, li) in l.iter_mut().enumerate() {
                for (field, gain, x) in [
                    ("pid.kp", g.kp[i], x1),
                    ("pid.kd", g.kd[i], x2),
                    ("pid.ki", g.ki[i], x_max(6 + i)),
                ] {
                    *li += gain.to_f64().abs() * x;
                    if !fits::<T>(*li) {
                        return Err(SettingsError::at(
                            field,
                            i,
                            "times the largest error state the envelope admits overflows",
                        ));
                    }
                }
            }
        }
    }

    for (i, u) in s.max_abs_u.iter().enumerate() {
        if !(u.is_finite() && *u > T::zero() && fits::<T>(u.to_f64())) {
            return Err(SettingsError::at(
                "max_abs_u",
                i,
                "must be positive and finite (and far from overflow)",
            ));
        }
    }

    let authority = match mixer {
        Some(m) => {
            let limits = m.limits();
            let hi = limits.speed_max_rad_s.to_f64() * limits.speed_max_rad_s.to_f64();
            let eff = m.effectiveness();
            let pinv = m.pseudo_inverse();
            let m_max = eff.iter().fold(0.0_f64, |acc, x| acc.max(x.to_f64().abs()));
            let pinv_max = pinv
                .iter()
                .fold(0.0_f64, |acc, x| acc.max(x.to_f64().abs()));
            let n_min = (0..N).fold(f64::INFINITY, |acc, i| acc.min(pinv[(i, 0)].to_f64()));
            let rotors = N as f64;
            if !(fits::<T>(hi * rotors * m_max) && fits::<T>(4.0 * rotors * hi / n_min)) {
                return Err(SettingsError::new(
                    "mixer.speed_max_rad_s",
                    "is so large that omega_max^2 overflows in the allocation",
                ));
            }
            // The mixer receives u clipped to ±max_abs_u.
            let u_req = s
                .max_abs_u
                .iter()
                .fold(0.0_f64, |acc, u| acc.max(u.to_f64()));
            if !fits::<T>(4.0 * rotors * u_req * pinv_max / n_min) {
                return Err(SettingsError::new(
                    "max_abs_u",
                    "is so large that the torque allocation overflows",
                ));
            }
            Some(m.authority())
        }
        None => None,
    };

    let mut limits = StepLimits {
        max_abs_u: s.max_abs_u,
        delta_max: s.max_abs_u,
        q1_max: Vector3::zeros(),
    };
    let method = s.observer.discretization;
    for i in 0..3 {
        let g = s.observer.g_obs_rad_s[i].to_f64();
        let v = s.observer.v_nominal[i].to_f64();
        if !(g * dt_max < stability_limit(method)) {
            return Err(SettingsError::at(
                "observer.g_obs_rad_s",
                i,
                "times the longest accepted step (envelope.dt_max_ratio / envelope.rate_hz) \
                 exceeds the stability limit of the discretisation",
            ));
        }
        if !fits_positive::<T>(g * g) {
            return Err(SettingsError::at(
                "observer.g_obs_rad_s",
                i,
                "gives g^2 out of the representable range",
            ));
        }
        if !(fits_positive::<T>(g * g / v) && fits_positive::<T>(v / (g * g))) {
            return Err(SettingsError::at(
                "observer.v_nominal",
                i,
                "gives g^2/v_nominal (the observer's gain) out of the representable range",
            ));
        }
        if let (Some(auth), true) = (&authority, s.observer.enabled) {
            if auth[i] < limits.delta_max[i] {
                limits.delta_max[i] = auth[i];
            }
        }
        let u_max = match &authority {
            Some(auth) => auth[i].to_f64(),
            None => s.max_abs_u[i].to_f64(),
        };
        let b1 = x2 + g * x1 + v * u_max / g;
        let e = limits.delta_max[i].to_f64() * v / (g * g);
        if !(fits::<T>(2.0 * b1) && fits::<T>(x1 + e)) {
            return Err(SettingsError::at(
                "observer.v_nominal",
                i,
                "gives observer states (v_nominal * max|u| / g) out of the representable range",
            ));
        }
        limits.q1_max[i] = T::lit(2.0 * b1);
    }
    Ok(limits)
}
