//! Continuous algebraic Riccati equation (eq. 21) for general dense data.
//!
//! Solves AᵀS + SA − S·G·S + Q = 0, G = B·R⁻¹·Bᵀ (eq. 21), for the stabilising solution
//! S = Sᵀ ⪰ 0, and returns the gain K = R⁻¹BᵀS (eq. 23) and the closed-loop poles, the
//! eigenvalues of A − BK (eq. 24).
//!
//! The method is chosen for badly scaled and ill-conditioned problems such as the paper's
//! (Table 1 in SI units with Table 2: B ≈ 10⁻⁶…10⁻⁹, R = 1000, S from 3 to 5·10¹⁶):
//!
//! 1. **Checks**: shapes, finiteness, symmetry, R ≻ 0, Q ⪰ 0 (on unit-diagonal scalings),
//!    at most [`CareSettings::max_states`] states and inputs.
//! 2. **Scaling** ([`crate::balance`]): inputs by powers of two so that R has a unit diagonal;
//!    for data beyond 2^±250, an exact time and uniform state scaling into the range of
//!    double precision (module `range`); states by the symplectic balancing of the
//!    Hamiltonian H = [[A, −G], [−Q, −Aᵀ]], which minimises ‖H̃‖_F over diagonal D
//!    (x = D·x̃).
//! 3. **Structure** (PBH tests, module `structure`): every eigenvalue λ of A with Re λ ≥ 0
//!    must be controllable, rank [A − λI, B] = n (stabilisability), and observable through Q,
//!    rank [A − λI; Q^½] = n (detectability). When both hold a stabilising solution exists,
//!    so a later failure is reported as the problem's conditioning or range
//!    ([`DesignError::IllConditioned`], [`DesignError::OutOfRange`]), never as its absence.
//! 4. **Initial solution** from the matrix sign function of H̃ (module `sign`; the best of
//!    three extractions of S from it, see [`CareDiagnostics::initial_solution`]).
//! 5. **Newton–Kleinman refinement** with exact line search (P. Benner, R. Byers, "An exact
//!    line search method for solving generalized continuous-time algebraic Riccati
//!    equations", IEEE TAC 43(1), 1998): Aₖ = A − GSₖ, solve AₖᵀNₖ + NₖAₖ = −ℛ(Sₖ)
//!    ([`crate::lyapunov`]), Sₖ₊₁ = Sₖ + tₖNₖ with tₖ ∈ [0, 2] minimising
//!    ‖ℛ(Sₖ + tNₖ)‖_F = ‖(1 − t)ℛ(Sₖ) − t²NₖGNₖ‖_F.
//! 6. **Unscaling** (exact, powers of two) and the relative residual in the original data:
//!
//!    ‖AᵀS + SA − SGS + Q‖_F / max(‖Q‖_F, ‖AᵀS + SA‖_F, ‖SGS‖_F).
//!
//! (Normalising by ‖Q‖ alone would be meaningless here: for the paper's problem even the
//! exact S rounded to double precision leaves 2·10⁻⁸ relative to ‖Q‖.)

use nalgebra::{Complex, DMatrix, DVector};

use crate::balance;
use crate::compensated;
use crate::error::{fmt_num, DesignError};
use crate::linalg;
use crate::newton::refine;
use crate::range;
use crate::sign::{self, SignFailure};
use crate::structure;
use crate::validate;

pub use crate::care_settings::{CareSettings, MAX_STATES};

/// How the Newton–Kleinman refinement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefinementStatus {
    /// The target residual was reached.
    Converged,
    /// The residual stopped decreasing (rounding-error level) above the target.
    Stagnated,
    /// The iteration limit was reached.
    IterationLimit,
}

