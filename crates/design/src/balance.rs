//! Balancing (diagonal scaling) of the Riccati data and of state-space realisations.
//!
//! The CARE of eq. 21, AᵀS + SA − SGS + Q = 0 with G = B·r⁻¹·Bᵀ (eq. 23), is badly scaled in
//! the paper's units: B (eq. 16) holds V^N ≈ (2.2·10⁻⁶, 2.2·10⁻⁶, 6.1·10⁻⁹) against r = 1000,
//! and S spans 3 to 5·10¹⁶. A change of state coordinates x = D·x̃ (D diagonal) turns the
//! equation into one of the same form with
//!
//! Ã = D⁻¹AD,  G̃ = D⁻¹GD⁻¹,  Q̃ = DQD,  S̃ = DSD,
//!
//! i.e. the symplectic similarity diag(D, D⁻¹) of the Hamiltonian
//! H = [[A, −G], [−Q, −Aᵀ]]. [`symplectic_balance`] chooses D to minimise ‖H̃‖_F, one state
//! at a time (an Osborne/Parlett–Reinsch sweep adapted to the Hamiltonian structure, in the
//! spirit of P. Benner, "Symplectic balancing of Hamiltonian matrices", SIAM J. Sci. Comput.
//! 22(5), 2001). A uniform D = c·I rescales Q by c² and G by c⁻², so the same minimisation
//! also equilibrates ‖Q‖ against ‖G‖. All factors are powers of two, so scaling and
//! unscaling are exact in floating point.
//!
//! [`parlett_reinsch`] is the classical balancing D⁻¹AD of a single matrix, used for
//! eigenvalues and for realisations in the robustness analysis (section 4).

use nalgebra::{DMatrix, DVector};

/// 2^round(log2(x)) for a positive finite `x` (clamped to 2^±1000).
pub(crate) fn nearest_power_of_two(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let e = x.log2().round().clamp(-1000.0, 1000.0) as i32;
    2f64.powi(e)
}

/// Power-of-two input scaling T = diag(t_i) with t_i ≈ 1/√r_ii, so that T·R·T has a
/// diagonal in [½, 2]. `r` must have a positive diagonal.
pub fn input_scaling(r: &DMatrix<f64>) -> DVector<f64> {
    DVector::from_fn(r.nrows(), |i, _| {
        nearest_power_of_two(1.0 / r[(i, i)].sqrt())
    })
}

