//! Errors of the design tools.
//!
//! `Err` is reserved for bad input and for problems that have no answer (no stabilising
//! solution of eq. 21, an unstable loop in Theorem 9, ...). Every outcome that is an answer,
//! however poor, is returned as data with its diagnostics (relative residual, iterations,
//! error estimates).
//!
//! Numbers in messages are written by [`fmt_num`] (six significant digits, "not a number"
//! for NaN), so that a message never runs to the 300 digits of a plain `1e300`.

use nalgebra::Complex;
use std::fmt;

/// A number as messages show it: six significant digits, trailing zeros dropped, in
/// scientific notation outside [10⁻⁴, 10⁶); NaN is "not a number", ±∞ "infinity".
///
/// ```
/// use hexadob_design::error::fmt_num;
/// assert_eq!(fmt_num(1e300), "1e300");
/// assert_eq!(fmt_num(-0.002), "-0.002");
/// assert_eq!(fmt_num(1234.56789), "1234.57");
/// assert_eq!(fmt_num(1.0 / 3.0), "0.333333");
/// assert_eq!(fmt_num(2.5e-7), "2.5e-7");
/// assert_eq!(fmt_num(f64::NAN), "not a number");
/// assert_eq!(fmt_num(f64::NEG_INFINITY), "-infinity");
/// ```
pub fn fmt_num(x: f64) -> String {
    Num(x).to_string()
}

/// A complex number as messages show it: `re+imi` with [`fmt_num`] parts.
///
/// ```
/// use hexadob_design::error::fmt_complex;
/// use nalgebra::Complex;
/// assert_eq!(fmt_complex(Complex::new(1e150, 0.0)), "1e150+0i");
/// assert_eq!(fmt_complex(Complex::new(-0.5, -2.0)), "-0.5-2i");
/// ```
pub fn fmt_complex(z: Complex<f64>) -> String {
    if z.im.is_nan() || z.re.is_nan() {
        return "not a number".to_owned();
    }
    let sign = if z.im.is_sign_negative() { '-' } else { '+' };
    format!("{}{sign}{}i", Num(z.re), Num(z.im.abs()))
}

/// [`fmt_num`] as a `Display` value (no allocation inside a `format!`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("not a number");
        }
        if x.is_infinite() {
            return f.write_str(if x > 0.0 { "infinity" } else { "-infinity" });
        }
        if x == 0.0 {
            return f.write_str("0");
        }
        let a = x.abs();
        if (1e-4..1e6).contains(&a) {
            // Six significant digits in fixed notation, trailing zeros dropped.
            let lead = a.log10().floor() as i32;
            let decimals = (5 - lead).clamp(0, 9) as usize;
            let text = format!("{x:.decimals$}");
            let text = if text.contains('.') {
                text.trim_end_matches('0').trim_end_matches('.')
            } else {
                &text
            };
            // Rounding may have carried to 10⁶ (999999.5): fall through to scientific.
            if text.trim_start_matches('-').len() <= 8 {
                return f.write_str(text);
            }
        }
        let text = format!("{x:.5e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        write!(f, "{mantissa}e{exponent}")
    }
}

