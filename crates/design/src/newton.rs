//! Newton–Kleinman refinement of a Riccati solution (eq. 21) with exact line search.
//!
//! P. Benner, R. Byers, "An exact line search method for solving generalized continuous-time
//! algebraic Riccati equations", IEEE TAC 43(1), 1998: Aₖ = A − GSₖ, solve
//! AₖᵀNₖ + NₖAₖ = −ℛ(Sₖ) ([`crate::lyapunov`]), Sₖ₊₁ = Sₖ + tₖNₖ with tₖ ∈ [0, 2] minimising
//! ‖ℛ(Sₖ + tNₖ)‖_F = ‖(1 − t)ℛ(Sₖ) − t²NₖGNₖ‖_F. Every loop here is bounded: at most
//! `max_newton_iterations` steps, 20 Newton steps of the line search.

use nalgebra::DMatrix;

use crate::compensated;
use crate::error::DesignError;
use crate::lyapunov;
use crate::riccati::{CareSettings, RefinementStatus};
use crate::validate;

/// Exact line search: t ∈ (0, 2] minimising ‖(1 − t)ℛ − t²V‖²_F.
fn line_search(res: &DMatrix<f64>, v: &DMatrix<f64>) -> f64 {
    let alpha = res.norm_squared();
    let beta = res.dot(v);
    let delta = v.norm_squared();
    let f = |t: f64| {
        let u = 1.0 - t;
        alpha * u * u - 2.0 * beta * u * t * t + delta * t.powi(4)
    };
    // f'(t) = 4δt³ + 6βt² + (2α − 4β)t − 2α; Newton from t = 1.
    let df = |t: f64| {
        4.0 * delta * t.powi(3) + 6.0 * beta * t * t + (2.0 * alpha - 4.0 * beta) * t - 2.0 * alpha
    };
    let d2f = |t: f64| 12.0 * delta * t * t + 12.0 * beta * t + 2.0 * alpha - 4.0 * beta;
    let mut t = 1.0;
    for _ in 0..20 {
        let h = d2f(t);
        if h.is_nan() || h <= 0.0 {
            break;
        }
        let next = (t - df(t) / h).clamp(1e-3, 2.0);
        if (next - t).abs() < 1e-12 {
            t = next;
            break;
        }
        t = next;
    }
    if t.is_finite() && f(t) < f(1.0) {
        t
    } else {
        1.0
    }
}

pub(crate) struct Refined {
    /// The refined solution.
    pub(crate) s: DMatrix<f64>,
    /// How the refinement ended.
    pub(crate) status: RefinementStatus,
    /// Newton steps taken.
    pub(crate) steps: usize,
    /// The relative residual before refinement.
    pub(crate) initial: f64,
    /// A remark for the diagnostics.
    pub(crate) note: Option<String>,
}

/// Newton–Kleinman refinement with exact line search; stops at the target residual, on
/// stagnation, or at the iteration limit.
pub(crate) fn refine(
    a: &DMatrix<f64>,
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    s0: DMatrix<f64>,
    settings: &CareSettings,
) -> Result<Refined, DesignError> {
    let g = f * f.transpose();
    let mut s = s0;
    let r0 = compensated::riccati_residual(a, f, q, &s);
    let (mut res, mut rel, mut w) = (r0.matrix, r0.relative, r0.w);
    let initial = rel;
    let mut steps = 0;
    let mut slow = 0;
    let mut note = None;
    let status = loop {
        if rel <= settings.target_residual {
            break RefinementStatus::Converged;
        }
        if steps >= settings.max_newton_iterations {
            break RefinementStatus::IterationLimit;
        }
        let ak = a - f * w.transpose();
        let step = match lyapunov::solve_lyapunov(&ak, &(-&res)) {
            Ok(x) => validate::symmetrised(&x),
            Err(DesignError::SingularLyapunov { .. }) => {
                note = Some(
                    "refinement stopped: the Newton step's Lyapunov equation was singular".into(),
                );
                break RefinementStatus::Stagnated;
            }
            Err(e) => return Err(e),
        };
        let v = &step * &g * &step;
        let t = line_search(&res, &v);
        let s_new = validate::symmetrised(&(&s + &step * t));
        let r_new = compensated::riccati_residual(a, f, q, &s_new);
        let rel_new = r_new.relative;
        steps += 1;
        if rel_new.is_nan() || rel_new >= rel {
            break RefinementStatus::Stagnated;
        }
        let ratio = rel_new / rel;
        s = s_new;
        res = r_new.matrix;
        rel = rel_new;
        w = r_new.w;
        if ratio > 0.5 {
            slow += 1;
            if slow >= 3 {
                break if rel <= settings.target_residual {
                    RefinementStatus::Converged
                } else {
                    RefinementStatus::Stagnated
                };
            }
        }
    };
    Ok(Refined {
        s,
        status,
        steps,
        initial,
        note,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_search_is_one_for_a_linear_residual() {
        let res = DMatrix::identity(2, 2);
        let v = DMatrix::zeros(2, 2);
        assert!((line_search(&res, &v) - 1.0).abs() < 1e-12);
    }
}
