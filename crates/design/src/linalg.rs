//! Wrappers around nalgebra's decompositions that never panic or loop forever.
//!
//! nalgebra's iterative decompositions run until convergence unless given an iteration
//! bound, and a few of them panic or never stop on input they cannot handle:
//!
//! - the Francis double-shift QR of `Schur` has no exceptional shifts, so it can stall on
//!   structured matrices (many equal eigenvalues, cyclic permutations): [`real_schur`] bounds
//!   its iteration count and, on failure, falls back to [`crate::schur::francis_schur`]
//!   (LAPACK's DLAHQR algorithm, with exceptional shifts);
//! - `SVD::try_new` sorts the singular values with a comparison that panics on NaN, which a
//!   NaN or an overflow in the input produces: [`svd`] refuses non-finite input, runs the
//!   unordered SVD with an iteration bound and sorts only when every value is a number;
//! - the matrix exponential squares its Padé approximant s times with s from the norm, which
//!   is 2⁶⁴ times for an infinite norm: [`expm`] refuses non-finite input and keeps the norm
//!   it hands to nalgebra below 2³⁷ by scaling and squaring itself.
//!
//! Every function here takes a finite matrix or says why not, and finishes in a number of
//! steps bounded by the dimension.

use nalgebra::{Complex, ComplexField, DMatrix, Dyn, Schur, SymmetricEigen, SVD};

use crate::balance;
use crate::error::DesignError;
use crate::schur;

/// Iteration bound passed to nalgebra's symmetric eigen and SVD solvers (0 would mean no
/// bound).
pub(crate) const MAX_ITERATIONS: usize = 10_000;

/// Whether every entry of `m` is finite.
pub(crate) fn all_finite<T: ComplexField<RealField = f64>>(m: &DMatrix<T>) -> bool {
    m.iter().all(|x| x.clone().is_finite())
}

/// The SVD of a finite matrix, with singular values sorted in descending order as
/// `SVD::try_new` gives them; `None` if an entry is not finite, the iteration bound is
/// reached, or a singular value comes out NaN.
pub(crate) fn svd<T: ComplexField<RealField = f64>>(
    m: DMatrix<T>,
    compute_u: bool,
    compute_v: bool,
) -> Option<SVD<T, Dyn, Dyn>> {
    if !all_finite(&m) {
        return None;
    }
    let mut svd = SVD::try_new_unordered(m, compute_u, compute_v, f64::EPSILON, MAX_ITERATIONS)?;
    if svd.singular_values.iter().any(|s| s.is_nan()) {
        return None;
    }
    // What `SVD::try_new` does after the same unordered decomposition.
    svd.sort_by_singular_values();
    Some(svd)
}

/// The symmetric eigen-decomposition of a finite symmetric matrix, `None` if an entry is not
/// finite or the iteration bound is reached.
pub(crate) fn symmetric_eigen(m: DMatrix<f64>) -> Option<SymmetricEigen<f64, Dyn>> {
    if !all_finite(&m) {
        return None;
    }
    SymmetricEigen::try_new(m, f64::EPSILON, MAX_ITERATIONS)
}

/// Largest 1-norm handed to nalgebra's matrix exponential: its Padé degree selection forms
/// powers of |M| up to the 27th, which stay finite below 2³⁷.
const EXPM_MAX_NORM: f64 = 137_438_953_472.0; // 2^37

/// e^M for a finite square matrix.
///
/// nalgebra's Padé approximation with scaling and squaring, after an extra exact scaling
/// M/2^j (j ≥ 0 the least with ‖M/2^j‖₁ ≤ 2³⁷) undone by j squarings; j = 0, i.e. nalgebra's
/// result unchanged, for every matrix of smaller norm. Fails if M or the result is not
/// finite.
pub(crate) fn expm(m: &DMatrix<f64>, what: &'static str) -> Result<DMatrix<f64>, DesignError> {
    if !all_finite(m) {
        return Err(DesignError::OutOfRange {
            what: format!("{what}: the matrix to exponentiate is not finite"),
        });
    }
    let norm = m.column_iter().map(|c| c.abs().sum()).fold(0.0, f64::max);
    let mut squarings = 0i32;
    let mut scaled_norm = norm;
    while scaled_norm > EXPM_MAX_NORM && squarings < 1100 {
        scaled_norm *= 0.5;
        squarings += 1;
    }
    let mut e = if squarings == 0 {
        m.exp()
    } else {
        (m * 2f64.powi(-squarings)).exp()
    };
    for _ in 0..squarings {
        e = &e * &e;
    }
    if !all_finite(&e) {
        return Err(DesignError::OutOfRange {
            what: format!(
                "{what}: e^M overflows (‖M‖₁ = {})",
                crate::error::fmt_num(norm)
            ),
        });
    }
    Ok(e)
}