/// What the solver did and how good the answer is.
#[derive(Debug, Clone, PartialEq)]
pub struct CareDiagnostics {
    /// ‖AᵀS + SA − SGS + Q‖_F / max(‖Q‖_F, ‖AᵀS + SA‖_F, ‖SGS‖_F) in the original data,
    /// evaluated with compensated dot products (the residual of the returned S itself).
    pub relative_residual: f64,
    /// The same measure for the sign-function solution, before refinement (balanced data).
    pub initial_relative_residual: f64,
    /// First-order estimate of the relative residual left by merely rounding the entries of
    /// S to double precision: ε·(2‖|A|ᵀ|S|‖_F + 2‖|S|·|F|·|SF|ᵀ‖_F + ‖Q‖_F) / max(…), G = FFᵀ.
    /// A residual near this level is as good as double precision allows; it exceeds ε when
    /// AᵀS and SA nearly cancel.
    pub residual_floor: f64,
    /// Total iterations: sign-function steps plus Newton–Kleinman steps.
    pub iterations: usize,
    /// Matrix sign function steps.
    pub sign_iterations: usize,
    /// Which formula turned sign(H) into the initial solution (the best of three).
    pub initial_solution: &'static str,
    /// Newton–Kleinman steps.
    pub newton_iterations: usize,
    /// How the refinement ended.
    pub refinement: RefinementStatus,
    /// Smallest and largest state scaling factor d_i (x = D·x̃).
    pub state_scaling: (f64, f64),
    /// min over the closed-loop poles of −Re λ / |λ|: the smallest damping ratio, i.e. how far
    /// the Hamiltonian's spectrum (the poles and their mirror images) stays from the
    /// imaginary axis, relative.
    pub stability_margin: f64,
    /// Smallest relative PBH singular value seen in the stabilisability test (∞ if no
    /// eigenvalue of A needed testing, NaN if the test was skipped).
    pub stabilisability_margin: f64,
    /// Same for detectability.
    pub detectability_margin: f64,
    /// Remarks on the solve, in plain words.
    pub notes: Vec<String>,
}

/// The stabilising solution of eq. 21 with its gain and diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// S = Sᵀ ⪰ 0 (n×n), the stabilising solution of eq. 21.
    pub s: DMatrix<f64>,
    /// Eq. 23: K = R⁻¹BᵀS (m×n).
    pub k: DMatrix<f64>,
    /// Eq. 24: eigenvalues of A − BK, sorted by magnitude (conjugate pairs adjacent).
    pub closed_loop_poles: Vec<Complex<f64>>,
    /// Residual, iterations, scaling and notes.
    pub diagnostics: CareDiagnostics,
}

/// Checked and symmetrised data of a CARE.
struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
}

fn check_problem(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    settings: &CareSettings,
) -> Result<Problem, DesignError> {
    validate::square("A", a)?;
    let n = a.nrows();
    let why = "the solver's time grows as n³, its structural checks' up to n⁴; raise \
               CareSettings::max_states to allow more";
    if n > settings.max_states {
        return Err(DesignError::TooLarge {
            name: "A",
            size: n,
            what: "rows (states)",
            max: settings.max_states,
            reason: why,
        });
    }
    validate::non_empty("B", b)?;
    let m = b.ncols();
    validate::shape("B", b, n, m, "one row per state of A")?;
    if m > settings.max_states {
        return Err(DesignError::TooLarge {
            name: "B",
            size: m,
            what: "columns (inputs)",
            max: settings.max_states,
            reason: why,
        });
    }
    validate::non_empty("Q", q)?;
    validate::square("Q", q)?;
    validate::shape("Q", q, n, n, "one row and column per state of A")?;
    validate::non_empty("R", r)?;
    validate::square("R", r)?;
    validate::shape("R", r, m, m, "one row and column per column of B")?;
    validate::finite("A", a)?;
    validate::finite("B", b)?;
    validate::finite("Q", q)?;
    validate::finite("R", r)?;
    validate::symmetric("Q", q, settings.symmetry_tolerance)?;
    validate::symmetric("R", r, settings.symmetry_tolerance)?;
    let q = validate::symmetrised(q);
    let r = validate::symmetrised(r);
    validate::positive_definite("R", &r, settings.definiteness_tolerance)?;
    validate::positive_semidefinite("Q", &q, settings.definiteness_tolerance)?;
    Ok(Problem {
        a: a.clone(),
        b: b.clone(),
        q,
        r,
    })
}

