//! Robustness analysis of section 4: δ_G of Theorem 9 (eq. 35) and its dependence on the
//! observer bandwidths.
//!
//! With the observer's estimate Δ̂ = G(s)·Δ and u_dist = −Δ̂ (eqs. 28–30), the closed loop of
//! eq. 25 sees the residual disturbance (I − G(s))·Δ:
//!
//! x(s) = (sI − A_H)⁻¹·B·(I − G(s))·Δ(s),  A_H = A − BK (eq. 25),
//!
//! and eq. 35 bounds ‖x‖_∞ ≤ ξ_x(0) + δ_G·‖Δ‖_∞ with
//!
//! δ_G = ‖(sI − A_H)⁻¹·B·(I − G(s))‖₁,
//!
//! the L1 (peak-to-peak) norm: for the impulse response h(t) (9×3),
//! δ_G = max_k ∫₀^∞ Σ_j |h_kj(t)| dt (the largest row sum over the 9 outputs). As the
//! bandwidths g grow, I − G(s) → 0 and δ_G → 0 (Theorem 9).
//!
//! ## Computation ([`l1_norm`], for any stable realisation (A, B, C, D))
//! - **Exact sampling**: on the Parlett–Reinsch balanced realisation, h(t) = C·e^{At}·B and
//!   ḣ(t) = C·A·e^{At}·B are propagated by exact one-step matrices e^{Aτ} (nalgebra's Padé
//!   exponential), one per step length τ.
//! - **Adaptive geometric grid**: step lengths are powers of two, τ = α/|λ|max of the modes
//!   still alive (a mode λ counts as decayed after ln(10¹⁸)/|Re λ|), growing by at most a
//!   factor 2 per step. The literal design (closed-loop poles near 10⁻³ rad/s, observer poles
//!   at 1–5 rad/s) takes a few hundred steps instead of the 10⁸ a uniform grid would need.
//! - **Quadrature of |h|**: on each step, the cubic Hermite interpolant of h (from h and ḣ
//!   at both ends) is integrated in absolute value exactly, splitting at its roots: O(τ⁴) also
//!   across sign changes.
//! - **Refinement**: every step is halved until two resolutions agree to the requested
//!   relative tolerance; the difference is the (conservative, ≈ 15× the O(τ⁴) error of the
//!   finer one) quadrature error estimate.
//! - **Tail bound**: with AᵀP + PA = −I ([`crate::lyapunov`]), V = xᵀPx decays at least as
//!   e^{−t/λmax(P)}, so ∫_T^∞ |c_kᵀx| dt ≤ 2λmax(P)·√(c_kᵀP⁻¹c_k)·√(x(T)ᵀPx(T)) for each
//!   output and input: a rigorous bound. The horizon is extended until it is below 1 % of
//!   the tolerance.
//!
//! The reported error estimate is the quadrature estimate plus the tail bound.

use nalgebra::{Complex, DMatrix, DVector, SMatrix, Vector3};

use crate::balance;
use crate::error::DesignError;
use crate::linalg;
use crate::lyapunov;
use crate::system::{self, StateSpace};

pub use crate::frequency::{
    disturbance_to_error, log_grid, magnitude_phase_deg, observer_filter_response,
};

/// Largest ratio of the fastest mode's |λ| to the slowest decay rate −Re λ that [`l1_norm`]
/// accepts ([`DesignError::TooStiff`] beyond): the grid resolves the fastest mode while it
/// lives and then grows by factors of two, so this bounds the number of steps by about
/// log₂ of it plus the modes' lifetimes in their own time constants. The paper's and the
/// tuned designs are near 10⁴.
pub const MAX_STIFFNESS: f64 = 1e12;

/// Settings of the L1 norm (δ_G) computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L1Settings {
    /// Relative accuracy asked of the norm. Default 1e-6.
    pub rel_tol: f64,
    /// Step length on the coarsest grid, as a fraction α of the time constant 1/|λ| of the
    /// fastest mode still alive. Default 0.25.
    pub resolution: f64,
    /// Most refinements (halvings of every step). Default 6.
    pub max_refinements: usize,
    /// Most samples (steps) over all grids together (coarse and refined), including the
    /// horizon extension: a bound on the work of one norm. Default 2 000 000.
    pub max_samples: usize,
}

impl Default for L1Settings {
    fn default() -> Self {
        Self {
            rel_tol: 1e-6,
            resolution: 0.25,
            max_refinements: 6,
            max_samples: 2_000_000,
        }
    }
}

