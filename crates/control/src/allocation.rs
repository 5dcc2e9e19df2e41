//! The choice of allocation algorithm, and what the algorithms share.
//!
//! A [`crate::mixer::Mixer`] turns the request v = (u_T, u_φ, u_θ, u_ψ)
//! (eqs. 8 and 10, rotor-speed-squared units) into rotor speeds squared ω²
//! within [ω_min², ω_max²] by one of three methods ([`AllocationMethod`]):
//!
//! - `pseudo-inverse` (the default, [`crate::mixer`]): ω² = M⁺·v, torques
//!   first, the collective moved to the nearest feasible value, yaw scaled
//!   before roll and pitch, each scale found in closed form;
//! - `sequential-desaturation` ([`crate::desaturation`]): PX4's
//!   desaturation along the pseudo-inverse's columns, axis by axis;
//! - `weighted-least-squares` ([`crate::wls`]): an active-set solution of
//!   min ‖W_v(M·ω² − v)‖² + γ‖W_u(ω² − ω²_pref)‖² within the limits.
//!
//! All three use the same matrices, so a failed rotor is honoured the same
//! way ([`crate::mixer`], "Failed rotors"): the torques through the reduced
//! pseudo-inverse over the axes still reachable, the collective along the
//! direction n that loads every remaining rotor, a failed rotor commanded 0.
//! The unconstrained demand of every method is the pseudo-inverse's,
//! ω²_pinv = P·(u − r·u_T) + n·u_T (P the reduced pseudo-inverse, r the torque
//! n carries; P = M⁺, r = 0 intact), so a request the rotors can meet gives
//! the pseudo-inverse solution whatever the method.
//!
//! The two added methods report their flags by comparing what the rotors
//! deliver, M·ω², with the request: an axis is flagged limited when its
//! delivered value differs from the requested one by more than the rounding
//! of the product (64·N·ε·max|M_ij|·(ω_max² + |u_T|)).

use crate::error::SettingsError;
use crate::mixer::{Allocation, Mixer};
use crate::reallocation::ReachableAxes;
use crate::Real;
use nalgebra::{Vector3, Vector4};

/// The allocation algorithm of a mixer (`controller.allocation`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AllocationMethod<T: Real> {
    /// Minimum-norm allocation with closed-form desaturation ([`crate::mixer`]).
    #[default]
    PseudoInverse,
    /// PX4's sequential desaturation ([`crate::desaturation`]).
    SequentialDesaturation,
    /// Active-set weighted least squares ([`crate::wls`]).
    WeightedLeastSquares(WlsSettings<T>),
}

impl<T: Real> AllocationMethod<T> {
    /// Checks the settings of the method (only WLS has any).
    pub fn validate(&self) -> Result<(), SettingsError> {
        match self {
            AllocationMethod::WeightedLeastSquares(s) => s.validate(),
            _ => Ok(()),
        }
    }
}

/// The most iterations [`WlsSettings::max_iterations`] may ask for.
pub const MAX_WLS_ITERATIONS: u16 = 1000;

/// The largest axis or rotor weight accepted (their squares stay far from
/// overflow in f32).
pub const MAX_WLS_WEIGHT: f64 = 1e3;

/// The range of γ accepted: [1e-9, 1e3].
pub const WLS_GAMMA_RANGE: (f64, f64) = (1e-9, 1e3);

/// Settings of the weighted least-squares allocation ([`crate::wls`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WlsSettings<T: Real> {
    /// W_v: weights of the errors in (u_T, u_φ, u_θ, u_ψ), each in [0, 1000],
    /// not all zero. Default (1, 10, 10, 0.1): roll and pitch first, then the
    /// collective, yaw last.
    pub axis_weights: Vector4<T>,
    /// W_u: the weight of every rotor's deviation from ω²_pref, in (0, 1000].
    /// Default 1.
    pub rotor_weight: T,
    /// γ: how much the rotor term counts against the axis term, in
    /// [1e-9, 1000]. Default 1e-6 (the axes first; the rotor term only picks
    /// among equally good solutions and keeps the problem strictly convex).
    pub gamma: T,
    /// The bound on the active-set iterations, 1..=1000 (each iteration adds
    /// one rotor limit to the working set or removes one). Default 100; at
    /// the bound the last iterate, which is within the limits, is returned.
    pub max_iterations: u16,
}

impl<T: Real> Default for WlsSettings<T> {
    fn default() -> Self {
        Self {
            axis_weights: Vector4::new(T::lit(1.0), T::lit(10.0), T::lit(10.0), T::lit(0.1)),
            rotor_weight: T::one(),
            gamma: T::lit(1e-6),
            max_iterations: 100,
        }
    }
}

