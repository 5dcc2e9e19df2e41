//! Input checks shared by the solvers: shapes, finiteness, symmetry and definiteness.
//!
//! Definiteness is decided on the diagonally scaled matrix M̂ = Δ^{-½}·M·Δ^{-½}
//! (Δ = diag(M)), which has a unit diagonal: this makes the test independent of how the
//! states or inputs are scaled (the CARE of eq. 21 is routinely posed with weights spanning
//! many decades, e.g. Table 2's Q = diag(700, …, 0.002, 15)).

use nalgebra::DMatrix;

use crate::error::DesignError;

/// Fails with [`DesignError::EmptyMatrix`] if `m` has no rows or no columns.
pub(crate) fn non_empty(name: &'static str, m: &DMatrix<f64>) -> Result<(), DesignError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Err(DesignError::EmptyMatrix {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(())
}

/// Fails with [`DesignError::NotSquare`] if `m` is not square.
pub(crate) fn square(name: &'static str, m: &DMatrix<f64>) -> Result<(), DesignError> {
    non_empty(name, m)?;
    if m.nrows() != m.ncols() {
        return Err(DesignError::NotSquare {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(())
}

/// Fails with [`DesignError::DimensionMismatch`] unless `m` is `rows`×`cols`.
pub(crate) fn shape(
    name: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
    reason: &'static str,
) -> Result<(), DesignError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(DesignError::DimensionMismatch {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
            reason,
        });
    }
    Ok(())
}

/// Fails with [`DesignError::NonFinite`] at the first NaN or infinite entry.
pub(crate) fn finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), DesignError> {
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            let v = m[(r, c)];
            if !v.is_finite() {
                return Err(DesignError::NonFinite {
                    name,
                    row: r,
                    col: c,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Fails with [`DesignError::NotSymmetric`] if some |m_ij − m_ji| exceeds
/// `tol`·max(|m_ij|, |m_ji|, √|m_ii·m_jj|).
pub(crate) fn symmetric(name: &'static str, m: &DMatrix<f64>, tol: f64) -> Result<(), DesignError> {
    let n = m.nrows();
    let mut worst: Option<(f64, usize, usize)> = None;
    for j in 0..n {
        for i in (j + 1)..n {
            let (a, b) = (m[(i, j)], m[(j, i)]);
            let scale = a
                .abs()
                .max(b.abs())
                .max((m[(i, i)] * m[(j, j)]).abs().sqrt());
            let diff = (a - b).abs();
            if diff > tol * scale {
                let rel = if scale > 0.0 {
                    diff / scale
                } else {
                    f64::INFINITY
                };
                if worst.is_none_or(|(w, _, _)| rel > w) {
                    worst = Some((rel, i, j));
                }
            }
        }
    }
    match worst {
        Some((_, i, j)) => Err(DesignError::NotSymmetric {
            name,
            row: i,
            col: j,
            value: m[(i, j)],
            mirrored: m[(j, i)],
        }),
        None => Ok(()),
    }
}

/// (M + Mᵀ)/2, as M/2 + Mᵀ/2 (the same rounding, and no overflow near the top of the range).
pub(crate) fn symmetrised(m: &DMatrix<f64>) -> DMatrix<f64> {
    m * 0.5 + m.transpose() * 0.5
}

/// Smallest and largest eigenvalue of the symmetric matrix `m` (for messages), computed on
/// `m` scaled by a power of two to a largest entry near 1 (so that entries near the ends of
/// the floating-point range do not overflow) and scaled back; NaN if `m` is not finite or
/// the eigen solver fails.
pub(crate) fn eigen_range(m: &DMatrix<f64>) -> (f64, f64) {
    let big = m.amax();
    let scale = if big.is_finite() && big > 0.0 {
        crate::balance::nearest_power_of_two(big)
    } else {
        1.0
    };
    match crate::linalg::symmetric_eigen(m / scale) {
        Some(e) => (e.eigenvalues.min() * scale, e.eigenvalues.max() * scale),
        None => (f64::NAN, f64::NAN),
    }
}

/// Smallest eigenvalue of the unit-diagonal scaling of `m`; −∞ if a diagonal entry is
/// negative or a zero diagonal entry has a nonzero row; NaN if the eigen solver fails.
fn scaled_min_eigenvalue(m: &DMatrix<f64>, tol: f64) -> f64 {
    let n = m.nrows();
    let mut scale = vec![0.0; n];
    for (i, s) in scale.iter_mut().enumerate() {
        let d = m[(i, i)];
        if d < 0.0 {
            return f64::NEG_INFINITY;
        }
        *s = if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 };
    }
    // A zero diagonal entry forces a zero row in a PSD matrix.
    for i in 0..n {
        if m[(i, i)] == 0.0 {
            let row_max = (0..n).map(|j| m[(i, j)].abs()).fold(0.0, f64::max);
            let diag_max = (0..n).map(|j| m[(j, j)].abs()).fold(0.0, f64::max);
            if row_max > tol * diag_max {
                return f64::NEG_INFINITY;
            }
        }
    }
    let scaled = DMatrix::from_fn(n, n, |i, j| m[(i, j)] * scale[i] * scale[j]);
    match crate::linalg::symmetric_eigen(scaled) {
        Some(e) => e.eigenvalues.min(),
        None => f64::NAN,
    }
}

/// Fails with [`DesignError::NotPositiveSemidefinite`] unless the symmetric `m` is PSD up to
/// `tol` (on the unit-diagonal scaling).
pub(crate) fn positive_semidefinite(
    name: &'static str,
    m: &DMatrix<f64>,
    tol: f64,
) -> Result<(), DesignError> {
    let min = scaled_min_eigenvalue(m, tol);
    // NaN (eigen solver failure) is treated as failure too.
    if min >= -tol {
        return Ok(());
    }
    let (lo, hi) = eigen_range(m);
    Err(DesignError::NotPositiveSemidefinite {
        name,
        min_eigenvalue: lo,
        max_eigenvalue: hi,
    })
}

/// Fails with [`DesignError::NotPositiveDefinite`] unless the symmetric `m` is positive
/// definite with a margin of `tol` (on the unit-diagonal scaling) and has a Cholesky factor.
pub(crate) fn positive_definite(
    name: &'static str,
    m: &DMatrix<f64>,
    tol: f64,
) -> Result<(), DesignError> {
    let ok = (0..m.nrows()).all(|i| m[(i, i)] > 0.0)
        && scaled_min_eigenvalue(m, tol) > tol
        && m.clone().cholesky().is_some();
    if ok {
        return Ok(());
    }
    let (lo, hi) = eigen_range(m);
    Err(DesignError::NotPositiveDefinite {
        name,
        min_eigenvalue: lo,
        max_eigenvalue: hi,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_psd_accepts_badly_scaled_diagonal() {
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1e-12, 0.0, 1e12]));
        assert!(positive_semidefinite("Q", &q, 1e-12).is_ok());
    }

    #[test]
    fn zero_diagonal_with_offdiagonal_is_not_psd() {
        let q = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 1.0]);
        assert!(matches!(
            positive_semidefinite("Q", &q, 1e-12),
            Err(DesignError::NotPositiveSemidefinite { .. })
        ));
    }

    #[test]
    fn symmetric_tolerates_rounding() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.5 + 1e-14, 1.0]);
        assert!(symmetric("Q", &m, 1e-10).is_ok());
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.6, 1.0]);
        assert!(symmetric("Q", &m, 1e-10).is_err());
    }
}
