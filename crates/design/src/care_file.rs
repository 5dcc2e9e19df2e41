//! The problem file of `hexadob lqr`: a linear model and its weights for the CARE
//! AᵀS + SA − SBR⁻¹BᵀS + Q = 0 (eq. 21), read from JSON.
//!
//! The file holds `{"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}`: four row-major
//! nested lists, nothing else (unknown keys are errors). Rows must all have the same length;
//! whether the shapes fit one another, and every other property of the problem, is checked
//! by [`crate::riccati::solve_care`]. The caller caps the size of the text it reads.

use nalgebra::DMatrix;
use serde::Deserialize;

/// A CARE problem: A (n×n), B (n×m), Q (n×n), R (m×m), as read.
#[derive(Debug, Clone, PartialEq)]
pub struct CareProblem {
    /// State matrix A.
    pub a: DMatrix<f64>,
    /// Input matrix B.
    pub b: DMatrix<f64>,
    /// State weight Q.
    pub q: DMatrix<f64>,
    /// Input weight R.
    pub r: DMatrix<f64>,
}

/// Why a problem file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CareFileError {
    /// Not JSON, or not the four matrices (a missing or unknown key, a value that is not
    /// a list of lists of numbers).
    #[error("{source}")]
    Json {
        /// The JSON parser's error, with line and column.
        #[source]
        source: serde_json::Error,
    },
    /// A row whose length differs from the first row's.
    #[error(
        "field \"{field}\": row {row} has {len} entries but row 0 has {expected} (rows must \
         all have the same length)"
    )]
    RaggedRow {
        /// The matrix: `a`, `b`, `q` or `r`.
        field: &'static str,
        /// The row, counted from 0.
        row: usize,
        /// Its number of entries.
        len: usize,
        /// The first row's number of entries.
        expected: usize,
    },
    /// Rows without entries (`[[]]`).
    #[error("field \"{field}\": rows are empty")]
    EmptyRows {
        /// The matrix: `a`, `b`, `q` or `r`.
        field: &'static str,
    },
}

/// The file's content: four row-major matrices, nothing else.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProblemFile {
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    q: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
}

impl CareProblem {
    /// Reads the problem from JSON text; errors name the field and the reason.
    pub fn from_json_str(text: &str) -> Result<Self, CareFileError> {
        let file: ProblemFile =
            serde_json::from_str(text).map_err(|source| CareFileError::Json { source })?;
        Ok(Self {
            a: matrix("a", &file.a)?,
            b: matrix("b", &file.b)?,
            q: matrix("q", &file.q)?,
            r: matrix("r", &file.r)?,
        })
    }
}

/// A row-major nested list as a matrix; ragged or empty rows are an error naming the field.
fn matrix(field: &'static str, rows: &[Vec<f64>]) -> Result<DMatrix<f64>, CareFileError> {
    let expected = rows.first().map_or(0, Vec::len);
    if let Some((row, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != expected) {
        return Err(CareFileError::RaggedRow {
            field,
            row,
            len: r.len(),
            expected,
        });
    }
    if !rows.is_empty() && expected == 0 {
        return Err(CareFileError::EmptyRows { field });
    }
    Ok(DMatrix::from_fn(rows.len(), expected, |i, j| rows[i][j]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_four_matrices_row_major() {
        let p = CareProblem::from_json_str(
            r#"{"a": [[0, 1], [-2, -3]], "b": [[0], [1]], "q": [[1, 0], [0, 4]], "r": [[5]]}"#,
        )
        .unwrap();
        assert_eq!(p.a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]));
        assert_eq!(p.b, DMatrix::from_row_slice(2, 1, &[0.0, 1.0]));
        assert_eq!(p.q, DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 4.0]));
        assert_eq!(p.r, DMatrix::from_row_slice(1, 1, &[5.0]));
        let empty = CareProblem::from_json_str(r#"{"a": [], "b": [], "q": [], "r": []}"#).unwrap();
        assert_eq!(empty.a.shape(), (0, 0));
    }

    #[test]
    fn ragged_and_empty_rows_are_named() {
        let e = matrix("b", &[vec![1.0, 2.0], vec![3.0]]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "field \"b\": row 1 has 1 entries but row 0 has 2 (rows must all have the same \
             length)"
        );
        let e = matrix("q", &[vec![1.0], vec![2.0], vec![3.0, 4.0]]).unwrap_err();
        assert!(e.to_string().starts_with("field \"q\": row 2 has 2"), "{e}");
        let e = matrix("r", &[vec![], vec![]]).unwrap_err();
        assert_eq!(e.to_string(), "field \"r\": rows are empty");
    }

    #[test]
    fn bad_json_keeps_the_parser_error_as_its_source() {
        use std::error::Error as _;
        for (text, want) in [
            (
                r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1]], "n": 0}"#,
                "unknown field `n`",
            ),
            (
                r#"{"a": [[1]], "b": [[1]], "q": [[1]]}"#,
                "missing field `r`",
            ),
            (r#"{"a": [[1]], "b": "#, "EOF while parsing"),
            (
                r#"{"a": [[1e999]], "b": [[1]], "q": [[1]], "r": [[1]]}"#,
                "number out of range",
            ),
        ] {
            let e = CareProblem::from_json_str(text).unwrap_err();
            assert!(e.to_string().contains(want), "{text}: {e}");
            assert!(matches!(e, CareFileError::Json { .. }), "{text}");
            assert!(e.source().is_some(), "{text}");
        }
    }
}