/// Frobenius-norm-optimal symplectic balancing of H = [[A, −G], [−Q, −Aᵀ]].
///
/// Returns the diagonal of D (powers of two) such that Ã = D⁻¹AD, G̃ = D⁻¹GD⁻¹, Q̃ = DQD
/// have a (locally) minimal ‖H̃‖_F. For state i, scaling by f multiplies column i of A and
/// row/column i of Q by f, and row i of A and row/column i of G by 1/f, so
///
/// ‖H̃‖²_F(f) = 2α f² + Q_ii² f⁴ + 2γ f⁻² + G_ii² f⁻⁴ + const,
///
/// with α = Σ_{j≠i} (A_ji² + Q_ji²), γ = Σ_{j≠i} (A_ij² + G_ij²): a convex function of
/// log f, minimised here over powers of two. For a state coupled on one side only (α = Q_ii
/// = 0, or γ = G_ii = 0) the invariant A_ii² stands in for the missing side, so that it is
/// not scaled without bound; if A_ii = 0 too, the state is left unscaled. A step is taken only if it reduces the norm by
/// at least 5 %; sweeps stop when none does (or after `max_sweeps`).
pub fn symplectic_balance(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    max_sweeps: usize,
) -> DVector<f64> {
    let n = a.nrows();
    let mut a = a.clone();
    let mut g = g.clone();
    let mut q = q.clone();
    let mut d = DVector::from_element(n, 1.0);
    for _ in 0..max_sweeps {
        let mut changed = false;
        for i in 0..n {
            let mut alpha = 0.0;
            let mut gamma = 0.0;
            for j in 0..n {
                if j != i {
                    alpha += a[(j, i)].powi(2) + q[(j, i)].powi(2);
                    gamma += a[(i, j)].powi(2) + g[(i, j)].powi(2);
                }
            }
            let qd = q[(i, i)].powi(2);
            let gd = g[(i, i)].powi(2);
            // A state coupled on one side only (e.g. Q = 0) would be scaled without bound;
            // the invariant diagonal A_ii stands in for the missing side.
            let ad = a[(i, i)].powi(2);
            if alpha == 0.0 && qd == 0.0 {
                alpha = ad;
            }
            if gamma == 0.0 && gd == 0.0 {
                gamma = ad;
            }
            if (alpha == 0.0 && qd == 0.0) || (gamma == 0.0 && gd == 0.0) {
                continue;
            }
            let cost = |f: f64| {
                let t = f * f;
                2.0 * alpha * t + qd * t * t + 2.0 * gamma / t + gd / (t * t)
            };
            let c1 = cost(1.0);
            let mut f = 1.0;
            let mut c = c1;
            // Walk over powers of two in the descending direction (the cost is convex in log f).
            for dir in [2.0, 0.5] {
                for _ in 0..64 {
                    let cn = cost(f * dir);
                    if cn.is_finite() && cn < c {
                        f *= dir;
                        c = cn;
                    } else {
                        break;
                    }
                }
                if f != 1.0 {
                    break;
                }
            }
            if f != 1.0 && c < 0.95 * c1 && (d[i] * f).abs().log2().abs() < 1000.0 {
                changed = true;
                d[i] *= f;
                let inv = 1.0 / f;
                for j in 0..n {
                    a[(j, i)] *= f;
                    a[(i, j)] *= inv;
                    q[(j, i)] *= f;
                    q[(i, j)] *= f;
                    g[(j, i)] *= inv;
                    g[(i, j)] *= inv;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// Parlett–Reinsch balancing: the diagonal of D (powers of two) such that D⁻¹AD has rows and
/// columns of comparable 2-norm (off-diagonal parts), which makes eigenvalues and matrix
/// exponentials better conditioned. At most `max_sweeps` sweeps.
pub fn parlett_reinsch(a: &DMatrix<f64>, max_sweeps: usize) -> DVector<f64> {
    let n = a.nrows();
    let mut a = a.clone();
    let mut d = DVector::from_element(n, 1.0);
    for _ in 0..max_sweeps {
        let mut changed = false;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].powi(2);
                    r += a[(i, j)].powi(2);
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            // Minimise c f² + r f⁻² over powers of two: f² ≈ √(r/c).
            let f = nearest_power_of_two((r / c).sqrt().sqrt());
            if f != 1.0
                && c * f * f + r / (f * f) < 0.95 * (c + r)
                && (d[i] * f).abs().log2().abs() < 1000.0
            {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    a[(j, i)] *= f;
                    a[(i, j)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// D⁻¹·A·D for a diagonal D given by `d`.
pub fn similarity(a: &DMatrix<f64>, d: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * d[j] / d[i])
}

/// D_l·M·D_r for diagonal D_l, D_r given by their diagonals.
pub(crate) fn scale_rows_cols(
    m: &DMatrix<f64>,
    left: &DVector<f64>,
    right: &DVector<f64>,
) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| left[i] * m[(i, j)] * right[j])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hamiltonian_norm(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
        (2.0 * a.norm_squared() + g.norm_squared() + q.norm_squared()).sqrt()
    }

    #[test]
    fn symplectic_balance_reduces_norm_and_uses_powers_of_two() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let g = DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, 3.7e-20, 0.0]));
        let q = DMatrix::from_diagonal(&DVector::from_vec(vec![700.0, 1.0, 15.0]));
        let d = symplectic_balance(&a, &g, &q, 100);
        let inv = d.map(|x| 1.0 / x);
        let at = similarity(&a, &d);
        let gt = scale_rows_cols(&g, &inv, &inv);
        let qt = scale_rows_cols(&q, &d, &d);
        assert!(hamiltonian_norm(&at, &gt, &qt) < 1e-3 * hamiltonian_norm(&a, &g, &q));
        for x in d.iter() {
            assert_eq!(x.log2().fract(), 0.0);
        }
    }

    #[test]
    fn parlett_reinsch_balances_a_graded_matrix() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1e8, 1e-8, 2.0]);
        let d = parlett_reinsch(&a, 50);
        let b = similarity(&a, &d);
        assert!(b[(0, 1)].abs() < 4.0 && b[(1, 0)].abs() < 4.0);
        assert_eq!(b[(0, 0)], 1.0);
    }

    #[test]
    fn input_scaling_makes_unit_diagonal() {
        let r = DMatrix::from_diagonal(&DVector::from_vec(vec![1000.0, 2.7e19]));
        let t = input_scaling(&r);
        for i in 0..2 {
            let v = t[i] * r[(i, i)] * t[i];
            assert!((0.5..=2.0).contains(&v), "{v}");
        }
    }
}
