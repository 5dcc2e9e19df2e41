//! Sequential desaturation (`controller.allocation = "sequential-desaturation"`):
//! PX4's multicopter allocator with air-mode off (its default, `MC_AIRMODE =
//! 0`), in the mixer's units.
//!
//! With P the (reduced) pseudo-inverse, its columns p_φ, p_θ, p_ψ, and n the
//! collective direction ([`crate::allocation`]), the demand is built and
//! repaired axis by axis, each repair moving ω² along one column only:
//!
//! 1. w = n·u_T + p_φ·u_φ + p_θ·u_θ (yaw left out);
//! 2. along n, but only to *lower* the collective (never raised to make room);
//! 3. along p_φ, then along p_θ (roll and pitch give way);
//! 4. w += p_ψ·u_ψ, then along p_ψ with the upper limit raised by 15 % of the
//!    rotor range (some yaw is kept at full thrust);
//! 5. along n again, lowering only; then every ω² is clipped to the limits.
//!
//! One repair along a column d: for each rotor outside [ω_min², ω_max²] whose
//! |d_i| is at least 0.2 of the column's largest (a weak entry would need a
//! huge gain), the gain k_i that brings it back to its limit; the gain is
//! k = min(0, min k_i) + max(0, max k_i) (one side saturated: it is fixed;
//! both: they balance), applied, then half of the gain recomputed at the new
//! point is applied once more. Two passes, so the iterations are bounded
//! (eleven sweeps over the rotors per allocation).
//!
//! ## Where it differs from the pseudo-inverse mixer
//! - The collective is only ever lowered: at low thrust a torque that needs
//!   a rotor below ω_min is cut instead of the collective rising (the
//!   pseudo-inverse mixer moves the collective both ways, to the nearest
//!   value at which the torques fit).
//! - Roll and pitch are repaired one after the other along their own
//!   columns, which changes the direction of the torque (the pseudo-inverse
//!   mixer scales them together, keeping the direction), and the repair is
//!   the balanced gain above, not the largest feasible scale: it may leave a
//!   rotor outside its limits for the final clip, which then changes every
//!   axis a little.
//! - Yaw may use 15 % beyond ω_max² before the final clip and the last
//!   thrust pass cut it back: at full thrust it keeps some yaw authority at
//!   the cost of collective.
//! - PX4 skips entries below an absolute 0.2 of its normalised mix; here the
//!   threshold is relative to the column's largest entry (the mixer's units
//!   are rotor speeds squared, not normalised thrust).
//!
//! After a failure ([`crate::mixer::Mixer::set_failed_rotors`]) the same
//! steps run on the reduced matrices: failed rotors have zero entries and
//! are commanded 0; an axis no longer reachable has a zero column and is
//! flagged limited whenever it is requested.

use crate::allocation::{finish, request};
use crate::mixer::{Allocation, Mixer};
use crate::Real;
use nalgebra::Vector3;

/// The share of a column's largest entry below which an entry is not used
/// to desaturate (PX4: 0.2 of its normalised mix).
pub const WEAK_ENTRY_SHARE: f64 = 0.2;

/// The margin above ω_max² allowed while yaw is desaturated, as a fraction
/// of ω_max² − ω_min² (PX4: 0.15).
pub const YAW_MARGIN: f64 = 0.15;

/// Allocates (u_T, u) by sequential desaturation (module documentation).
pub(crate) fn allocate<T: Real, const N: usize>(
    mixer: &Mixer<T, N>,
    u_t: T,
    u: &Vector3<T>,
) -> Allocation<T, N> {
    let req = request(mixer, u_t, u);
    let (lo, hi) = (mixer.omega_sq_min, mixer.omega_sq_max);
    let active = req.active;
    let column = |c: usize| {
        let mut d = [T::zero(); N];
        for (i, x) in d.iter_mut().enumerate() {
            if active & (1 << i) != 0 {
                *x = mixer.torque_pinv[(i, c)];
            }
        }
        d
    };
    let (roll, pitch, yaw) = (column(1), column(2), column(3));
    let mut n = mixer.collective;
    for (i, x) in n.iter_mut().enumerate() {
        if active & (1 << i) == 0 {
            *x = T::zero();
        }
    }
    let mut w = [T::zero(); N];
    for i in 0..N {
        w[i] = n[i] * req.u_t + roll[i] * req.u_req[0] + pitch[i] * req.u_req[1];
    }
    let limits = Band { lo, hi, active };
    limits.desaturate(&mut w, &n, true);
    limits.desaturate(&mut w, &roll, false);
    limits.desaturate(&mut w, &pitch, false);
    for i in 0..N {
        w[i] += yaw[i] * req.u_req[2];
    }
    let widened = Band {
        hi: hi + (hi - lo) * T::lit(YAW_MARGIN),
        ..limits
    };
    widened.desaturate(&mut w, &yaw, false);
    limits.desaturate(&mut w, &n, true);
    finish(mixer, &req, &w)
}

/// The rotor limits and the rotors that count.
#[derive(Clone, Copy)]
struct Band<T: Real> {
    lo: T,
    hi: T,
    active: u16,
}

impl<T: Real> Band<T> {
    /// The balanced gain along `d` that brings the rotors outside the band
    /// back to it (module documentation); 0 when none is outside.
    #[allow(clippy::needless_range_loop)] // two arrays and a mask, by index
    fn gain<const N: usize>(&self, w: &[T; N], d: &[T; N]) -> T {
        let mut top = T::zero();
        for i in 0..N {
            if self.active & (1 << i) != 0 && d[i].abs() > top {
                top = d[i].abs();
            }
        }
        let threshold = T::lit(WEAK_ENTRY_SHARE) * top;
        let (mut k_min, mut k_max) = (T::zero(), T::zero());
        for i in 0..N {
            if self.active & (1 << i) == 0 || !(d[i].abs() >= threshold) || d[i] == T::zero() {
                continue;
            }
            let target = if w[i] < self.lo {
                self.lo
            } else if w[i] > self.hi {
                self.hi
            } else {
                continue;
            };
            let k = (target - w[i]) / d[i];
            if k < k_min {
                k_min = k;
            }
            if k > k_max {
                k_max = k;
            }
        }
        k_min + k_max
    }

    /// One repair along `d`: the gain, then half the recomputed gain;
    /// `lower_only` skips a repair that would raise the collective.
    fn desaturate<const N: usize>(&self, w: &mut [T; N], d: &[T; N], lower_only: bool) {
        let k = self.gain(w, d);
        if lower_only && k > T::zero() {
            return;
        }
        for i in 0..N {
            w[i] += k * d[i];
        }
        let k = T::lit(0.5) * self.gain(w, d);
        for i in 0..N {
            w[i] += k * d[i];
        }
    }
}