/// Everything that can go wrong in `hexadob-design`.
///
/// Each variant names the matrix or parameter at fault and what was wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A matrix has no rows or no columns.
    #[error("matrix {name} is empty ({rows}×{cols}): at least one state and one input are needed")]
    EmptyMatrix {
        /// Which matrix (`"A"`, `"B"`, ...).
        name: &'static str,
        /// Its number of rows.
        rows: usize,
        /// Its number of columns.
        cols: usize,
    },
    /// A matrix that must be square is not.
    #[error("matrix {name} must be square, but it is {rows}×{cols}")]
    NotSquare {
        /// Which matrix.
        name: &'static str,
        /// Its number of rows.
        rows: usize,
        /// Its number of columns.
        cols: usize,
    },
    /// A matrix does not fit the others.
    #[error(
        "matrix {name} is {rows}×{cols}, but it must be {expected_rows}×{expected_cols} ({reason})"
    )]
    DimensionMismatch {
        /// Which matrix.
        name: &'static str,
        /// Its number of rows.
        rows: usize,
        /// Its number of columns.
        cols: usize,
        /// The number of rows it must have.
        expected_rows: usize,
        /// The number of columns it must have.
        expected_cols: usize,
        /// Why, e.g. "one row per state of A".
        reason: &'static str,
    },
    /// A matrix entry is NaN or infinite.
    #[error("matrix {name} has a non-finite entry ({}) at row {row}, column {col}", Num(*.value))]
    NonFinite {
        /// Which matrix.
        name: &'static str,
        /// Row of the entry (0-based).
        row: usize,
        /// Column of the entry (0-based).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error(
        "matrix {name} is not symmetric: entry ({row}, {col}) = {} but ({col}, {row}) = {}",
        Num(*.value), Num(*.mirrored)
    )]
    NotSymmetric {
        /// Which matrix.
        name: &'static str,
        /// Row of the worst entry (0-based).
        row: usize,
        /// Column of the worst entry (0-based).
        col: usize,
        /// The entry at (row, col).
        value: f64,
        /// The entry at (col, row).
        mirrored: f64,
    },
    /// A matrix that must be symmetric positive definite (R) is not.
    #[error(
        "matrix {name} must be positive definite, but it is not: smallest eigenvalue {}, largest {}",
        Num(*.min_eigenvalue), Num(*.max_eigenvalue)
    )]
    NotPositiveDefinite {
        /// Which matrix.
        name: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// Its largest eigenvalue.
        max_eigenvalue: f64,
    },
    /// A matrix that must be symmetric positive semidefinite (Q) is not.
    #[error(
        "matrix {name} must be positive semidefinite, but it has the negative eigenvalue {} (largest {})",
        Num(*.min_eigenvalue), Num(*.max_eigenvalue)
    )]
    NotPositiveSemidefinite {
        /// Which matrix.
        name: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// Its largest eigenvalue.
        max_eigenvalue: f64,
    },
    /// (A, B) is not stabilisable: a mode with Re λ ≥ 0 cannot be moved by any feedback.
    #[error(
        "(A, B) is not stabilisable: the mode of A at eigenvalue {} is uncontrollable (PBH test: smallest singular value of [A − λI, B] is {} relative, tolerance {})",
        fmt_complex(*.eigenvalue), Num(*.margin), Num(*.tolerance)
    )]
    NotStabilisable {
        /// The uncontrollable eigenvalue of A.
        eigenvalue: Complex<f64>,
        /// Smallest singular value of the scaled PBH matrix, relative to its scale.
        margin: f64,
        /// The rank tolerance it was compared with.
        tolerance: f64,
    },
    /// (Q, A) is not detectable: a mode with Re λ ≥ 0 is invisible in the cost.
    #[error(
        "(Q, A) is not detectable: the mode of A at eigenvalue {} is unobservable through Q (PBH test: smallest singular value of [A − λI; Q^½] is {} relative, tolerance {}); the LQR would leave it unstable",
        fmt_complex(*.eigenvalue), Num(*.margin), Num(*.tolerance)
    )]
    NotDetectable {
        /// The unobservable eigenvalue of A.
        eigenvalue: Complex<f64>,
        /// Smallest singular value of the scaled PBH matrix, relative to its scale.
        margin: f64,
        /// The rank tolerance it was compared with.
        tolerance: f64,
    },
    /// The Hamiltonian matrix has eigenvalues on (or numerically on) the imaginary axis.
    #[error(
        "the Hamiltonian matrix has the eigenvalue {} on the imaginary axis (relative distance |Re λ| = {}, tolerance {}): a mode on the imaginary axis is (nearly) uncontrollable or unobservable, so no stabilising solution can be computed reliably",
        fmt_complex(*.eigenvalue), Num(*.distance), Num(*.tolerance)
    )]
    ImaginaryAxisEigenvalue {
        /// The offending eigenvalue (of the Hamiltonian, or of the closed loop).
        eigenvalue: Complex<f64>,
        /// |Re λ| relative to |λ| (a closed-loop pole and its mirror image) or to the norm of
        /// the balanced Hamiltonian (when the sign iteration failed).
        distance: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// The Riccati equation has no stabilising solution (found while solving).
    #[error("the Riccati equation has no stabilising solution: {reason}")]
    NoStabilisingSolution {
        /// What showed it.
        reason: String,
    },
    /// A stabilising solution exists — (A, B) passed the stabilisability and (Q, A) the
    /// detectability test — but the solver could not compute it: the problem is too
    /// ill-conditioned for double precision.
    #[error(
        "the Riccati equation has a stabilising solution ((A, B) is stabilisable and (Q, A) detectable), but it cannot be computed in double precision: {reason}; the problem is too ill-conditioned (rescale or reduce it)"
    )]
    IllConditioned {
        /// What showed it.
        reason: String,
    },
    /// An iteration did not converge.
    #[error("{stage} did not converge after {iterations} iterations: {detail}")]
    NoConvergence {
        /// Which iteration (matrix sign function, Newton–Kleinman, Schur, time grid, ...).
        stage: &'static str,
        /// How many iterations were made.
        iterations: usize,
        /// Where it stopped.
        detail: String,
    },
    /// A Lyapunov equation AᵀX + XA = C has no unique solution.
    #[error(
        "the Lyapunov equation AᵀX + XA = C is singular: eigenvalues {} and {} of A sum to (nearly) zero",
        fmt_complex(*.lambda_i), fmt_complex(*.lambda_j)
    )]
    SingularLyapunov {
        /// One eigenvalue of A.
        lambda_i: Complex<f64>,
        /// Another eigenvalue of A (possibly the same one).
        lambda_j: Complex<f64>,
    },
    /// A system matrix that must be Hurwitz has an eigenvalue with Re λ ≥ 0.
    #[error(
        "matrix {name} is not Hurwitz: its eigenvalue {} has a non-negative real part, so the response does not decay (the L1 norm is infinite)",
        fmt_complex(*.eigenvalue)
    )]
    NotHurwitz {
        /// Which matrix.
        name: &'static str,
        /// The eigenvalue with the largest real part.
        eigenvalue: Complex<f64>,
    },
    /// The problem cannot be solved in double precision: a quantity the method needs (or the
    /// answer itself) overflows or underflows, whatever its structure.
    #[error(
        "the problem is outside the numerically representable range of double precision: {what}; rescale the states, inputs or weights"
    )]
    OutOfRange {
        /// What overflowed or underflowed, with the magnitudes involved.
        what: String,
    },
    /// The problem is larger than the solver accepts (its cost grows with the cube, or for
    /// the structural checks the fourth power, of the dimension).
    #[error("matrix {name} has {size} {what}; at most {max} are accepted ({reason})")]
    TooLarge {
        /// Which matrix.
        name: &'static str,
        /// Its size along the limited dimension.
        size: usize,
        /// Which dimension ("rows (states)", "columns (inputs)").
        what: &'static str,
        /// The limit.
        max: usize,
        /// Why the limit exists.
        reason: &'static str,
    },
    /// A system's time scales are too far apart for the L1 norm (δ_G) to be computed in
    /// bounded time: its grid must resolve the fastest mode until the slowest has decayed.
    #[error(
        "the system is too stiff for the L1 norm: its fastest mode has |λ| = {} rad/s and its slowest decays at {} rad/s, a ratio of {} (at most {} is accepted); very slow modes (such as an observer bandwidth far below the closed loop's) cannot be integrated to their decay",
        Num(*.fastest_rad_s), Num(*.slowest_rad_s), Num(*.fastest_rad_s / *.slowest_rad_s), Num(*.max_ratio)
    )]
    TooStiff {
        /// Largest |λ| of the system matrix, rad/s.
        fastest_rad_s: f64,
        /// Smallest decay rate −Re λ, rad/s.
        slowest_rad_s: f64,
        /// The accepted ratio.
        max_ratio: f64,
    },
    /// A scalar or vector parameter is out of range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter (`"v_nominal[2]"`, `"g[0]"`, `"omega_min"`, ...).
        name: String,
        /// Its value, as text.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
    /// A settings field is out of range.
    #[error("setting {field} = {value} is invalid: {reason}")]
    InvalidSettings {
        /// Which field.
        field: &'static str,
        /// Its value, as text.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
}
