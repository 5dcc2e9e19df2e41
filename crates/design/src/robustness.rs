//! Robustness analysis of section 4: the observer filter, the closed-loop
//! disturbance transfer and δ_G of Theorem 9.
//!
//! With the observer's estimate Δ̂ = G(s)·Δ and u_dist = −Δ̂ (eqs. 29, 30), the
//! closed loop of eq. 25 sees the residual disturbance (I − G(s))·Δ:
//!
//! x(s) = (sI − A_H)⁻¹·B·(I − G(s))·Δ(s),  A_H = A − B·K (eq. 25),
//!
//! and eq. 35 bounds ‖x‖_∞ ≤ ξ_x(0) + δ_G·‖Δ‖_∞ with
//!
//! δ_G = ‖(sI − A_H)⁻¹·B·(I − G(s))‖₁,
//!
//! the L1 (peak-to-peak) norm: for the impulse response h(t) (9×3),
//! δ_G = max_k ∫₀^∞ Σ_j |h_kj(t)| dt (the largest row sum over the outputs).
//! Theorem 9: δ_G falls towards 0 as the bandwidths g grow, because
//! I − G(s) → 0.
//!
//! ## Computation
//! The transfer is realised exactly: per axis I − G(s) = (s² + 2gs)/(s + g)²,
//! with G realised by ż₁ = −g·z₁ + z₂, ż₂ = −g·z₂ + g²·Δ, y = z₁, so that
//!
//! ```text
//! d/dt [x; z] = [[A_H, −B·C_z], [0, A_z]]·[x; z] + [B; B_z]·Δ,   h(t) = [I 0]·e^{Āt}·B̄.
//! ```
//!
//! h is sampled exactly by repeated multiplication with e^{Ā·τ} on a grid made
//! of segments of equal steps, each segment's step twice the previous one's
//! (the dynamics span from g ≈ 5 rad/s to the literal design's 10⁻³ rad/s
//! poles), and |h| is integrated by the trapezoid rule. The grid is refined
//! (steps halved) until two resolutions agree to the requested tolerance; the
//! reported error estimate is the difference between the last two
//! resolutions plus a bound on the tail beyond the horizon,
//! ‖h(T)‖₁/σ with σ the slowest decay rate.

use crate::error::DesignError;
use nalgebra::{Complex, DMatrix, Matrix3, SMatrix, Vector3};

/// Eq. 29 per axis: G(jω) = g²/(jω + g)².
pub fn observer_filter_response(g_rad_s: f64, omega_rad_s: f64) -> Complex<f64> {
    let s = Complex::new(0.0, omega_rad_s);
    let d = s + g_rad_s;
    Complex::new(g_rad_s * g_rad_s, 0.0) / (d * d)
}

/// Settings of the δ_G computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L1Settings {
    /// Relative accuracy asked of δ_G. Default 1e-6.
    pub rel_tol: f64,
    /// Steps per segment on the coarsest grid. Default 400.
    pub steps_per_segment: usize,
    /// Horizon as a multiple of the slowest time constant 1/σ. Default 40.
    pub horizon_time_constants: f64,
    /// Most refinements (halvings of every step). Default 6.
    pub max_refinements: usize,
}

impl Default for L1Settings {
    fn default() -> Self {
        Self {
            rel_tol: 1e-6,
            steps_per_segment: 400,
            horizon_time_constants: 40.0,
            max_refinements: 6,
        }
    }
}

impl L1Settings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), DesignError> {
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(DesignError::InvalidSettings {
                field: "rel_tol",
                value: self.rel_tol.to_string(),
                reason: "must lie in (0, 1)",
            });
        }
        if self.steps_per_segment < 16 {
            return Err(DesignError::InvalidSettings {
                field: "steps_per_segment",
                value: self.steps_per_segment.to_string(),
                reason: "must be at least 16",
            });
        }
        if !(self.horizon_time_constants.is_finite() && self.horizon_time_constants >= 10.0) {
            return Err(DesignError::InvalidSettings {
                field: "horizon_time_constants",
                value: self.horizon_time_constants.to_string(),
                reason: "must be at least 10 (the tail bound grows as e^-horizon)",
            });
        }
        Ok(())
    }
}

/// δ_G with its diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct DeltaG {
    /// δ_G = max_k ∫ Σ_j |h_kj| dt.
    pub value: f64,
    /// Estimated absolute error: last refinement difference plus the tail bound.
    pub error_estimate: f64,
    /// ∫ Σ_j |h_kj| dt for each of the 9 outputs (x1, x2, x3 per axis).
    pub row_norms: [f64; 9],
    /// Integration horizon, s.
    pub horizon_s: f64,
    /// Refinements used.
    pub refinements: usize,
    /// Whether the requested tolerance was met.
    pub converged: bool,
}

