//! What `hexadob lqr` prints of a CARE solution (eq. 21) and its LQR gain
//! (eq. 23): S, K = R⁻¹BᵀS, the closed-loop poles of A − BK (eq. 24), the
//! relative residual and the iteration count, as text or as one JSON object.

use hexadob_design::riccati::CareSolution;
use nalgebra::DMatrix;
use serde_json::json;
use std::fmt::Write as _;

/// The rows of `m`.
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

/// What `hexadob lqr` prints: S, K, the closed-loop poles, the relative
/// residual, the iterations and the solver's notes.
pub fn text(sol: &CareSolution) -> String {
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

/// What `hexadob lqr --json` prints: `s`, `k`, `closed_loop_poles` (list of
/// `[re, im]`), `relative_residual`, `iterations` and the solver's details.
pub fn json(sol: &CareSolution) -> serde_json::Value {
    let d = &sol.diagnostics;
    let poles: Vec<[f64; 2]> = sol.closed_loop_poles.iter().map(|p| [p.re, p.im]).collect();
    json!({
        "s": rows(&sol.s),
        "k": rows(&sol.k),
        "closed_loop_poles": poles,
        "relative_residual": d.relative_residual,
        "iterations": d.iterations,
        "sign_iterations": d.sign_iterations,
        "newton_iterations": d.newton_iterations,
        "refinement": format!("{:?}", d.refinement),
        "notes": d.notes,
    })
}
