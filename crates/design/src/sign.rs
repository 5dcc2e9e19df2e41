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

/// A candidate Riccati solution extracted from sign(H).
pub(crate) struct Candidate {
    /// The symmetrised candidate S.
    pub(crate) s: DMatrix<f64>,
    /// Which formula produced it.
    pub(crate) method: &'static str,
}

/// Least-squares solution of M·X = R by SVD (None if the SVD fails or X is not finite).
fn least_squares(m: DMatrix<f64>, rhs: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let svd = crate::linalg::svd(m, true, true)?;
    let x = svd.solve(rhs, 0.0).ok()?;
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Candidate solutions S from Z = sign(H), each exact in exact arithmetic; they differ in
/// which rounding errors they amplify, so the caller keeps the best (smallest residual among
/// the stabilising ones):
///
/// 1. Byers' least-squares form [Z₁₂; Z₂₂ + I]·S = −[Z₁₁ + I; Z₂₁] (columns of the
///    projector onto the *unstable* subspace);
/// 2. the stable projector P = (I − Z)/2 = [P₁; P₂] = [I; S]·P₁, i.e. S·P₁ = P₂ in the
///    least-squares sense (its rows);
/// 3. an orthonormal basis [U₁; U₂] of range(P) (column-pivoted QR), S = U₂·U₁⁻¹.
///
/// Also returns σ_min(U₁) (σ_max(U₁) ≤ 1): a small value means the stable subspace is nearly
/// not a graph over the states (an ill-conditioned CARE), or U₁ has tiny entries that the QR
/// basis only resolves to absolute accuracy, which is where forms 1 and 2 are better.
pub(crate) fn riccati_candidates(z: &DMatrix<f64>) -> (Vec<Candidate>, f64) {
    let n2 = z.nrows();
    let n = n2 / 2;
    let sym = |x: DMatrix<f64>| (&x + x.transpose()) * 0.5;
    let mut out = Vec::new();
    // 1. Byers.
    let mut m = DMatrix::zeros(n2, n);
    let mut rhs = DMatrix::zeros(n2, n);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            m[(i, j)] = z[(i, n + j)];
            m[(n + i, j)] = z[(n + i, n + j)] + id;
            rhs[(i, j)] = -(z[(i, j)] + id);
            rhs[(n + i, j)] = -z[(n + i, j)];
        }
    }
    if let Some(x) = least_squares(m, &rhs) {
        out.push(Candidate {
            s: sym(x),
            method: "least squares on the unstable projector (Byers)",
        });
    }
    // 2. Stable projector rows: P₁ᵀ·Sᵀ = P₂ᵀ.
    let projector = (DMatrix::<f64>::identity(n2, n2) - z) * 0.5;
    let p1t = projector.view((0, 0), (n, n2)).transpose();
    let p2t = projector.view((n, 0), (n, n2)).transpose();
    if let Some(x) = least_squares(p1t, &p2t) {
        out.push(Candidate {
            s: sym(x),
            method: "least squares on the stable projector",
        });
    }
    // 3. Orthonormal basis of the stable subspace.
    let q = projector.col_piv_qr().q();
    let u1 = q.view((0, 0), (n, n)).into_owned();
    let u2 = q.view((n, 0), (n, n)).into_owned();
    let sigma = crate::linalg::svd(u1.clone(), false, false)
        .map(|s| s.singular_values.min())
        .unwrap_or(f64::NAN);
    // S·U₁ = U₂  ⇔  U₁ᵀ·Sᵀ = U₂ᵀ.
    if let Some(x) = u1.transpose().lu().solve(&u2.transpose()) {
        if x.iter().all(|v| v.is_finite()) {
            out.push(Candidate {
                s: sym(x),
                method: "orthonormal basis of the stable subspace",
            });
        }
    }
    (out, sigma)
}