fn check_g(g: &Vector3<f64>) -> Result<(), DesignError> {
    for (i, &v) in g.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(DesignError::InvalidParameter {
                name: format!("g[{i}]"),
                value: v.to_string(),
                reason: "observer bandwidths must be positive and finite",
            });
        }
    }
    Ok(())
}

/// The augmented realisation (Ā 15×15, B̄ 15×3) of (sI − A_H)⁻¹·B·(I − G(s)).
fn augmented(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: &Vector3<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(15, 15);
    let mut bb = DMatrix::zeros(15, 3);
    for i in 0..9 {
        for j in 0..9 {
            a[(i, j)] = a_h[(i, j)];
        }
        for j in 0..3 {
            bb[(i, j)] = b[(i, j)];
        }
    }
    for axis in 0..3 {
        let z1 = 9 + 2 * axis;
        let z2 = z1 + 1;
        a[(z1, z1)] = -g[axis];
        a[(z1, z2)] = 1.0;
        a[(z2, z2)] = -g[axis];
        bb[(z2, axis)] = g[axis] * g[axis];
        // x gets B·(Δ − z1): the −B·C_z block.
        for i in 0..9 {
            a[(i, z1)] = -b[(i, axis)];
        }
    }
    (a, bb)
}

/// Integrates Σ_j |h_kj| over the grid: `segments` segments of `n` steps, the
/// first of length `tau0`, each next one doubling. Returns the row integrals
/// and ‖h(T)‖ rows at the end.
fn integrate_abs(
    a: &DMatrix<f64>,
    bb: &DMatrix<f64>,
    tau0: f64,
    n: usize,
    segments: usize,
) -> ([f64; 9], [f64; 9]) {
    let mut xi = bb.clone(); // e^{Ā t}·B̄ at t = 0
    let row_abs = |m: &DMatrix<f64>| {
        let mut r = [0.0; 9];
        for (k, rk) in r.iter_mut().enumerate() {
            *rk = (0..3).map(|j| m[(k, j)].abs()).sum();
        }
        r
    };
    let mut acc = [0.0; 9];
    let mut prev = row_abs(&xi);
    let mut tau = tau0;
    for _ in 0..segments {
        let phi = (a * tau).exp();
        for _ in 0..n {
            xi = &phi * &xi;
            let cur = row_abs(&xi);
            for k in 0..9 {
                acc[k] += 0.5 * tau * (prev[k] + cur[k]);
            }
            prev = cur;
        }
        tau *= 2.0;
    }
    (acc, prev)
}

/// δ_G of Theorem 9 for the closed loop A_H (9×9), B (9×3) of eqs. 16, 25 and
/// observer bandwidths g (eq. 29).
pub fn delta_g(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: &Vector3<f64>,
    settings: &L1Settings,
) -> Result<DeltaG, DesignError> {
    settings.validate()?;
    check_g(g)?;
    if a_h.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return Err(DesignError::InvalidParameter {
            name: "A_H, B".into(),
            value: "non-finite entry".into(),
            reason: "the closed loop must be finite",
        });
    }
    let (a, bb) = augmented(a_h, b, g);
    let eig = a.complex_eigenvalues();
    let mut slowest = f64::INFINITY;
    let mut fastest: f64 = 0.0;
    let mut worst = Complex::new(f64::NEG_INFINITY, 0.0);
    for l in eig.iter() {
        if l.re > worst.re {
            worst = *l;
        }
        slowest = slowest.min(-l.re);
        fastest = fastest.max(l.norm());
    }
    if worst.re >= 0.0 || worst.re.is_nan() {
        return Err(DesignError::NotHurwitz {
            name: "A_H (with the observer filter)",
            eigenvalue: worst,
        });
    }
    let horizon = settings.horizon_time_constants / slowest;
    // First step resolves the fastest dynamics; segments double until the horizon.
    let n0 = settings.steps_per_segment;
    let tau0 = 0.5 / fastest / (n0 as f64 / 16.0).max(1.0);
    // Sum over segments of n·tau0·2^i = n·tau0·(2^S − 1) ≥ horizon.
    let segments = ((horizon / (n0 as f64 * tau0) + 1.0).log2().ceil() as usize).max(1);
    let mut refine = 0;
    let mut n = n0;
    let mut tau = tau0;
    let (mut rows, mut tail_rows) = integrate_abs(&a, &bb, tau, n, segments);
    let mut diff = f64::INFINITY;
    let mut converged = false;
    while refine < settings.max_refinements {
        refine += 1;
        n *= 2;
        tau *= 0.5;
        let (r2, t2) = integrate_abs(&a, &bb, tau, n, segments);
        let v1 = rows.iter().cloned().fold(0.0, f64::max);
        let v2 = r2.iter().cloned().fold(0.0, f64::max);
        // Trapezoid error is O(τ²) where |h| is smooth (v2's error ≈ |v2 − v1|/3),
        // but |h| has kinks where h changes sign; keep the whole difference
        // as the (conservative) estimate.
        diff = (v2 - v1).abs();
        rows = r2;
        tail_rows = t2;
        if diff <= settings.rel_tol * v2 {
            converged = true;
            break;
        }
    }
    let value = rows.iter().cloned().fold(0.0, f64::max);
    let tail = tail_rows.iter().cloned().fold(0.0, f64::max) / slowest;
    // The total time covered by the grid, for the record.
    let covered = n as f64 * tau * ((1u64 << segments.min(62)) as f64 - 1.0);
    Ok(DeltaG {
        value,
        error_estimate: diff + tail,
        row_norms: rows,
        horizon_s: covered,
        refinements: refine,
        converged: converged && tail <= settings.rel_tol * value.max(f64::MIN_POSITIVE),
    })
}