impl<T: Real> WlsSettings<T> {
    /// Checks the ranges documented on each field; the error names it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let max_w = T::lit(MAX_WLS_WEIGHT);
        for (i, w) in self.axis_weights.iter().enumerate() {
            if !(w.is_finite() && *w >= T::zero() && *w <= max_w) {
                return Err(SettingsError::at(
                    "allocation.wls.axis_weights",
                    i,
                    "must be finite, in [0, 1000]",
                ));
            }
        }
        if !self.axis_weights.iter().any(|w| *w > T::zero()) {
            return Err(SettingsError::new(
                "allocation.wls.axis_weights",
                "must not all be zero",
            ));
        }
        if !(self.rotor_weight > T::zero() && self.rotor_weight <= max_w) {
            return Err(SettingsError::new(
                "allocation.wls.rotor_weight",
                "must be finite, in (0, 1000]",
            ));
        }
        let (lo, hi) = WLS_GAMMA_RANGE;
        if !(self.gamma >= T::lit(lo) && self.gamma <= T::lit(hi)) {
            return Err(SettingsError::new(
                "allocation.wls.gamma",
                "must be finite, in [1e-9, 1000]",
            ));
        }
        if self.max_iterations == 0 || self.max_iterations > MAX_WLS_ITERATIONS {
            return Err(SettingsError::new(
                "allocation.wls.max_iterations",
                "must be in 1..=1000",
            ));
        }
        Ok(())
    }
}

/// A request prepared for allocation, shared by the added methods.
pub(crate) struct Request<T: Real, const N: usize> {
    /// The collective, finite and within the mixer's cap.
    pub u_t: T,
    /// The torques, finite.
    pub u: Vector3<T>,
    /// The torques, finite and within twice the authority.
    pub u_clipped: Vector3<T>,
    /// The torques to allocate: u − r·u_T, each within twice the authority.
    pub u_req: Vector3<T>,
    /// Bit i: rotor i+1 is not failed.
    pub active: u16,
    /// The unconstrained pseudo-inverse demand ω²_pinv (0 on failed rotors).
    pub demand: [T; N],
    /// Bit i: rotor i+1's demand lies outside the limits.
    pub saturated_rotors: u16,
}

/// Cleans the request as [`Mixer::allocate_pseudo_inverse`] does (non-finite
/// to zero, the collective to its cap; the torques also to twice the
/// authority, beyond which no rotor speed changes anything) and computes
/// the unconstrained demand.
pub(crate) fn request<T: Real, const N: usize>(
    mixer: &Mixer<T, N>,
    u_t: T,
    u: &Vector3<T>,
) -> Request<T, N> {
    let finite = |x: T| if x.is_finite() { x } else { T::zero() };
    let u_t = crate::envelope::clip(finite(u_t), mixer.u_t_cap);
    let u = u.map(finite);
    let two = T::lit(2.0);
    let clipped = Vector3::new(
        crate::envelope::clip(u[0], two * mixer.authority[0]),
        crate::envelope::clip(u[1], two * mixer.authority[1]),
        crate::envelope::clip(u[2], two * mixer.authority[2]),
    );
    let u_req = if mixer.failed == 0 {
        clipped
    } else {
        clipped - mixer.collective_torque * u_t
    };
    let active = !mixer.failed;
    let p = &mixer.torque_pinv;
    let mut demand = [T::zero(); N];
    let mut saturated_rotors = 0u16;
    for (i, d) in demand.iter_mut().enumerate() {
        if active & (1 << i) == 0 {
            continue;
        }
        *d = p[(i, 1)] * u_req[0]
            + p[(i, 2)] * u_req[1]
            + p[(i, 3)] * u_req[2]
            + mixer.collective[i] * u_t;
        if *d < mixer.omega_sq_min || *d > mixer.omega_sq_max {
            saturated_rotors |= 1 << i;
        }
    }
    Request {
        u_t,
        u,
        u_clipped: clipped,
        u_req,
        active,
        demand,
        saturated_rotors,
    }
}

/// The unconstrained demand ω²_pinv of every method for (u_T, u) (module
/// documentation), after the cleaning of the request; 0 on failed rotors.
pub fn unconstrained_demand<T: Real, const N: usize>(
    mixer: &Mixer<T, N>,
    u_t: T,
    u: &Vector3<T>,
) -> [T; N] {
    request(mixer, u_t, u).demand
}

/// Clips ω² to the limits (0 on failed rotors) and reports what it delivers,
/// flags by comparison with the request (module documentation).
pub(crate) fn finish<T: Real, const N: usize>(
    mixer: &Mixer<T, N>,
    request: &Request<T, N>,
    omega_sq: &[T; N],
) -> Allocation<T, N> {
    let (lo, hi) = (mixer.omega_sq_min, mixer.omega_sq_max);
    let mut out = [T::zero(); N];
    for i in 0..N {
        if request.active & (1 << i) == 0 {
            continue;
        }
        let w = omega_sq[i];
        out[i] = if w >= lo && w <= hi {
            w
        } else if w > hi {
            hi
        } else {
            lo
        };
    }
    let (u_t, u) = mixer.forward(&out);
    let m_max = mixer.m.iter().fold(T::zero(), |a, x| a.max(x.abs()));
    let tol = T::default_epsilon() * T::lit(64.0 * N as f64) * m_max * (hi + request.u_t.abs());
    let differs = |a: T, b: T| (a - b).abs() > tol;
    let unreachable_yaw = mixer.axes != ReachableAxes::All && request.u[2] != T::zero();
    Allocation {
        omega_sq: out,
        u_t,
        u,
        saturated_rotors: request.saturated_rotors,
        thrust_limited: differs(u_t, request.u_t),
        yaw_limited: unreachable_yaw || differs(u[2], request.u[2]),
        roll_pitch_limited: differs(u[0], request.u[0]) || differs(u[1], request.u[1]),
    }
}
