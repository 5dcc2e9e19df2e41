//! `hexadob design (--preset NAME | SCENARIO.toml) [--json]`: the LQR design
//! (eqs. 20–24) of a scenario's controller on its nominal vehicle, and the
//! robustness figure δ_G of Theorem 9 for its observer bandwidths.

use crate::exit::{bad_input, bad_input_error};
use crate::scenario_source::ScenarioArgs;
use crate::stdout::print;
use clap::Args;
use hexadob_design::error::fmt_num;
use hexadob_design::robustness::L1Settings;
use hexadob_design::DesignError;
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::{ControllerDesign, SimError};
use nalgebra::SMatrix;
use serde_json::json;
use std::fmt::Write as _;

/// Arguments of `hexadob design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// The scenario whose `[vehicle]` and `[controller]` are designed.
    #[command(flatten)]
    pub source: ScenarioArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Runs `hexadob design`.
pub fn run(args: &DesignArgs) -> anyhow::Result<()> {
    let loaded = args.source.load()?;
    let (scenario, origin) = (&loaded.scenario, &loaded.origin);
    let c = &scenario.controller;
    if c.kind == ControllerKind::Pid {
        return Err(bad_input(format!(
            "{origin}: controller.kind = \"pid\" has no Riccati design; design computes the LQR \
             of eqs. 20-23 (kind = \"lqr\" or \"lqr+dob\")"
        )));
    }
    let design = ControllerDesign::for_scenario(scenario).map_err(|e| match e {
        SimError::Design { source } => bad_input_error(source).context(origin.clone()),
        other => anyhow::Error::new(other).context(origin.clone()),
    })?;
    let v_nominal = design.v_nominal;
    let dg = design
        .delta_g(&L1Settings::default())
        .map_err(|e| match e {
            // Bandwidths δ_G cannot be computed for are the scenario's.
            DesignError::TooStiff { .. } | DesignError::InvalidParameter { .. } => {
                bad_input(format!(
                    "{origin}: delta_G for controller.observer_bandwidth_rad_s = [{}]: {e}",
                    c.observer_bandwidth_rad_s.map(fmt_num).join(", ")
                ))
            }
            _ => anyhow::anyhow!("{origin}: delta_G: {e}"),
        })?;
    // An LQR design always has S, its residual and iteration count.
    let (Some(s), Some(residual), Some(iterations)) = (
        design.s,
        design.care_relative_residual,
        design.care_iterations,
    ) else {
        return Err(anyhow::anyhow!(
            "{origin}: the LQR design has no CARE solution"
        ));
    };
    let poles: Vec<[f64; 2]> = design
        .closed_loop_poles
        .iter()
        .map(|p| [p.re, p.im])
        .collect();

    if args.json {
        let out = json!({
            "scenario": scenario.name,
            "v_nominal": [v_nominal[0], v_nominal[1], v_nominal[2]],
            "k": rows(&design.k),
            "s": rows(&s),
            "closed_loop_poles": poles,
            "care_relative_residual": residual,
            "care_iterations": iterations,
            "observer_bandwidth_rad_s": c.observer_bandwidth_rad_s,
            "delta_g": dg.value,
            "delta_g_error_estimate": dg.error_estimate,
            "delta_g_row_norms": dg.row_norms,
            "delta_g_converged": dg.converged,
        });
        print(&format!("{}\n", serde_json::to_string_pretty(&out)?))
    } else {
        let mut t = String::new();
        writeln!(t, "LQR design of {origin} (eqs. 20-24)")?;
        writeln!(
            t,
            "V^N (eq. 11)        = {:.6e}, {:.6e}, {:.6e}",
            v_nominal[0], v_nominal[1], v_nominal[2]
        )?;
        writeln!(t, "K (eq. 23), u = -K x, columns x1(3) x2(3) x3(3):")?;
        for i in 0..3 {
            let row: Vec<String> = (0..9)
                .map(|j| format!("{:11.4e}", design.k[(i, j)]))
                .collect();
            writeln!(t, "  {}", row.join(" "))?;
        }
        writeln!(t, "closed-loop poles of A - BK (eq. 24):")?;
        for p in &poles {
            writeln!(t, "  {:12.5e} {:+12.5e}i rad/s", p[0], p[1])?;
        }
        writeln!(
            t,
            "CARE relative residual {:.3e} ({} iterations)",
            residual, iterations
        )?;
        writeln!(
            t,
            "observer bandwidths g = {:?} rad/s; delta_G (Theorem 9) = {:.6e} (+/- {:.1e}){}",
            c.observer_bandwidth_rad_s,
            dg.value,
            dg.error_estimate,
            if dg.converged {
                ""
            } else {
                " (not converged to the requested accuracy)"
            }
        )?;
        print(&t)
    }
}