/// Rounding-error level of the relative residual of an S stored in double precision (see
/// [`CareDiagnostics::residual_floor`]): ε·(2‖|A|ᵀ|S|‖ + 2‖|S|·|F|·|W|ᵀ‖ + ‖Q‖) / scale, the
/// first-order effect of rounding each entry of S, with W = S·F.
fn residual_floor(
    a: &DMatrix<f64>,
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    s: &DMatrix<f64>,
    w: &DMatrix<f64>,
    scale: f64,
) -> f64 {
    if scale > 0.0 {
        let sa = s.abs();
        let lin = a.abs().transpose() * &sa;
        let quad = sa * f.abs() * w.abs().transpose();
        let norm = |m: &DMatrix<f64>| {
            if compensated::squares_in_range(m) {
                m.norm()
            } else {
                compensated::safe_norm(m)
            }
        };
        f64::EPSILON * (2.0 * norm(&lin) + 2.0 * norm(&quad) + norm(q)) / scale
    } else {
        0.0
    }
}

/// Relative residual of a candidate solution `s` of eq. 21 with G = B·R⁻¹·Bᵀ:
/// ‖AᵀS + SA − SGS + Q‖_F / max(‖Q‖_F, ‖AᵀS + SA‖_F, ‖SGS‖_F).
///
/// The data are checked as in [`solve_care`] (default tolerances); `s` must be n×n and
/// finite. The residual is evaluated with compensated dot products (as if in twice the
/// working precision), so it is the residual of `s` itself, not of its evaluation.
pub fn relative_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<f64, DesignError> {
    let p = check_problem(a, b, q, r, &CareSettings::default())?;
    let n = p.a.nrows();
    validate::shape("S", s, n, n, "one row and column per state of A")?;
    validate::finite("S", s)?;
    let f = gain_factor(&p.b, &p.r)?;
    Ok(compensated::riccati_residual(&p.a, &f, &p.q, s).relative)
}

