//! Small wrappers around nalgebra's decompositions that never panic or loop forever.
//!
//! nalgebra's Francis double-shift QR has no exceptional shifts, so it can stall on some
//! structured matrices (many equal eigenvalues, cyclic permutations). [`real_schur`] bounds
//! its iteration count and, on failure, falls back to [`crate::schur::francis_schur`]
//! (LAPACK's DLAHQR algorithm, with exceptional shifts).

use nalgebra::{Complex, DMatrix, Schur};

use crate::balance;
use crate::error::DesignError;
use crate::schur;

/// Iteration bound passed to nalgebra's symmetric eigen and SVD solvers (0 would mean no
/// bound).
pub(crate) const MAX_ITERATIONS: usize = 10_000;

/// Real Schur form A = U·T·Uᵀ (T upper quasi-triangular, 2×2 blocks only for complex pairs;
/// a zero subdiagonal entry separates blocks). Returns (U, T).
pub(crate) fn real_schur(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), DesignError> {
    let n = a.nrows();
    let max_iter = 100 * n.max(10);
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

/// Eigenvalues of a real matrix, computed on its Parlett–Reinsch balanced form.
pub(crate) fn eigenvalues(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<Vec<Complex<f64>>, DesignError> {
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