impl L1Settings {
    /// Checks the settings: `rel_tol` in (0, 1), `resolution` in (0, 2], at least 1000
    /// samples.
    pub fn validate(&self) -> Result<(), DesignError> {
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(DesignError::InvalidSettings {
                field: "rel_tol",
                value: crate::error::fmt_num(self.rel_tol),
                reason: "must lie in (0, 1)",
            });
        }
        if !(self.resolution.is_finite() && self.resolution > 0.0 && self.resolution <= 2.0) {
            return Err(DesignError::InvalidSettings {
                field: "resolution",
                value: crate::error::fmt_num(self.resolution),
                reason: "must lie in (0, 2] (steps of at most two time constants)",
            });
        }
        if self.max_samples < 1000 {
            return Err(DesignError::InvalidSettings {
                field: "max_samples",
                value: self.max_samples.to_string(),
                reason: "must be at least 1000",
            });
        }
        Ok(())
    }
}

/// The L1 norm of a system with its diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct L1Norm {
    /// max_k (Σ_j |D_kj| + ∫₀^∞ Σ_j |h_kj(t)| dt).
    pub value: f64,
    /// Estimated absolute error: quadrature estimate plus tail bound.
    pub error_estimate: f64,
    /// The rigorous bound on the neglected tail ∫_T^∞ (largest over the outputs).
    pub tail_bound: f64,
    /// The row sums, one per output.
    pub row_norms: Vec<f64>,
    /// Integration horizon T, s.
    pub horizon_s: f64,
    /// Steps on the finest grid.
    pub samples: usize,
    /// Refinements used.
    pub refinements: usize,
    /// Whether the error estimate is within `rel_tol`·value.
    pub converged: bool,
}

/// δ_G of Theorem 9 with its diagnostics (the [`L1Norm`] of the 9-output map).
#[derive(Debug, Clone, PartialEq)]
pub struct DeltaG {
    /// δ_G = max_k ∫ Σ_j |h_kj| dt.
    pub value: f64,
    /// Estimated absolute error: quadrature estimate plus tail bound.
    pub error_estimate: f64,
    /// The rigorous bound on the neglected tail.
    pub tail_bound: f64,
    /// ∫ Σ_j |h_kj| dt for each of the 9 outputs (x₁, x₂, x₃ per axis).
    pub row_norms: [f64; 9],
    /// Integration horizon, s.
    pub horizon_s: f64,
    /// Steps on the finest grid.
    pub samples: usize,
    /// Refinements used.
    pub refinements: usize,
    /// Whether the requested tolerance was met.
    pub converged: bool,
}

/// ∫₀^h |p(t)| dt for the cubic Hermite interpolant p with p(0) = y0, p(h) = y1,
/// p'(0) = d0, p'(h) = d1, exactly (split at the roots of p).
fn abs_integral_hermite(h: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> f64 {
    // p(τ) = c0 + c1 τ + c2 τ² + c3 τ³ on τ ∈ [0, 1].
    let c0 = y0;
    let c1 = h * d0;
    let c2 = -3.0 * y0 - 2.0 * h * d0 + 3.0 * y1 - h * d1;
    let c3 = 2.0 * y0 + h * d0 - 2.0 * y1 + h * d1;
    let p = |t: f64| ((c3 * t + c2) * t + c1) * t + c0;
    let big_p = |t: f64| (((0.25 * c3 * t + c2 / 3.0) * t + 0.5 * c1) * t + c0) * t;
    // Monotone pieces: split at the roots of p'(τ) = c1 + 2c2 τ + 3c3 τ² in (0, 1).
    let mut cuts = [0.0f64; 4];
    let mut nc = 1;
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
    let mut push = |t: f64| {
        if t > 0.0 && t < 1.0 && nc < 3 {
            cuts[nc] = t;
            nc += 1;
        }
    };
    if qa.abs() > 1e-14 * (qb.abs() + qc.abs()) {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            let qq = -0.5 * (qb + qb.signum() * sq);
            if qq != 0.0 {
                push(qq / qa);
                push(qc / qq);
            } else {
                push(0.0);
            }
        }
    } else if qb != 0.0 {
        push(-qc / qb);
    }
    cuts[1..nc].sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
    cuts[nc] = 1.0;
    let mut total = 0.0;
    for k in 0..nc {
        let (a, b) = (cuts[k], cuts[k + 1]);
        let (pa, pb) = (p(a), p(b));
        if pa * pb < 0.0 {
            // One root on a monotone piece: bisection to machine precision.
            let (mut lo, mut hi) = (a, b);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if p(mid) * pa > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo <= f64::EPSILON * hi {
                    break;
                }
            }
            let r = 0.5 * (lo + hi);
            total += (big_p(r) - big_p(a)).abs() + (big_p(b) - big_p(r)).abs();
        } else {
            total += (big_p(b) - big_p(a)).abs();
        }
    }
    h * total
}