/// G = B·R⁻¹·Bᵀ = F·Fᵀ with F = B·L⁻ᵀ (R = LLᵀ), symmetric PSD by construction.
fn gain_factor(b: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError> {
    let chol = r
        .clone()
        .cholesky()
        .ok_or_else(|| not_positive_definite(r))?;
    let ft = chol
        .l()
        .solve_lower_triangular(&b.transpose())
        .ok_or_else(|| not_positive_definite(r))?;
    Ok(ft.transpose())
}

/// The error for an R whose Cholesky factorisation failed.
fn not_positive_definite(r: &DMatrix<f64>) -> DesignError {
    let (lo, hi) = validate::eigen_range(r);
    DesignError::NotPositiveDefinite {
        name: "R",
        min_eigenvalue: lo,
        max_eigenvalue: hi,
    }
}

/// Solves the CARE of eq. 21, AᵀS + SA − SBR⁻¹BᵀS + Q = 0, for the stabilising solution.
///
/// `a` is n×n, `b` n×m, `q` n×n symmetric PSD, `r` m×m symmetric PD. Returns S, K (eq. 23),
/// the poles of A − BK (eq. 24) and diagnostics; see the module doc for the method.
///
/// ```
/// use nalgebra::DMatrix;
/// use hexadob_design::riccati::{solve_care, CareSettings};
/// // Double integrator, Q = diag(1, 2), R = 1: S = [[2, 1], [1, 2]] (CAREX 1.1).
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 2.0]));
/// let r = DMatrix::from_element(1, 1, 1.0);
/// let sol = solve_care(&a, &b, &q, &r, &CareSettings::default())?;
/// assert!((sol.s[(0, 0)] - 2.0).abs() < 1e-13 && (sol.s[(0, 1)] - 1.0).abs() < 1e-13);
/// assert!(sol.diagnostics.relative_residual < 1e-14);
/// # Ok::<(), hexadob_design::DesignError>(())
/// ```
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    settings: &CareSettings,
) -> Result<CareSolution, DesignError> {
    settings.validate()?;
    let p = check_problem(a, b, q, r, settings)?;
    let n = p.a.nrows();
    let m = p.b.ncols();
    let mut notes = Vec::new();

    // Input scaling u = T·ũ: B̃ = B·T, R̃ = T·R·T.
    let t = if settings.balance {
        balance::input_scaling(&p.r)
    } else {
        DVector::from_element(m, 1.0)
    };
    let r_t = balance::scale_rows_cols(&p.r, &t, &t);
    // Exact rescaling of extreme magnitudes (a no-op in the ordinary range): Ã = A/σ,
    // B̃ = B·T/(d·√σ), Q̃ = d²·Q/σ; S = S̃/d², K = T·K̃·√σ/d, poles σ·λ̃ (module `range`).
    let unstable = || {
        // On A brought near 1 by a power of two (its entries may be extreme).
        let e = range::log2_max(&p.a).map_or(0, |l| -l);
        linalg::eigenvalues(&range::scale_pow2(&p.a, e), "the eigenvalues of A")
            .map_or(true, |ev| ev.iter().any(|l| l.re.is_nan() || l.re >= 0.0))
    };
    let scaled = range::scale_problem(&p.a, unstable, &p.b, &p.q, &t, &r_t, gain_factor)?;
    let (log2_sigma, log2_d) = (scaled.scaling.log2_sigma, scaled.scaling.log2_d);
    if scaled.scaling.is_active() {
        notes.push(format!(
            "magnitudes beyond 2^±{}: solved with time scaled by 2^{log2_sigma} and states by 2^{log2_d}",
            range::SAFE_LOG2
        ));
    }
    let (a_s, b_t, q_s) = (scaled.a, scaled.b, scaled.q);
    let f = gain_factor(&b_t, &r_t)?;
    let g = &f * f.transpose();
    if !(linalg::all_finite(&f) && linalg::all_finite(&g)) {
        return Err(DesignError::OutOfRange {
            what: format!(
                "B·R⁻¹·Bᵀ overflows (largest entry of B {}, smallest eigenvalue of R {})",
                fmt_num(p.b.amax()),
                fmt_num(validate::eigen_range(&p.r).0)
            ),
        });
    }

    // State scaling x = D·x̃.
    let d = if settings.balance {
        balance::symplectic_balance(&a_s, &g, &q_s, 100)
    } else {
        DVector::from_element(n, 1.0)
    };
    let dinv = d.map(|x| 1.0 / x);
    let a_b = balance::similarity(&a_s, &d);
    let g_b = balance::scale_rows_cols(&g, &dinv, &dinv);
    let q_b = balance::scale_rows_cols(&q_s, &d, &d);
    let f_b = balance::scale_rows_cols(&f, &dinv, &DVector::from_element(m, 1.0));
    let b_b = balance::scale_rows_cols(&b_t, &dinv, &DVector::from_element(m, 1.0));
    let (dmin, dmax) = (d.min(), d.max());
    if dmax / dmin > 1.0 {
        notes.push(format!(
            "states scaled by powers of two from 2^{} to 2^{}",
            dmin.log2() as i32,
            dmax.log2() as i32
        ));
    }

    let (stab_margin, det_margin) = if settings.structural_checks {
        structure::structural_checks(
            &[(&a_b, &b_b, &q_b, log2_sigma), (&p.a, &p.b, &p.q, 0)],
            settings.rank_tolerance,
        )?
    } else {
        (f64::NAN, f64::NAN)
    };

    // Balanced Hamiltonian.
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            h[(i, j)] = a_b[(i, j)];
            h[(i, n + j)] = -g_b[(i, j)];
            h[(n + i, j)] = -q_b[(i, j)];
            h[(n + i, n + j)] = -a_b[(j, i)];
        }
    }
    let h_norm = h.norm();
    if !h_norm.is_finite() {
        return Err(DesignError::OutOfRange {
            what: format!(
                "the balanced Hamiltonian's norm overflows (largest entry {})",
                fmt_num(h.amax())
            ),
        });
    }
    let sign =
        match sign::hamiltonian_sign(&h, settings.max_sign_iterations, settings.sign_tolerance) {
            Ok(s) => s,
            Err(failure) => return Err(diagnose_sign_failure(&h, h_norm, failure, log2_sigma)),
        };
    let (candidates, basis_conditioning) = sign::riccati_candidates(&sign.sign);
    if basis_conditioning < 1e-8 {
        notes.push(format!(
            "the Hamiltonian's stable subspace is nearly not a graph over the states \
             (σ_min(U₁) = {basis_conditioning:e}): expect a large condition number of the CARE"
        ));
    }
    // A numerical stage that fails on a Hamiltonian with an eigenvalue (numerically) on the
    // imaginary axis fails because of it: say so.
    // With the structural checks passed a stabilising solution exists: failing to find one
    // is then the problem's conditioning, not its absence.
    let checked = settings.structural_checks;
    let g_lost = scaled.g_lost.clone();
    let magnitudes = scaled.magnitudes.clone();
    let explain = |e: DesignError| {
        match axis_eigenvalue(&h, h_norm, log2_sigma) {
        Some(axis) => axis,
        None if g_lost.is_some() => DesignError::OutOfRange {
            what: g_lost.clone().unwrap_or_default(),
        },
        // Extreme data: the failure is the range's.
        None if magnitudes.is_some() => DesignError::OutOfRange {
            what: format!(
                "with magnitudes this far apart ({}) the stabilising solution is not resolved in double precision ({})",
                magnitudes.clone().unwrap_or_default(),
                match &e {
                    DesignError::NoStabilisingSolution { reason } => reason.clone(),
                    other => other.to_string(),
                }
            ),
        },
        None => match e {
            DesignError::NoStabilisingSolution { reason } if checked => {
                DesignError::IllConditioned { reason }
            }
            other => other,
        },
    }
    };
    let (s0, initial_method) = pick_candidate(&a_b, &f_b, &q_b, candidates).map_err(explain)?;
    let refined = refine(&a_b, &f_b, &q_b, s0, settings)?;
    let (poles_scaled, margin, worst_scaled) = closed_loop(&a_b, &g_b, &refined.s)?;
    let unscale = |l: &Complex<f64>| {
        Complex::new(
            range::ldexp(l.re, log2_sigma),
            range::ldexp(l.im, log2_sigma),
        )
    };
    let poles: Vec<Complex<f64>> = poles_scaled.iter().map(unscale).collect();
    let worst = unscale(&worst_scaled);
    if let Some(note) = refined.note {
        notes.push(note);
    }
    let s_b = refined.s;
    if worst_scaled.re.is_nan() || worst_scaled.re >= 0.0 {
        return Err(explain(DesignError::NoStabilisingSolution {
            reason: format!(
                "the computed closed loop A − BK has the eigenvalue {} with Re ≥ 0",
                crate::error::fmt_complex(worst)
            ),
        }));
    }
    // Stable in the scaled problem; the poles themselves may leave the range of doubles.
    if let Some(l) = poles_scaled
        .iter()
        .zip(&poles)
        .find(|(scaled, pole)| !(pole.re < 0.0 && pole.re.is_finite()) && scaled.re < 0.0)
        .map(|(scaled, _)| scaled)
    {
        let e = range::log2_max(&DMatrix::from_element(1, 1, l.re)).map_or(0, |e| e + log2_sigma);
        return Err(DesignError::OutOfRange {
            what: format!(
                "the closed-loop pole with real part of about −{} rad/s is not a double",
                range::pow2_text(e)
            ),
        });
    }
    if margin <= settings.imaginary_axis_tolerance {
        return Err(DesignError::ImaginaryAxisEigenvalue {
            eigenvalue: worst,
            distance: margin,
            tolerance: settings.imaginary_axis_tolerance,
        });
    }

    // Unscale: S̃ = D⁻¹S_bD⁻¹ solves the scaled problem, S = S̃/d²; K = T·K_b·D⁻¹·√σ/d with
    // K_b = R̃⁻¹B_bᵀS_b.
    let s_scaled = validate::symmetrised(&balance::scale_rows_cols(&s_b, &dinv, &dinv));
    let chol = r_t
        .clone()
        .cholesky()
        .ok_or_else(|| not_positive_definite(&p.r))?;
    let (k_unshifted, k_shift) = if scaled.scaling.is_active() {
        // Extreme magnitudes: K from the unbalanced B̃ and S̃ (balancing may have pushed B_b
        // out of range), each brought near 1 before their product (which could underflow
        // although K is a double), the powers of two applied after.
        let lb = range::log2_max(&b_t).unwrap_or(0);
        let ls = range::log2_max(&s_scaled).unwrap_or(0);
        let product = range::scale_pow2(&b_t, -lb).transpose() * range::scale_pow2(&s_scaled, -ls);
        let ones = DVector::from_element(n, 1.0);
        (
            balance::scale_rows_cols(&chol.solve(&product), &t, &ones),
            log2_sigma / 2 - log2_d + lb + ls,
        )
    } else {
        let k_b = chol.solve(&(b_b.transpose() * &s_b));
        (balance::scale_rows_cols(&k_b, &t, &dinv), 0)
    };
    let k = range::scale_pow2(&k_unshifted, k_shift);
    let s = range::scale_pow2(&s_scaled, -2 * log2_d);

    let final_res = compensated::riccati_residual(&a_s, &f, &q_s, &s_scaled);
    let rel = final_res.relative;
    let floor = residual_floor(&a_s, &f, &q_s, &s_scaled, &final_res.w, final_res.scale);
    for (name, unscaled, scaled_value, shift) in [
        ("the stabilising solution S", &s, &s_scaled, -2 * log2_d),
        ("the gain K", &k, &k_unshifted, k_shift),
    ] {
        if !linalg::all_finite(unscaled) {
            let l = range::log2_max(scaled_value).map_or(0, |l| l + shift);
            return Err(DesignError::OutOfRange {
                what: format!(
                    "{name} has entries of about {}, beyond the largest double ({})",
                    range::pow2_text(l),
                    fmt_num(f64::MAX)
                ),
            });
        }
    }
    if rel.is_nan() || rel > settings.accept_residual {
        if let Some(magnitudes) = &scaled.magnitudes {
            return Err(DesignError::OutOfRange {
                what: format!(
                    "with magnitudes this far apart ({magnitudes}) the solution is not resolved in double precision (best relative residual {})",
                    fmt_num(rel)
                ),
            });
        }
        return Err(explain(DesignError::NoConvergence {
            stage: "the Newton–Kleinman refinement",
            iterations: refined.steps,
            detail: format!(
                "the relative residual is {}, above the accepted {}",
                fmt_num(rel),
                fmt_num(settings.accept_residual)
            ),
        }));
    }
    match refined.status {
        RefinementStatus::Converged => {}
        RefinementStatus::Stagnated => notes.push(format!(
            "refinement stagnated at a relative residual of {rel:e} (rounding-error level for this problem)"
        )),
        RefinementStatus::IterationLimit => notes.push(format!(
            "refinement reached its limit of {} steps at a relative residual of {rel:e}",
            settings.max_newton_iterations
        )),
    }
    Ok(CareSolution {
        s,
        k,
        closed_loop_poles: poles,
        diagnostics: CareDiagnostics {
            relative_residual: rel,
            initial_relative_residual: refined.initial,
            residual_floor: floor,
            iterations: sign.iterations + refined.steps,
            sign_iterations: sign.iterations,
            initial_solution: initial_method,
            newton_iterations: refined.steps,
            refinement: refined.status,
            state_scaling: (range::ldexp(dmin, log2_d), range::ldexp(dmax, log2_d)),
            stability_margin: margin,
            stabilisability_margin: stab_margin,
            detectability_margin: det_margin,
            notes,
        },
    })
}

