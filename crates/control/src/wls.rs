//! Weighted least-squares allocation (`controller.allocation =
//! "weighted-least-squares"`), by an active-set method (the algorithm of
//! Härkegård's and Paparazzi's `wls_alloc`, written here for a fixed N).
//!
//! ## Problem
//! With M the (reduced) effectiveness matrix (4×N, eqs. 8 and 10; zero
//! columns for failed rotors), v = (u_T, u_φ, u_θ, u_ψ) the request, W_v =
//! diag of [`WlsSettings::axis_weights`] (zero on an axis the reduced matrix
//! no longer reaches, [`crate::reallocation::ReachableAxes`]), W_u = w_u·I and
//! γ of [`WlsSettings`]:
//!
//! ```text
//! min over ω²   ‖W_v·(M·ω² − v)‖² + γ·‖W_u·(ω² − ω²_pref)‖²
//! subject to    ω_min² ≤ ω_i² ≤ ω_max²  (failed rotors fixed at 0)
//! ```
//!
//! ω²_pref is the unconstrained pseudo-inverse demand of [`crate::allocation`].
//! It meets M·ω² = v on every weighted axis, so when it lies within the limits
//! it is the optimum (both terms zero): unsaturated requests give the
//! pseudo-inverse solution. When it does not, the axis term trades the
//! errors by their weights, and the small rotor term keeps the problem
//! strictly convex (one optimum) and picks, among equally good solutions,
//! the one nearest the pseudo-inverse.
//!
//! ## Method
//! Variables are scaled by ω_max² (x = ω²/ω_max² ∈ [ω_min²/ω_max², 1]), the
//! cost written ½xᵀHx − cᵀx with H = MᵀW_v²M + γw_u²I and c = MᵀW_v²v +
//! γw_u²x_pref. From x₀ = x_pref clipped to the limits, with the clipped
//! rotors in the working set (held at their limit):
//! 1. solve H_FF·p_F = −g_F for the free rotors F (g = Hx − c, the gradient;
//!    a Cholesky factorisation of H_FF, positive definite since γ > 0);
//! 2. if x + p is within the limits, move there; then if every held rotor's
//!    multiplier (g_i at a lower limit, −g_i at an upper one) is
//!    non-negative, x is optimal (the KKT conditions hold); else release the
//!    most negative one;
//! 3. otherwise move along p to the first limit met and hold that rotor.
//!
//! Each iteration costs one N×N factorisation. The cost never increases and
//! the method ends in finitely many iterations (the working sets do not
//! repeat); the number is bounded by [`WlsSettings::max_iterations`]
//! (default 100; a hexarotor typically needs 1 to 4), and at the bound, or
//! should a factorisation fail in rounding, the current iterate — within the
//! limits, never worse than x₀ — is returned. Flags come from what the rotors
//! deliver ([`crate::allocation`]).

pub use crate::allocation::WlsSettings;
use crate::allocation::{finish, request};
use crate::mixer::{Allocation, Mixer};
use crate::reallocation::ReachableAxes;
use crate::Real;
use nalgebra::Vector3;

/// Where a rotor stands in the working set.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Hold {
    Free,
    Lower,
    Upper,
    Failed,
}

/// The outcome of the active-set solver, in its scaled units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<T: Real, const N: usize> {
    /// x = ω²/ω_max², within [lo, 1] (0 on failed rotors).
    pub x: [T; N],
    /// Iterations used (1 ..= max_iterations).
    pub iterations: u16,
    /// The KKT conditions held at the end.
    pub converged: bool,
}

