//! Structural checks of the CARE (eq. 21) before it is solved: stabilisability of (A, B)
//! and detectability of (Q, A), by the Popov–Belevitch–Hautus (PBH) rank tests.
//!
//! Every eigenvalue λ of A with Re λ ≥ 0 must be controllable, rank [A − λI, B] = n, and
//! observable through the cost, rank [A − λI; Q^½] = n. The tests run on the balanced data
//! with B and Q^½ normalised to the Frobenius norm of A, so that the relative margin
//! σ_min/‖A‖_F depends on the structure, not on the scale of B, R or Q: stabilisability is
//! a property of (A, B) alone, and R (which only weights the inputs) cannot make it fail.

use nalgebra::{Complex, DMatrix};

use crate::error::DesignError;
use crate::linalg;

/// Smallest singular value of a complex matrix (NaN if the SVD fails).
pub(crate) fn sigma_min_complex(m: DMatrix<Complex<f64>>) -> f64 {
    match linalg::svd(m, false, false) {
        Some(s) => s.singular_values.min(),
        None => f64::NAN,
    }
}

/// The PBH SVD could not be computed (a failure of the method, not a finding).
fn svd_failure(l: Complex<f64>) -> DesignError {
    DesignError::NoConvergence {
        stage: "the SVD of the PBH test",
        iterations: linalg::MAX_ITERATIONS,
        detail: format!(
            "no singular values for the eigenvalue {} of A",
            crate::error::fmt_complex(l)
        ),
    }
}

/// Exponents beyond which a matrix is scaled by a power of two before its norm, SVD or
/// eigenvalues are taken (squares of such entries leave the range of double precision).
const EXTREME_LOG2: i32 = 100;

/// −⌊log₂ max|m|⌋ when the largest entry of `m` lies beyond 2^±[`EXTREME_LOG2`], else 0:
/// the power of two that brings it near 1.
fn unit_exponent(m: &DMatrix<f64>) -> i32 {
    match crate::range::log2_max(m) {
        Some(l) if l.abs() > EXTREME_LOG2 => -l,
        _ => 0,
    }
}

/// One coordinate system for the tests: A scaled by 2^`exponent`, B and Q^½ normalised to
/// ‖A‖_F.
struct View {
    a: DMatrix<f64>,
    exponent: i32,
    alpha: f64,
    b_hat: DMatrix<f64>,
    c_hat: DMatrix<f64>,
}