/// Closed-loop poles of Ã − G̃S̃ (sorted), the smallest damping ratio −Re λ/|λ| and the pole
/// that attains it.
type ClosedLoop = (Vec<Complex<f64>>, f64, Complex<f64>);

fn closed_loop(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<ClosedLoop, DesignError> {
    let acl = a - g * s;
    let mut poles = linalg::eigenvalues(&acl, "the closed-loop eigenvalues")?;
    linalg::sort_eigenvalues(&mut poles);
    let mut margin = f64::INFINITY;
    let mut worst = Complex::new(f64::NAN, 0.0);
    for &l in &poles {
        let dist = if l.norm() > 0.0 {
            -l.re / l.norm()
        } else {
            0.0
        };
        if dist.is_nan() || dist < margin || worst.re.is_nan() {
            margin = dist;
            worst = l;
        }
    }
    Ok((poles, margin, worst))
}

/// The candidate with the smallest residual among those whose closed loop A − GS is Hurwitz
/// (or the smallest residual, if none is: the final check then reports it).
fn pick_candidate(
    a: &DMatrix<f64>,
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    candidates: Vec<sign::Candidate>,
) -> Result<(DMatrix<f64>, &'static str), DesignError> {
    let mut scored: Vec<(f64, sign::Candidate, DMatrix<f64>)> = candidates
        .into_iter()
        .map(|c| {
            let r = compensated::riccati_residual(a, f, q, &c.s);
            let rel = if r.relative.is_nan() {
                f64::INFINITY
            } else {
                r.relative
            };
            (rel, c, r.w)
        })
        .collect();
    scored.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap_or(std::cmp::Ordering::Equal));
    if scored.is_empty() {
        return Err(DesignError::NoStabilisingSolution {
            reason: "no solution could be extracted from the sign of the Hamiltonian (its \
                     stable invariant subspace is not a graph over the states); typically an \
                     unstable mode that is uncontrollable"
                .into(),
        });
    }
    for (k, (_, _, w)) in scored.iter().enumerate() {
        let acl = a - f * w.transpose();
        let stable = linalg::eigenvalues(&acl, "the closed-loop eigenvalues")
            .map(|ev| ev.iter().all(|l| l.re < 0.0))
            .unwrap_or(false);
        if stable {
            let c = scored.swap_remove(k).1;
            return Ok((c.s, c.method));
        }
    }
    let c = scored.swap_remove(0).1;
    Ok((c.s, c.method))
}