/// A realisation prepared for integration: balanced, with its time scales and tail
/// certificate.
struct Prepared {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    ca: DMatrix<f64>,
    /// (|λ|, decay time ln(10¹⁸)/|Re λ|) per mode, by decreasing |λ|.
    modes: Vec<(f64, f64)>,
    /// (2·λmax(P), √(c_kᵀP⁻¹c_k) per output, P) if the Lyapunov certificate exists.
    certificate: Option<(f64, Vec<f64>, DMatrix<f64>)>,
    /// Slowest decay rate (for the fallback tail estimate).
    slowest: f64,
}

fn prepare(sys: &StateSpace) -> Result<Prepared, DesignError> {
    let d = balance::parlett_reinsch(&sys.a, 100);
    let dinv = d.map(|x| 1.0 / x);
    let a = balance::similarity(&sys.a, &d);
    let b = balance::scale_rows_cols(&sys.b, &dinv, &DVector::from_element(sys.inputs(), 1.0));
    let c = balance::scale_rows_cols(&sys.c, &DVector::from_element(sys.outputs(), 1.0), &d);
    let ev = linalg::eigenvalues(&a, "the eigenvalues of the realisation")?;
    let worst = ev
        .iter()
        .copied()
        .max_by(|x, y| x.re.partial_cmp(&y.re).unwrap_or(std::cmp::Ordering::Equal))
        .unwrap_or(Complex::new(f64::NAN, 0.0));
    if worst.re.is_nan() || worst.re >= 0.0 {
        return Err(DesignError::NotHurwitz {
            name: "A (of the disturbance-to-state map)",
            eigenvalue: worst,
        });
    }
    let life = (1e18f64).ln();
    let mut modes: Vec<(f64, f64)> = ev.iter().map(|l| (l.norm(), life / -l.re)).collect();
    modes.sort_by(|x, y| y.0.partial_cmp(&x.0).unwrap_or(std::cmp::Ordering::Equal));
    let slowest = ev.iter().map(|l| -l.re).fold(f64::INFINITY, f64::min);
    let fastest = modes.first().map_or(0.0, |m| m.0);
    if fastest.is_nan() || slowest.is_nan() || fastest > MAX_STIFFNESS * slowest {
        return Err(DesignError::TooStiff {
            fastest_rad_s: fastest,
            slowest_rad_s: slowest,
            max_ratio: MAX_STIFFNESS,
        });
    }
    let n = a.nrows();
    let certificate = lyapunov::solve_lyapunov(&a, &(-DMatrix::<f64>::identity(n, n)))
        .ok()
        .and_then(|p| {
            let eig = linalg::symmetric_eigen(p.clone())?;
            let lmax = eig.eigenvalues.max();
            let chol = p.clone().cholesky()?;
            let w = (0..c.nrows())
                .map(|k| {
                    let ck = c.row(k).transpose();
                    ck.dot(&chol.solve(&ck)).max(0.0).sqrt()
                })
                .collect::<Vec<_>>();
            (lmax.is_finite() && lmax > 0.0).then_some((2.0 * lmax, w, p))
        });
    let ca = &c * &a;
    Ok(Prepared {
        a,
        b,
        c,
        ca,
        modes,
        certificate,
        slowest,
    })
}

/// One integration on the grid: the coarse schedule with each step split into 2^`split`.
struct Run {
    rows: Vec<f64>,
    tail: f64,
    horizon: f64,
    samples: usize,
    complete: bool,
}

fn tail_bound(p: &Prepared, x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    match &p.certificate {
        Some((two_lmax, w, pm)) => {
            let mut v = 0.0;
            for j in 0..x.ncols() {
                let xj = x.column(j);
                v += (xj.dot(&(pm * xj))).max(0.0).sqrt();
            }
            w.iter().map(|wk| two_lmax * wk * v).fold(0.0, f64::max)
        }
        // No certificate: the slowest mode's decay applied to the current output (an
        // estimate, not a bound).
        None => {
            (0..y.nrows())
                .map(|k| y.row(k).iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0, f64::max)
                / p.slowest
        }
    }
}

