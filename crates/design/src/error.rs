//! Errors of the design tools.
//!
//! `Err` is reserved for bad input and for problems that have no answer (no stabilising
//! solution of eq. 21, an unstable loop in Theorem 9, ...). Every outcome that is an answer,
//! however poor, is returned as data with its diagnostics (relative residual, iterations,
//! error estimates).

use nalgebra::Complex;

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
    #[error("matrix {name} has a non-finite entry {value} at row {row}, column {col}")]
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
        "matrix {name} is not symmetric: entry ({row}, {col}) = {value:e} but ({col}, {row}) = {mirrored:e}"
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
        "matrix {name} must be positive definite, but it is not: smallest eigenvalue {min_eigenvalue:e}, largest {max_eigenvalue:e}"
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
        "matrix {name} must be positive semidefinite, but it has the negative eigenvalue {min_eigenvalue:e} (largest {max_eigenvalue:e})"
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
        "(A, B) is not stabilisable: the mode of A at eigenvalue {eigenvalue} is uncontrollable (PBH test: smallest singular value of [A − λI, B] is {margin:e} relative, tolerance {tolerance:e})"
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
        "(Q, A) is not detectable: the mode of A at eigenvalue {eigenvalue} is unobservable through Q (PBH test: smallest singular value of [A − λI; Q^½] is {margin:e} relative, tolerance {tolerance:e}); the LQR would leave it unstable"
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
        "the Hamiltonian matrix has the eigenvalue {eigenvalue} on the imaginary axis (relative distance |Re λ| = {distance:e}, tolerance {tolerance:e}): a mode on the imaginary axis is (nearly) uncontrollable or unobservable, so no stabilising solution can be computed reliably"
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
        "the Lyapunov equation AᵀX + XA = C is singular: eigenvalues {lambda_i} and {lambda_j} of A sum to (nearly) zero"
    )]
    SingularLyapunov {
        /// One eigenvalue of A.
        lambda_i: Complex<f64>,
        /// Another eigenvalue of A (possibly the same one).
        lambda_j: Complex<f64>,
    },
    /// A system matrix that must be Hurwitz has an eigenvalue with Re λ ≥ 0.
    #[error(
        "matrix {name} is not Hurwitz: its eigenvalue {eigenvalue} has a non-negative real part, so the response does not decay (the L1 norm is infinite)"
    )]
    NotHurwitz {
        /// Which matrix.
        name: &'static str,
        /// The eigenvalue with the largest real part.
        eigenvalue: Complex<f64>,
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