/// Real Schur form A = U·T·Uᵀ (T upper quasi-triangular, 2×2 blocks only for complex pairs;
/// a zero subdiagonal entry separates blocks). Returns (U, T).
pub(crate) fn real_schur(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), DesignError> {
    let n = a.nrows();
    let max_iter = 100 * n.max(10);
    if !all_finite(a) {
        return Err(DesignError::OutOfRange {
            what: format!("{what}: the {n}×{n} matrix has a non-finite entry"),
        });
    }
    if let Some(s) = Schur::try_new(a.clone(), f64::EPSILON, max_iter) {
        return Ok(s.unpack());
    }
    if let Some(ut) = schur::francis_schur(a) {
        return Ok(ut);
    }
    Err(DesignError::NoConvergence {
        stage: what,
        iterations: max_iter,
        detail: format!("the real Schur (QR) iteration on a {n}×{n} matrix did not converge"),
    })
}

/// Eigenvalues of a real square matrix, computed on its Parlett–Reinsch balanced form by the
/// bounded real Schur decomposition of [`real_schur`]: in at most 30·max(10, n) QR sweeps per
/// eigenvalue, never forever (unlike nalgebra's `complex_eigenvalues`). `what` names the
/// matrix in the error (a non-finite entry, or no convergence).
pub fn eigenvalues(a: &DMatrix<f64>, what: &'static str) -> Result<Vec<Complex<f64>>, DesignError> {
    let d = balance::parlett_reinsch(a, 100);
    let b = balance::similarity(a, &d);
    let (_, t) = real_schur(&b, what)?;
    Ok(quasi_triangular_eigenvalues(&t))
}

/// Eigenvalues of an upper quasi-triangular matrix (real Schur form).
pub(crate) fn quasi_triangular_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_tr = 0.5 * (a + d);
            let half_diff = 0.5 * (a - d);
            let disc = half_diff * half_diff + b * c;
            if disc < 0.0 {
                let im = (-disc).sqrt();
                out.push(Complex::new(half_tr, im));
                out.push(Complex::new(half_tr, -im));
            } else {
                let r = disc.sqrt();
                out.push(Complex::new(half_tr + r, 0.0));
                out.push(Complex::new(half_tr - r, 0.0));
            }
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

/// Sizes (1 or 2) of the diagonal blocks of a real Schur form.
pub(crate) fn schur_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Sorts eigenvalues by magnitude, then by imaginary part (conjugate pairs adjacent,
/// positive imaginary part first).
pub(crate) fn sort_eigenvalues(v: &mut [Complex<f64>]) {
    v.sort_by(|x, y| {
        x.norm()
            .partial_cmp(&y.norm())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(y.im.partial_cmp(&x.im).unwrap_or(std::cmp::Ordering::Equal))
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svd_of_non_finite_or_overflowing_input_is_none_not_a_panic() {
        let nan = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        assert!(svd(nan, false, false).is_none());
        // Finite, but the squares overflow inside the bidiagonalisation.
        let big = DMatrix::<f64>::from_element(3, 3, 1e300);
        if let Some(s) = svd(big, false, false) {
            assert!(s.singular_values.iter().all(|x| !x.is_nan()));
        }
        let ok = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, -4.0]);
        let s = svd(ok, false, false).expect("svd");
        assert_eq!(s.singular_values.as_slice(), &[4.0, 3.0]);
    }

    #[test]
    fn expm_refuses_what_would_square_for_ever() {
        let inf = DMatrix::from_row_slice(2, 2, &[f64::INFINITY, 0.0, 0.0, 1.0]);
        assert!(matches!(
            expm(&inf, "t"),
            Err(DesignError::OutOfRange { .. })
        ));
        // A norm of 1e200 is scaled by 2^-j first (nalgebra's |M|^27 would overflow), then
        // squared j ≈ 630 times: finite, in bounded time (the slow mode's accuracy is lost
        // to the squarings, as in any scaling and squaring of so stiff a matrix).
        let stable = DMatrix::from_row_slice(2, 2, &[-1e200, 0.0, 0.0, -1.0]);
        let e = expm(&stable, "t").expect("finite");
        assert_eq!(e[(0, 0)], 0.0);
        assert!((0.0..=1.0).contains(&e[(1, 1)]));
        // Below the bound: nalgebra's own result, bit for bit.
        let m = DMatrix::from_row_slice(2, 2, &[0.1, 2.0, -0.3, -1.0]);
        assert_eq!(expm(&m, "t").expect("finite"), m.exp());
    }

    #[test]
    fn eigenvalues_of_a_non_finite_matrix_are_an_error() {
        let m = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert!(eigenvalues(&m, "t").is_err());
    }

    #[test]
    fn schur_of_a_cyclic_permutation_converges() {
        let n = 5;
        let p = DMatrix::from_fn(n, n, |i, j| if (j + 1) % n == i { 1.0 } else { 0.0 });
        let (u, t) = real_schur(&p, "test").expect("schur");
        let back = &u * &t * u.transpose();
        assert!((back - &p).norm() < 1e-12);
        let ev = quasi_triangular_eigenvalues(&t);
        for l in ev {
            assert!((l.norm() - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn eigenvalues_of_a_rotation_block() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 2.0, -2.0, -1.0]);
        let mut ev = eigenvalues(&a, "test").expect("eig");
        sort_eigenvalues(&mut ev);
        assert!((ev[0] - Complex::new(-1.0, 2.0)).norm() < 1e-14);
        assert!((ev[1] - Complex::new(-1.0, -2.0)).norm() < 1e-14);
    }
}
