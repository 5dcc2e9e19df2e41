//! Matrix sign function of the Hamiltonian of eq. 21, and the Riccati solution it yields.
//!
//! For H = [[A, −G], [−Q, −Aᵀ]] without eigenvalues on the imaginary axis, the stabilising
//! solution S of AᵀS + SA − SGS + Q = 0 spans the stable invariant subspace:
//! H·[I; S] = [I; S]·(A − GS). With Z = sign(H) (−1 on that subspace), (Z + I)·[I; S] = 0,
//! i.e. the overdetermined, consistent system
//!
//! [Z₁₂; Z₂₂ + I]·S = −[Z₁₁ + I; Z₂₁]     (solved in the least-squares sense by SVD).
//!
//! The sign is computed by the scaled Newton iteration Z ← (Z/c + c·Z⁻¹)/2 with determinant
//! scaling c = |det Z|^{1/2n} (R. Byers, "Solving the algebraic Riccati equation with the
//! matrix sign function", Linear Algebra Appl. 85, 1987), carried out on the symmetric matrix
//! W = J·Z (J = [[0, I], [−I, 0]]), which keeps the Hamiltonian structure exactly:
//! W ← (W/c + c·J·W⁻¹·J)/2.

use nalgebra::DMatrix;

use crate::error::DesignError;

/// Result of the sign iteration.
pub(crate) struct SignResult {
    /// sign(H).
    pub(crate) sign: DMatrix<f64>,
    /// Newton steps taken.
    pub(crate) iterations: usize,
}

/// Why the sign iteration stopped without a result.
pub(crate) enum SignFailure {
    /// A Newton iterate was singular (an eigenvalue at or extremely near 0).
    Singular(usize),
    /// No convergence within the iteration limit; last relative change.
    NoConvergence(usize, f64),
}

/// J·M·J for J = [[0, I], [−I, 0]]: [[−M₂₂, M₂₁], [M₁₂, −M₁₁]].
fn j_m_j(m: &DMatrix<f64>, n: usize) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            out[(i, j)] = -m[(n + i, n + j)];
            out[(i, n + j)] = m[(n + i, j)];
            out[(n + i, j)] = m[(i, n + j)];
            out[(n + i, n + j)] = -m[(i, j)];
        }
    }
    out
}

fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// sign(H) for the 2n×2n Hamiltonian `h`.
pub(crate) fn hamiltonian_sign(
    h: &DMatrix<f64>,
    max_iterations: usize,
    tolerance: f64,
) -> Result<SignResult, SignFailure> {
    let n2 = h.nrows();
    let n = n2 / 2;
    // W = J·H = [[H₂₁, H₂₂], [−H₁₁, −H₁₂]] (symmetric for a Hamiltonian H).
    let mut w = DMatrix::zeros(n2, n2);
    for i in 0..n {
        for j in 0..n {
            w[(i, j)] = h[(n + i, j)];
            w[(i, n + j)] = h[(n + i, n + j)];
            w[(n + i, j)] = -h[(i, j)];
            w[(n + i, n + j)] = -h[(i, n + j)];
        }
    }
    w = (&w + w.transpose()) * 0.5;
    let mut scaling = true;
    let mut prev_change = f64::INFINITY;
    let mut last_change = f64::INFINITY;
    for k in 1..=max_iterations {
        let lu = w.clone().lu();
        let Some(winv) = lu.try_inverse() else {
            return Err(SignFailure::Singular(k));
        };
        if !winv.iter().all(|x| x.is_finite()) {
            return Err(SignFailure::Singular(k));
        }
        let c = if scaling {
            let u = lu.u();
            let log_det: f64 = (0..n2).map(|i| u[(i, i)].abs().ln()).sum();
            let c = (log_det / n2 as f64).exp();
            if c.is_finite() && c > 0.0 {
                c
            } else {
                1.0
            }
        } else {
            1.0
        };
        let next = (&w / c + j_m_j(&winv, n) * c) * 0.5;
        let next = (&next + next.transpose()) * 0.5;
        let change = norm1(&(&next - &w)) / norm1(&next).max(f64::MIN_POSITIVE);
        w = next;
        if change < 1e-2 {
            scaling = false;
        }
        last_change = change;
        // Converged, or stagnated at the rounding-error level after quadratic convergence.
        if change <= tolerance || (change >= prev_change && prev_change < 1e-6) {
            // Z = J⁻¹·W = −J·W = [[−W₂₁, −W₂₂], [W₁₁, W₁₂]].
            let mut z = DMatrix::zeros(n2, n2);
            for i in 0..n {
                for j in 0..n {
                    z[(i, j)] = -w[(n + i, j)];
                    z[(i, n + j)] = -w[(n + i, n + j)];
                    z[(n + i, j)] = w[(i, j)];
                    z[(n + i, n + j)] = w[(i, n + j)];
                }
            }
            return Ok(SignResult {
                sign: z,
                iterations: k,
            });
        }
        prev_change = change;
    }
    Err(SignFailure::NoConvergence(max_iterations, last_change))
}

/// S from sign(H): least-squares solution of [Z₁₂; Z₂₂ + I]·S = −[Z₁₁ + I; Z₂₁].
/// Also returns σ_min/σ_max of the system matrix: a small value means an ill-conditioned
/// basis of the stable subspace (an ill-conditioned CARE), which Newton's method then refines.
pub(crate) fn riccati_from_sign(z: &DMatrix<f64>) -> Result<(DMatrix<f64>, f64), DesignError> {
    let n = z.nrows() / 2;
    let mut m = DMatrix::zeros(2 * n, n);
    let mut rhs = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            m[(i, j)] = z[(i, n + j)];
            m[(n + i, j)] = z[(n + i, n + j)] + id;
            rhs[(i, j)] = -(z[(i, j)] + id);
            rhs[(n + i, j)] = -z[(n + i, j)];
        }
    }
    let svd = nalgebra::SVD::try_new(m, true, true, f64::EPSILON, 0).ok_or_else(|| {
        DesignError::NoConvergence {
            stage: "the SVD of the sign function's subspace",
            iterations: 0,
            detail: "nalgebra's SVD failed".into(),
        }
    })?;
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if smin.is_nan() || smin <= 0.0 || smax.is_nan() || !smax.is_finite() {
        return Err(DesignError::NoStabilisingSolution {
            reason: format!(
                "the stable invariant subspace of the Hamiltonian is not a graph over the states \
                 ([Z₁₂; Z₂₂ + I] has singular values from {smin:e} to {smax:e}); typically an \
                 unstable mode that is uncontrollable"
            ),
        });
    }
    let s = svd
        .solve(&rhs, 0.0)
        .map_err(|e| DesignError::NoStabilisingSolution {
            reason: format!("least-squares solve failed: {e}"),
        })?;
    if !s.iter().all(|x| x.is_finite()) {
        return Err(DesignError::NoStabilisingSolution {
            reason: "the solution from the sign function is not finite".into(),
        });
    }
    Ok(((&s + s.transpose()) * 0.5, smin / smax))
}
