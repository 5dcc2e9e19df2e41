//! `hexadob lqr --system FILE.json [--json]`: the stabilising solution of the continuous
//! algebraic Riccati equation (eq. 21) and the LQR gain (eq. 23) for any linear model.
//!
//! FILE holds `{"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}` (row-major nested lists).
//! Output: S, K = R⁻¹BᵀS, the closed-loop poles of A − BK (eq. 24), the relative residual
//! and the iteration count; with `--json` one JSON object with the keys `s`, `k`,
//! `closed_loop_poles` (list of `[re, im]`), `relative_residual`, `iterations`.
//! Bad input (unreadable file, malformed JSON, unknown keys, ragged rows, matrices that do
//! not fit, more than 100 states or inputs, a problem without a stabilising solution or
//! outside the range of double precision) exits with code 2.

use crate::exit::bad_input;
use crate::stdout::print;
use clap::Args;
use hexadob_design::care_file::CareProblem;
use hexadob_design::riccati::{solve_care, CareSettings, CareSolution};
use hexadob_design::DesignError;
use hexadob_report::folder::input::{read_text_capped, SYSTEM_JSON_MAX_BYTES};
use hexadob_sim::toml_input::{shorten, MAX_QUOTE_BYTES};
use nalgebra::DMatrix;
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
    // The parser's message can quote a value of the file: at most a few lines of it.
    let CareProblem { a, b, q, r } = CareProblem::from_json_str(&text).map_err(|e| {
        bad_input(format!(
            "{path}: {}",
            shorten(&e.to_string(), MAX_QUOTE_BYTES)
        ))
    })?;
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