/// Allocates (u_T, u) by weighted least squares (module documentation).
pub(crate) fn allocate<T: Real, const N: usize>(
    mixer: &Mixer<T, N>,
    settings: &WlsSettings<T>,
    u_t: T,
    u: &Vector3<T>,
) -> Allocation<T, N> {
    let req = request(mixer, u_t, u);
    let scale = mixer.omega_sq_max;
    let mut wv = settings.axis_weights;
    match mixer.axes {
        ReachableAxes::All => {}
        ReachableAxes::NoYaw => wv[3] = T::zero(),
        ReachableAxes::ThrustOnly => {
            wv[1] = T::zero();
            wv[2] = T::zero();
            wv[3] = T::zero();
        }
    }
    // The request the reduced matrices deliver: u_T and the torques
    // (the collective's own torque is part of M_r·ω², so v is u itself).
    let v = [
        req.u_t,
        req.u_clipped[0],
        req.u_clipped[1],
        req.u_clipped[2],
    ]
    .map(|x| x / scale);
    let mut m = [[T::zero(); N]; 4];
    for (a, row) in m.iter_mut().enumerate() {
        for (i, x) in row.iter_mut().enumerate() {
            if req.active & (1 << i) != 0 {
                *x = mixer.m[(a, i)];
            }
        }
    }
    // A demand within the limits that meets the request is the optimum
    // (both terms zero): returned as it is, without the rounding of a solve.
    if req.saturated_rotors == 0 {
        let exact = finish(mixer, &req, &req.demand);
        if !(exact.thrust_limited || exact.roll_pitch_limited || exact.yaw_limited) {
            return exact;
        }
    }
    let pref = req.demand.map(|x| x / scale);
    let sol = solve(
        &m,
        &wv.into(),
        &v,
        &pref,
        settings.rotor_weight,
        settings.gamma,
        mixer.omega_sq_min / scale,
        req.active,
        settings.max_iterations,
    );
    let omega_sq = sol.x.map(|x| x * scale);
    finish(mixer, &req, &omega_sq)
}

/// The active-set solver on scaled variables x ∈ [lo, 1] (module
/// documentation): `m` the rows of M (thrust, roll, pitch, yaw), `wv` the
/// axis weights, `v` the request and `pref` the preferred x, all scaled by
/// ω_max²; `wu` and `gamma` as [`WlsSettings`]; rotors outside the bit mask
/// `active` are fixed at 0. Never fails; at most `max_iterations` iterations.
#[allow(clippy::too_many_arguments)]
pub fn solve<T: Real, const N: usize>(
    m: &[[T; N]; 4],
    wv: &[T; 4],
    v: &[T; 4],
    pref: &[T; N],
    wu: T,
    gamma: T,
    lo: T,
    active: u16,
    max_iterations: u16,
) -> Solution<T, N> {
    let hi = T::one();
    let reg = gamma * wu * wu;
    let mut h = [[T::zero(); N]; N];
    let mut c = [T::zero(); N];
    for i in 0..N {
        for a in 0..4 {
            let w2 = wv[a] * wv[a];
            c[i] += w2 * m[a][i] * v[a];
            for j in 0..N {
                h[i][j] += w2 * m[a][i] * m[a][j];
            }
        }
        h[i][i] += reg;
        c[i] += reg * pref[i];
    }
    let h_max = h.iter().flatten().fold(T::zero(), |a, x| a.max(x.abs()));
    let c_max = c.iter().fold(T::zero(), |a, x| a.max(x.abs()));
    let tol = T::default_epsilon() * T::lit(64.0 * N as f64) * (h_max + c_max);

    let mut hold = [Hold::Free; N];
    let mut x = [T::zero(); N];
    for i in 0..N {
        if active & (1 << i) == 0 {
            hold[i] = Hold::Failed;
        } else if !(pref[i] > lo) {
            x[i] = lo;
            hold[i] = Hold::Lower;
        } else if pref[i] >= hi {
            x[i] = hi;
            hold[i] = Hold::Upper;
        } else {
            x[i] = pref[i];
        }
    }
    let gradient = |x: &[T; N]| {
        let mut g = [T::zero(); N];
        for i in 0..N {
            g[i] = -c[i];
            for j in 0..N {
                g[i] += h[i][j] * x[j];
            }
        }
        g
    };
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations {
        iterations += 1;
        let g = gradient(&x);
        let mut free = 0u16;
        let mut rhs = [T::zero(); N];
        for i in 0..N {
            if hold[i] == Hold::Free {
                free |= 1 << i;
                rhs[i] = -g[i];
            }
        }
        let Some(p) = solve_free(&h, &rhs, free) else {
            break;
        };
        // The first limit met along p, if x + p leaves the box.
        let mut step = T::one();
        let mut blocking = None;
        for i in 0..N {
            if free & (1 << i) == 0 || p[i] == T::zero() {
                continue;
            }
            let target = x[i] + p[i];
            let (limit, side) = if target > hi {
                (hi, Hold::Upper)
            } else if target < lo {
                (lo, Hold::Lower)
            } else {
                continue;
            };
            let s = (limit - x[i]) / p[i];
            let s = if s > T::zero() { s } else { T::zero() };
            if s < step || blocking.is_none() {
                step = if s < step { s } else { step };
                blocking = Some((i, side));
            }
        }
        for i in 0..N {
            if free & (1 << i) != 0 {
                let y = x[i] + step * p[i];
                x[i] = if y < lo {
                    lo
                } else if y > hi {
                    hi
                } else {
                    y
                };
            }
        }
        if let Some((i, side)) = blocking {
            x[i] = if side == Hold::Upper { hi } else { lo };
            hold[i] = side;
            continue;
        }
        // Within the limits: the multipliers of the held rotors.
        let g = gradient(&x);
        let mut worst: Option<(usize, T)> = None;
        for i in 0..N {
            let lambda = match hold[i] {
                Hold::Lower => g[i],
                Hold::Upper => -g[i],
                _ => continue,
            };
            if lambda < -tol && worst.is_none_or(|(_, l)| lambda < l) {
                worst = Some((i, lambda));
            }
        }
        match worst {
            Some((i, _)) => hold[i] = Hold::Free,
            None => {
                converged = true;
                break;
            }
        }
    }
    Solution {
        x,
        iterations,
        converged,
    }
}

