//! `hexadob lqr --system FILE.json [--json]`: the stabilising solution of the continuous
//! algebraic Riccati equation (eq. 21) and the LQR gain (eq. 23) for any linear model.
//!
//! FILE holds `{"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}` (row-major nested lists).
//! Output: S, K = R⁻¹BᵀS, the closed-loop poles of A − BK (eq. 24), the relative residual
//! and the iteration count; with `--json` one JSON object with the keys `s`, `k`,
//! `closed_loop_poles` (list of `[re, im]`), `relative_residual`, `iterations`.
//! Bad input (unreadable file, malformed JSON, unknown keys, ragged rows, matrices that do
//! not fit, a problem without a stabilising solution) exits with code 2.

use crate::exit::bad_input;
use crate::input_file::{read_text_capped, SYSTEM_JSON_MAX_BYTES};
use crate::report::print;
use clap::Args;
use hexadob_design::riccati::{solve_care, CareSettings, CareSolution};
use hexadob_design::DesignError;
use nalgebra::DMatrix;
use serde::Deserialize;
use serde_json::json;
use std::fmt::Write as _;

/// Arguments of `hexadob lqr`.
#[derive(Debug, Args)]
pub struct LqrArgs {
    /// JSON file holding {"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}.
    #[arg(long)]
    pub system: std::path::PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The file's content: four row-major matrices, nothing else.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SystemFile {
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    q: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
}

/// A row-major nested list as a matrix; ragged rows are an error naming the field.
fn matrix(field: &str, rows: &[Vec<f64>]) -> Result<DMatrix<f64>, String> {
    let ncols = rows.first().map_or(0, Vec::len);
    for (i, row) in rows.iter().enumerate() {
        if row.len() != ncols {
            return Err(format!(
                "field \"{field}\": row {i} has {} entries but row 0 has {ncols} (rows must all \
                 have the same length)",
                row.len()
            ));
        }
    }
    if !rows.is_empty() && ncols == 0 {
        return Err(format!("field \"{field}\": rows are empty"));
    }
    Ok(DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn table(name: &str, m: &DMatrix<f64>, out: &mut String) {
    let _ = writeln!(out, "{name} ({}×{}):", m.nrows(), m.ncols());
    for i in 0..m.nrows() {
        let line: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:>13.6e}", m[(i, j)]))
            .collect();
        let _ = writeln!(out, "  {}", line.join(" "));
    }
}

fn render_table(sol: &CareSolution) -> String {
    let mut out = String::new();
    table(
        "S, stabilising solution of A'S + SA - SBR^-1B'S + Q = 0",
        &sol.s,
        &mut out,
    );
    table("K = R^-1 B'S (u = -Kx)", &sol.k, &mut out);
    let _ = writeln!(out, "closed-loop poles (eigenvalues of A - BK):");
    for p in &sol.closed_loop_poles {
        let _ = writeln!(out, "  {:>13.6e} {:+.6e}i", p.re, p.im);
    }
    let d = &sol.diagnostics;
    let _ = writeln!(out, "relative residual: {:.3e}", d.relative_residual);
    let _ = writeln!(
        out,
        "iterations: {} ({} sign-function, {} Newton-Kleinman; refinement {:?})",
        d.iterations, d.sign_iterations, d.newton_iterations, d.refinement
    );
    for note in &d.notes {
        let _ = writeln!(out, "note: {note}");
    }
    out
}

/// Runs `hexadob lqr`.
pub fn run(args: &LqrArgs) -> anyhow::Result<()> {
    let path = args.system.display();
    let text = read_text_capped(&args.system, SYSTEM_JSON_MAX_BYTES)
        .map_err(|e| bad_input(format!("cannot read {path}: {e}")))?;
    let file: SystemFile =
        serde_json::from_str(&text).map_err(|e| bad_input(format!("{path}: {e}")))?;
    let parse = |field: &str, rows: &[Vec<f64>]| {
        matrix(field, rows).map_err(|e| bad_input(format!("{path}: {e}")))
    };
    let (a, b, q, r) = (
        parse("a", &file.a)?,
        parse("b", &file.b)?,
        parse("q", &file.q)?,
        parse("r", &file.r)?,
    );
    let sol = solve_care(&a, &b, &q, &r, &CareSettings::default()).map_err(|e| match e {
        // A solver that ran out of iterations is a failed run, not bad input.
        DesignError::NoConvergence { .. } => anyhow::anyhow!("{path}: {e}"),
        _ => bad_input(format!("{path}: {e}")),
    })?;
    if args.json {
        let d = &sol.diagnostics;
        let poles: Vec<[f64; 2]> = sol.closed_loop_poles.iter().map(|p| [p.re, p.im]).collect();
        let out = json!({
            "s": rows(&sol.s),
            "k": rows(&sol.k),
            "closed_loop_poles": poles,
            "relative_residual": d.relative_residual,
            "iterations": d.iterations,
            "sign_iterations": d.sign_iterations,
            "newton_iterations": d.newton_iterations,
            "refinement": format!("{:?}", d.refinement),
            "notes": d.notes,
        });
        print(&format!("{}\n", serde_json::to_string_pretty(&out)?))
    } else {
        print(&render_table(&sol))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ragged_rows_are_named() {
        let e = matrix("b", &[vec![1.0, 2.0], vec![3.0]]).unwrap_err();
        assert!(
            e.contains("field \"b\": row 1 has 1 entries but row 0 has 2"),
            "{e}"
        );
        assert_eq!(matrix("a", &[]).map(|m| m.shape()), Ok((0, 0)));
    }
}