/// One grid: at most `budget` steps (the caller's share of [`L1Settings::max_samples`]).
fn integrate(
    p: &Prepared,
    base_step: f64,
    split: u32,
    settings: &L1Settings,
    budget: usize,
) -> Result<Run, DesignError> {
    let (nout, nin) = (p.c.nrows(), p.b.ncols());
    let mut cache: Vec<(i32, DMatrix<f64>)> = Vec::new();
    let mut phi = |level: i32| -> Result<DMatrix<f64>, DesignError> {
        if let Some((_, m)) = cache.iter().find(|(l, _)| *l == level) {
            return Ok(m.clone());
        }
        let tau = base_step * 2f64.powi(level);
        let m = linalg::expm(&(&p.a * tau), "the one-step matrix e^{Aτ} of the L1 norm")?;
        cache.push((level, m.clone()));
        Ok(m)
    };
    let mut x = p.b.clone();
    let mut y = &p.c * &x;
    let mut yd = &p.ca * &x;
    let mut rows = vec![0.0; nout];
    let mut t = 0.0;
    let mut level = 0i32;
    let mut samples = 0usize;
    let decay_end = p.modes.iter().map(|m| m.1).fold(0.0, f64::max);
    let sub = 2i32.pow(split);
    loop {
        // Coarse level for time t: the fastest mode still alive sets τ = α/|λ|.
        let fastest_alive = p
            .modes
            .iter()
            .find(|m| m.1 > t)
            .map(|m| m.0)
            .unwrap_or_else(|| p.modes.last().map(|m| m.0).unwrap_or(1.0));
        let target = settings.resolution / fastest_alive.max(f64::MIN_POSITIVE);
        let want = ((target / base_step).log2().floor() as i32).max(0);
        level = want.min(level + 1);
        if t >= decay_end {
            let value = rows.iter().copied().fold(0.0, f64::max);
            let tail = tail_bound(p, &x, &y);
            if tail <= 0.01 * settings.rel_tol * value || value == 0.0 && tail == 0.0 {
                return Ok(Run {
                    rows,
                    tail,
                    horizon: t,
                    samples,
                    complete: true,
                });
            }
        }
        if samples >= budget {
            let tail = tail_bound(p, &x, &y);
            return Ok(Run {
                rows,
                tail,
                horizon: t,
                samples,
                complete: false,
            });
        }
        if !linalg::all_finite(&x) {
            return Err(DesignError::OutOfRange {
                what: format!(
                    "the impulse response of the L1 norm stopped being finite at t = {} s",
                    crate::error::fmt_num(t)
                ),
            });
        }
        let fine = level - split as i32;
        let m = phi(fine)?;
        let tau = base_step * 2f64.powi(fine);
        for _ in 0..sub {
            let xn = &m * &x;
            let yn = &p.c * &xn;
            let ydn = &p.ca * &xn;
            for k in 0..nout {
                for j in 0..nin {
                    rows[k] +=
                        abs_integral_hermite(tau, y[(k, j)], yn[(k, j)], yd[(k, j)], ydn[(k, j)]);
                }
            }
            x = xn;
            y = yn;
            yd = ydn;
            t += tau;
            samples += 1;
        }
    }
}