/// Solves H_FF·p_F = rhs_F for the rotors of the bit mask `free` (p = 0
/// elsewhere) by a Cholesky factorisation; `None` if a pivot is not
/// positive (H_FF not positive definite in rounding).
// Index loops: the factor is read by row and by column over the free mask.
#[allow(clippy::needless_range_loop)]
fn solve_free<T: Real, const N: usize>(h: &[[T; N]; N], rhs: &[T; N], free: u16) -> Option<[T; N]> {
    let is_free = |i: usize| free & (1 << i) != 0;
    // L stored in the lower triangle, over the free indices only.
    let mut l = [[T::zero(); N]; N];
    for j in 0..N {
        if !is_free(j) {
            continue;
        }
        let mut d = h[j][j];
        for k in 0..j {
            if is_free(k) {
                d -= l[j][k] * l[j][k];
            }
        }
        if !(d > T::zero() && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[j][j] = d;
        for i in (j + 1)..N {
            if !is_free(i) {
                continue;
            }
            let mut s = h[i][j];
            for k in 0..j {
                if is_free(k) {
                    s -= l[i][k] * l[j][k];
                }
            }
            l[i][j] = s / d;
        }
    }
    let mut y = [T::zero(); N];
    for i in 0..N {
        if !is_free(i) {
            continue;
        }
        let mut s = rhs[i];
        for k in 0..i {
            if is_free(k) {
                s -= l[i][k] * y[k];
            }
        }
        y[i] = s / l[i][i];
    }
    let mut p = [T::zero(); N];
    for i in (0..N).rev() {
        if !is_free(i) {
            continue;
        }
        let mut s = y[i];
        for k in (i + 1)..N {
            if is_free(k) {
                s -= l[k][i] * p[k];
            }
        }
        p[i] = s / l[i][i];
    }
    if p.iter().all(|x| x.is_finite()) {
        Some(p)
    } else {
        None
    }
}