/// Relative distance below which a Hamiltonian eigenvalue is taken to lie on the imaginary
/// axis when the sign iteration fails (√ε: the accuracy of eigenvalues of a pair ±λ).
const SIGN_FAILURE_AXIS_TOLERANCE: f64 = 1.5e-8;

/// [`DesignError::ImaginaryAxisEigenvalue`] if the (balanced, scaled) Hamiltonian `h` has an
/// eigenvalue within [`SIGN_FAILURE_AXIS_TOLERANCE`]·‖H‖ of the imaginary axis: the reason a
/// numerical stage failed, when it is the problem's own. `log2_sigma` undoes the solver's
/// time scaling in the eigenvalue reported.
fn axis_eigenvalue(h: &DMatrix<f64>, h_norm: f64, log2_sigma: i32) -> Option<DesignError> {
    let ev = linalg::eigenvalues(h, "the Hamiltonian eigenvalues").ok()?;
    let (l, dist) = ev
        .iter()
        .map(|l| (*l, l.re.abs() / h_norm.max(f64::MIN_POSITIVE)))
        .min_by(|x, y| x.1.partial_cmp(&y.1).unwrap_or(std::cmp::Ordering::Equal))?;
    (dist <= SIGN_FAILURE_AXIS_TOLERANCE).then(|| DesignError::ImaginaryAxisEigenvalue {
        eigenvalue: Complex::new(
            range::ldexp(l.re, log2_sigma),
            range::ldexp(l.im, log2_sigma),
        ),
        distance: dist,
        tolerance: SIGN_FAILURE_AXIS_TOLERANCE,
    })
}

