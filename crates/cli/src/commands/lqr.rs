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
use hexadob_design::riccati::{solve_care, CareSettings};
use hexadob_design::DesignError;
use hexadob_report::care_summary;
use hexadob_report::folder::input::{read_text_capped, SYSTEM_JSON_MAX_BYTES};
use hexadob_sim::toml_input::{shorten, MAX_QUOTE_BYTES};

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
        let out = care_summary::json(&sol);
        print(&format!("{}\n", serde_json::to_string_pretty(&out)?))
    } else {
        print(&care_summary::text(&sol))
    }
}