fn view(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<View, DesignError> {
    let n = a.nrows();
    let exponent = unit_exponent(a);
    let a = crate::range::scale_pow2(a, exponent);
    let alpha = if a.norm() > 0.0 { a.norm() } else { 1.0 };
    let b = crate::range::scale_pow2(b, unit_exponent(b));
    let bnorm = b.norm();
    let b_hat = if bnorm > 0.0 { b * (alpha / bnorm) } else { b };
    // Q^½ as C = Λ^½·Uᵀ (of Q scaled by a power of two: the normalisation undoes it).
    let q = crate::range::scale_pow2(q, unit_exponent(q));
    let eig = linalg::symmetric_eigen(q).ok_or_else(|| DesignError::NoConvergence {
        stage: "the symmetric eigen-decomposition of Q",
        iterations: linalg::MAX_ITERATIONS,
        detail: "nalgebra's symmetric QR did not converge".into(),
    })?;
    let mut c = eig.eigenvectors.transpose();
    for i in 0..n {
        let l = eig.eigenvalues[i].max(0.0).sqrt();
        for j in 0..n {
            c[(i, j)] *= l;
        }
    }
    let cnorm = c.norm();
    if cnorm > 0.0 {
        c *= alpha / cnorm;
    }
    Ok(View {
        a,
        exponent,
        alpha,
        b_hat,
        c_hat: c,
    })
}

/// σ_min([A − λI, B̂])/‖A‖ (`controllable`) or σ_min([A − λI; Ĉ])/‖A‖ in the view, for the
/// eigenvalue λ of the view's A.
fn margin(v: &View, l: Complex<f64>, controllable: bool) -> f64 {
    let n = v.a.nrows();
    let to_c = |x: f64| Complex::new(x, 0.0);
    let shifted = |i: usize, j: usize| to_c(v.a[(i, j)]) - if i == j { l } else { to_c(0.0) };
    let pbh = if controllable {
        let m = v.b_hat.ncols();
        DMatrix::from_fn(n, n + m, |i, j| {
            if j < n {
                shifted(i, j)
            } else {
                to_c(v.b_hat[(i, j - n)])
            }
        })
    } else {
        DMatrix::from_fn(2 * n, n, |i, j| {
            if i < n {
                shifted(i, j)
            } else {
                to_c(v.c_hat[(i - n, j)])
            }
        })
    };
    sigma_min_complex(pbh) / v.alpha
}

/// (A, B, Q) in one coordinate system, and the binary exponent of its time scale.
pub(crate) type Coordinates<'a> = (&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>, i32);

/// PBH stabilisability and detectability tests. `views` are the same problem (A, B, Q) in
/// different diagonal coordinates, each with the binary exponent of its time scale (its A
/// is similar to the original A divided by 2^that): the balanced data first, then others.
/// Each eigenvalue is tested in the first view; only if it fails there is it retested in the
/// others, and it fails if it fails in all (an uncontrollable mode is uncontrollable in every
/// coordinate system, a numerically small margin need not be). Eigenvalues are reported in
/// the original time scale. Returns the margins (∞ when no eigenvalue needed testing).
pub(crate) fn structural_checks(
    views: &[Coordinates<'_>],
    tol: f64,
) -> Result<(f64, f64), DesignError> {
    let times: Vec<i32> = views.iter().map(|v| v.3).collect();
    let views: Vec<View> = views
        .iter()
        .map(|(a, b, q, _)| view(a, b, q))
        .collect::<Result<_, _>>()?;
    let Some(first) = views.first() else {
        return Ok((f64::INFINITY, f64::INFINITY));
    };
    let ev = linalg::eigenvalues(&first.a, "the eigenvalues of A (PBH test)")?;
    let candidates: Vec<Complex<f64>> = ev
        .into_iter()
        .filter(|l| l.re >= -tol * first.alpha && l.im >= 0.0)
        .collect();
    // The eigenvalue in another view, and in the caller's original units.
    let shift = |l: Complex<f64>, e: i32| {
        Complex::new(crate::range::ldexp(l.re, e), crate::range::ldexp(l.im, e))
    };
    let in_view = |k: usize, l: Complex<f64>| {
        shift(l, views[k].exponent - first.exponent + times[0] - times[k])
    };
    let original = |l: Complex<f64>| shift(l, times[0] - first.exponent);
    let mut margins = [f64::INFINITY; 2];
    for (k, controllable) in [true, false].into_iter().enumerate() {
        for &l in &candidates {
            let mut s = margin(first, l, controllable);
            for (k, v) in views.iter().enumerate().skip(1) {
                if s > tol {
                    break;
                }
                let other = margin(v, in_view(k, l), controllable);
                if other.is_nan() || s.is_nan() {
                    s = if s.is_nan() { other } else { s };
                } else {
                    s = s.max(other);
                }
            }
            if s.is_nan() {
                return Err(svd_failure(original(l)));
            }
            margins[k] = margins[k].min(s);
            if s <= tol {
                let eigenvalue = original(l);
                return Err(if controllable {
                    DesignError::NotStabilisable {
                        eigenvalue,
                        margin: s,
                        tolerance: tol,
                    }
                } else {
                    DesignError::NotDetectable {
                        eigenvalue,
                        margin: s,
                        tolerance: tol,
                    }
                });
            }
        }
    }
    Ok((margins[0], margins[1]))
}