fn diagnose_sign_failure(
    h: &DMatrix<f64>,
    h_norm: f64,
    failure: SignFailure,
    log2_sigma: i32,
) -> DesignError {
    let (iterations, detail) = match failure {
        SignFailure::Singular(k) => (k, "an iterate became singular".to_string()),
        SignFailure::NoConvergence(k, c) => (k, format!("last relative change {}", fmt_num(c))),
    };
    axis_eigenvalue(h, h_norm, log2_sigma).unwrap_or(DesignError::NoConvergence {
        stage: "the matrix sign function of the Hamiltonian",
        iterations,
        detail,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_closed_form() {
        // a s + s a − s² b²/r + q = 0 → s = (a r + √(a²r² + b²qr))/b².
        let (a, b, q, r) = (0.3, 2.0, 5.0, 0.7);
        let sol = solve_care(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            &DMatrix::from_element(1, 1, q),
            &DMatrix::from_element(1, 1, r),
            &CareSettings::default(),
        )
        .expect("solve");
        let exact = (a * r + ((a * r).powi(2) + b * b * q * r).sqrt()) / (b * b);
        assert!((sol.s[(0, 0)] - exact).abs() < 1e-14 * exact);
        assert!((sol.k[(0, 0)] - b * exact / r).abs() < 1e-13 * exact);
    }

    #[test]
    fn settings_defaults_validate() {
        assert!(CareSettings::default().validate().is_ok());
        let bad = CareSettings {
            sign_tolerance: f64::NAN,
            ..CareSettings::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(DesignError::InvalidSettings {
                field: "sign_tolerance",
                ..
            })
        ));
    }
}