/// The L1 norm max_k (Σ_j |D_kj| + ∫₀^∞ Σ_j |h_kj(t)| dt) of a stable system, with a stated
/// accuracy (see the module doc for the method).
pub fn l1_norm(sys: &StateSpace, settings: &L1Settings) -> Result<L1Norm, DesignError> {
    settings.validate()?;
    let sys = StateSpace::new(sys.a.clone(), sys.b.clone(), sys.c.clone(), sys.d.clone())?;
    let p = prepare(&sys)?;
    let fastest = p.modes.first().map(|m| m.0).unwrap_or(1.0);
    let base_step = settings.resolution / fastest.max(f64::MIN_POSITIVE);
    let feed: Vec<f64> = (0..sys.outputs())
        .map(|k| sys.d.row(k).iter().map(|v| v.abs()).sum())
        .collect();
    let value_of = |r: &Run| -> f64 {
        r.rows
            .iter()
            .zip(&feed)
            .map(|(a, b)| a + b)
            .fold(0.0, f64::max)
    };
    // One budget for all grids: each grid may use what the earlier ones left.
    let mut left = settings.max_samples;
    let mut coarse = integrate(&p, base_step, 0, settings, left)?;
    left = left.saturating_sub(coarse.samples);
    let mut refinements = 0;
    let (fine, diff) = loop {
        refinements += 1;
        let fine = integrate(&p, base_step, refinements as u32, settings, left)?;
        left = left.saturating_sub(fine.samples);
        let diff = coarse
            .rows
            .iter()
            .zip(&fine.rows)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let value = value_of(&fine);
        if diff + fine.tail <= settings.rel_tol * value
            || refinements >= settings.max_refinements
            || !fine.complete
        {
            break (fine, diff);
        }
        coarse = fine;
    };
    let value = value_of(&fine);
    let error_estimate = diff + fine.tail;
    Ok(L1Norm {
        value,
        error_estimate,
        tail_bound: fine.tail,
        row_norms: fine.rows.iter().zip(&feed).map(|(a, b)| a + b).collect(),
        horizon_s: fine.horizon,
        samples: fine.samples,
        refinements,
        converged: fine.complete
            && p.certificate.is_some()
            && error_estimate <= settings.rel_tol * value,
    })
}

/// δ_G of Theorem 9 (eq. 35) for the closed loop A_H (9×9), B (9×3) of eqs. 16, 25 and
/// observer bandwidths g (eq. 29): the L1 norm of (sI − A_H)⁻¹·B·(I − G(s)).
pub fn delta_g(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: &Vector3<f64>,
    settings: &L1Settings,
) -> Result<DeltaG, DesignError> {
    settings.validate()?;
    system::check_bandwidths(g.as_slice())?;
    let a = DMatrix::from_column_slice(9, 9, a_h.as_slice());
    let bd = DMatrix::from_column_slice(9, 3, b.as_slice());
    let sys = system::disturbance_loop(&a, &bd, Some(g.as_slice()))?;
    let n = l1_norm(&sys, settings)?;
    let mut rows = [0.0; 9];
    rows.copy_from_slice(&n.row_norms);
    Ok(DeltaG {
        value: n.value,
        error_estimate: n.error_estimate,
        tail_bound: n.tail_bound,
        row_norms: rows,
        horizon_s: n.horizon_s,
        samples: n.samples,
        refinements: n.refinements,
        converged: n.converged,
    })
}

/// δ_G for bandwidths c·g0 over the scale factors `scales` (Remark 10's tuning knob): it
/// falls as c grows (Theorem 9).
pub fn delta_g_sweep(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g0: &Vector3<f64>,
    scales: &[f64],
    settings: &L1Settings,
) -> Result<Vec<(f64, DeltaG)>, DesignError> {
    let mut out = Vec::with_capacity(scales.len());
    for &c in scales {
        if !(c.is_finite() && c > 0.0) {
            return Err(DesignError::InvalidParameter {
                name: "scale".into(),
                value: crate::error::fmt_num(c),
                reason: "bandwidth scale factors must be positive and finite",
            });
        }
        out.push((c, delta_g(a_h, b, &(g0 * c), settings)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_integral_of_a_cubic_with_a_root() {
        // p(t) = t − 0.5 on [0, 1]: ∫|p| = 1/4.
        let v = abs_integral_hermite(1.0, -0.5, 0.5, 1.0, 1.0);
        assert!((v - 0.25).abs() < 1e-15);
        // p(t) = t³ − t on [0, 2] (roots 0, 1): ∫|p| = 1/4 + (4 − 2 − (1/4 − 1/2)) = 2.5.
        let v = abs_integral_hermite(2.0, 0.0, 6.0, -1.0, 11.0);
        assert!((v - 2.5).abs() < 1e-14, "{v}");
        // Positive quadratic: exact.
        let v = abs_integral_hermite(1.0, 1.0, 4.0, 2.0, 4.0); // (t + 1)²
        assert!((v - 7.0 / 3.0).abs() < 1e-14);
    }

    #[test]
    fn settings_validate() {
        assert!(L1Settings::default().validate().is_ok());
        let bad = L1Settings {
            resolution: 0.0,
            ..L1Settings::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(DesignError::InvalidSettings {
                field: "resolution",
                ..
            })
        ));
    }
}
