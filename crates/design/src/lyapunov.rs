//! Continuous Lyapunov equation AᵀX + XA = C by the Bartels–Stewart method.
//!
//! This is the linear solve inside each Newton–Kleinman step for eq. 21
//! ((A − GSₖ)ᵀNₖ + Nₖ(A − GSₖ) = −ℛ(Sₖ)), and gives the Lyapunov certificate
//! AᵀP + PA = −I behind the tail bound of the L1 norm δ_G (Theorem 9, eq. 35).
//!
//! With the real Schur form A = U·T·Uᵀ (nalgebra), the equation becomes
//! TᵀY + YT = C̃ with Y = UᵀXU, C̃ = UᵀCU. Because Tᵀ is lower and T upper block triangular,
//! the blocks Y_pq (1×1, 1×2, 2×1 or 2×2) follow in order p, q = 1, 2, … from
//!
//! T_ppᵀ·Y_pq + Y_pq·T_qq = C̃_pq − Σ_{k<p} T_kpᵀ·Y_kq − Σ_{k<q} Y_pk·T_kq,
//!
//! each a linear system of order ≤ 4 (Kronecker form), solved by LU with full pivoting.
//! (R. H. Bartels, G. W. Stewart, "Solution of the matrix equation AX + XB = C",
//! Comm. ACM 15(9), 1972.) The equation is uniquely solvable iff no two eigenvalues of A sum
//! to zero; otherwise [`DesignError::SingularLyapunov`].

use nalgebra::{DMatrix, FullPivLU};

use crate::error::DesignError;
use crate::linalg;
use crate::validate;

/// Solves AᵀX + XA = C for X (n×n).
///
/// `a` and `c` must be n×n and finite. For a symmetric `c` the result is symmetrised.
///
/// ```
/// use nalgebra::DMatrix;
/// use hexadob_design::lyapunov::solve_lyapunov;
/// // A = −1 (scalar): −2x = c.
/// let x = solve_lyapunov(&DMatrix::from_element(1, 1, -1.0), &DMatrix::from_element(1, 1, -4.0))?;
/// assert!((x[(0, 0)] - 2.0).abs() < 1e-15);
/// # Ok::<(), hexadob_design::DesignError>(())
/// ```
pub fn solve_lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError> {
    validate::square("A", a)?;
    let n = a.nrows();
    validate::shape("C", c, n, n, "the same size as A")?;
    validate::finite("A", a)?;
    validate::finite("C", c)?;
    let (u, t) = linalg::real_schur(a, "the real Schur form for the Lyapunov equation")?;
    let ct = u.transpose() * c * &u;
    let y = solve_quasi_triangular(&t, &ct)?;
    let mut x = &u * y * u.transpose();
    if (c - c.transpose()).amax() == 0.0 {
        x = validate::symmetrised(&x);
    }
    Ok(x)
}

/// Solves TᵀY + YT = C for upper quasi-triangular T (real Schur form).
pub(crate) fn solve_quasi_triangular(
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, DesignError> {
    let n = t.nrows();
    let blocks = linalg::schur_blocks(t);
    let scale = t.amax().max(f64::MIN_POSITIVE);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for &(p0, pn) in &blocks {
        for &(q0, qn) in &blocks {
            // Right-hand side.
            let mut rhs = [[0.0f64; 2]; 2];
            for (i, row) in rhs.iter_mut().enumerate().take(pn) {
                for (j, v) in row.iter_mut().enumerate().take(qn) {
                    let (r, s) = (p0 + i, q0 + j);
                    let mut acc = c[(r, s)];
                    // − Σ_{k<p} (T_kp)ᵀ Y_kq : rows k < p0 of column r of T.
                    for k in 0..p0 {
                        acc -= t[(k, r)] * y[(k, s)];
                    }
                    // − Σ_{k<q} Y_pk T_kq : columns k < q0.
                    for k in 0..q0 {
                        acc -= y[(r, k)] * t[(k, s)];
                    }
                    *v = acc;
                }
            }
            // Kronecker system for the block: (T_ppᵀ ⊗ ...) in row-major vec of Y_pq.
            let dim = pn * qn;
            let mut m = DMatrix::<f64>::zeros(dim, dim);
            let mut b = nalgebra::DVector::<f64>::zeros(dim);
            let idx = |i: usize, j: usize| i * qn + j;
            for i in 0..pn {
                for j in 0..qn {
                    let row = idx(i, j);
                    b[row] = rhs[i][j];
                    // (T_ppᵀ Y)_ij = Σ_l T_pp[l, i] Y_lj
                    for l in 0..pn {
                        m[(row, idx(l, j))] += t[(p0 + l, p0 + i)];
                    }
                    // (Y T_qq)_ij = Σ_l Y_il T_qq[l, j]
                    for l in 0..qn {
                        m[(row, idx(i, l))] += t[(q0 + l, q0 + j)];
                    }
                }
            }
            let lu = FullPivLU::new(m.clone());
            let sol = lu.solve(&b);
            let singular = match &sol {
                None => true,
                Some(_) => {
                    // Smallest pivot relative to the size of T.
                    let u = lu.u();
                    (0..dim).any(|k| u[(k, k)].abs() <= 1e3 * f64::EPSILON * scale)
                }
            };
            if singular {
                let ev = linalg::quasi_triangular_eigenvalues(t);
                return Err(DesignError::SingularLyapunov {
                    lambda_i: ev[p0],
                    lambda_j: ev[q0],
                });
            }
            if let Some(sol) = sol {
                for i in 0..pn {
                    for j in 0..qn {
                        y[(p0 + i, q0 + j)] = sol[idx(i, j)];
                    }
                }
            }
        }
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual(a: &DMatrix<f64>, x: &DMatrix<f64>, c: &DMatrix<f64>) -> f64 {
        (a.transpose() * x + x * a - c).norm() / c.norm()
    }

    #[test]
    fn solves_with_complex_and_real_blocks() {
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -1.0, 3.0, 0.5, 0.0, -3.0, -1.0, 0.2, 1.0, 0.0, 0.0, -2.0, 0.7, 0.1, 0.0, 0.0, -0.5,
            ],
        );
        let c = DMatrix::from_fn(4, 4, |i, j| {
            -((i + j) as f64) - if i == j { 3.0 } else { 0.0 }
        });
        let c = (&c + c.transpose()) * 0.5;
        let x = solve_lyapunov(&a, &c).expect("solve");
        assert!(residual(&a, &x, &c) < 1e-13);
        assert!((&x - x.transpose()).amax() == 0.0);
    }

    #[test]
    fn nonsymmetric_right_hand_side() {
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, 0.0, -3.0, 1.0, 1.0, 0.0, -2.0]);
        let c = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0]);
        let x = solve_lyapunov(&a, &c).expect("solve");
        assert!(residual(&a, &x, &c) < 1e-13);
    }

    #[test]
    fn singular_equation_is_reported() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let c = DMatrix::identity(2, 2);
        assert!(matches!(
            solve_lyapunov(&a, &c),
            Err(DesignError::SingularLyapunov { .. })
        ));
    }
}