/// δ_G for bandwidths c·g0 over the scale factors `scales` (Remark 10's knob):
/// it falls as c grows (Theorem 9).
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
                value: c.to_string(),
                reason: "bandwidth scale factors must be positive and finite",
            });
        }
        out.push((c, delta_g(a_h, b, &(g0 * c), settings)?));
    }
    Ok(out)
}

/// `n` frequencies spaced logarithmically from `lo` to `hi` rad/s.
pub fn log_grid(lo_rad_s: f64, hi_rad_s: f64, n: usize) -> Result<Vec<f64>, DesignError> {
    if !(lo_rad_s.is_finite() && lo_rad_s > 0.0 && hi_rad_s.is_finite() && hi_rad_s > lo_rad_s) {
        return Err(DesignError::InvalidParameter {
            name: "frequency range".into(),
            value: format!("[{lo_rad_s}, {hi_rad_s}]"),
            reason: "needs 0 < lo < hi, both finite",
        });
    }
    if n < 2 {
        return Err(DesignError::InvalidParameter {
            name: "n".into(),
            value: n.to_string(),
            reason: "a grid needs at least two points",
        });
    }
    let (a, b) = (lo_rad_s.ln(), hi_rad_s.ln());
    Ok((0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect())
}

/// The disturbance-to-attitude-error map Δ → x1 at one frequency (3×3):
/// C₁·(jωI − A_H)⁻¹·B·(I − G(jω)) with the observer, C₁·(jωI − A_H)⁻¹·B
/// without (`g = None`).
pub fn disturbance_to_error(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: Option<&Vector3<f64>>,
    omega_rad_s: f64,
) -> Result<Matrix3<Complex<f64>>, DesignError> {
    if let Some(g) = g {
        check_g(g)?;
    }
    let n = 9;
    let mut m = DMatrix::<Complex<f64>>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = Complex::new(-a_h[(i, j)], 0.0);
        }
        m[(i, i)] += Complex::new(0.0, omega_rad_s);
    }
    let mut rhs = DMatrix::<Complex<f64>>::zeros(n, 3);
    for i in 0..n {
        for j in 0..3 {
            let f = match g {
                Some(g) => Complex::new(1.0, 0.0) - observer_filter_response(g[j], omega_rad_s),
                None => Complex::new(1.0, 0.0),
            };
            rhs[(i, j)] = Complex::new(b[(i, j)], 0.0) * f;
        }
    }
    let x = m.lu().solve(&rhs).ok_or(DesignError::InvalidParameter {
        name: "omega".into(),
        value: omega_rad_s.to_string(),
        reason: "jω is an eigenvalue of A_H",
    })?;
    Ok(Matrix3::from_fn(|i, j| x[(i, j)]))
}

/// Magnitude and phase of one transfer value: (|H|, arg H in deg).
pub fn magnitude_phase_deg(h: Complex<f64>) -> (f64, f64) {
    (h.norm(), h.arg().to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_matches_eq29() {
        for (g, w) in [(1.0, 1.2), (5.0, 0.5), (2.0, 10.0)] {
            let h = observer_filter_response(g, w);
            let (mag, ph) = magnitude_phase_deg(h);
            assert!((mag - g * g / (w * w + g * g)).abs() < 1e-14);
            assert!((ph + 2.0 * (w / g).atan().to_degrees()).abs() < 1e-10);
        }
    }

    #[test]
    fn log_grid_spans_and_rejects() {
        let grid = log_grid(0.01, 100.0, 5).unwrap();
        assert!((grid[0] - 0.01).abs() < 1e-15 && (grid[4] - 100.0).abs() < 1e-10);
        assert!((grid[2] - 1.0).abs() < 1e-12);
        assert!(log_grid(1.0, 0.5, 4).is_err());
        assert!(log_grid(1.0, 2.0, 1).is_err());
    }
}
