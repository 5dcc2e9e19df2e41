//! `hexadob design [--preset NAME | --config FILE] [--json]`: the LQR design
//! (eqs. 20–24) of a scenario's controller on its nominal vehicle, and the
//! robustness figure δ_G of Theorem 9 for its observer bandwidths.

use crate::exit::bad_input;
use crate::input_file::{read_text_capped, SCENARIO_TOML_MAX_BYTES};
use crate::presets;
use crate::report::print;
use clap::Args;
use hexadob_design::error::fmt_num;
use hexadob_design::lqr::{design_attitude_lqr, InputUnits};
use hexadob_design::riccati::CareSettings;
use hexadob_design::robustness::{delta_g, L1Settings};
use hexadob_design::DesignError;
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::Scenario;
use nalgebra::{SMatrix, Vector3};
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `hexadob design`.
#[derive(Debug, Args)]
#[group(required = true, multiple = false, id = "source")]
pub struct DesignSource {
    /// Use a built-in scenario (list them with `hexadob presets`).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// A scenario file (TOML) whose `[vehicle]` and `[controller]` are designed.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// Arguments of `hexadob design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Where the vehicle and weights come from.
    #[command(flatten)]
    pub source: DesignSource,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn load(source: &DesignSource) -> anyhow::Result<(Scenario, String)> {
    match (&source.preset, &source.config) {
        (Some(name), _) => Ok((presets::scenario(name)?, format!("preset {name}"))),
        (None, Some(path)) => {
            let text = read_text_capped(path, SCENARIO_TOML_MAX_BYTES)
                .map_err(|e| bad_input(format!("cannot read {}: {e}", path.display())))?;
            let scenario = Scenario::from_toml_str(&text)
                .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
            Ok((scenario, path.display().to_string()))
        }
        (None, None) => Err(bad_input("give --preset NAME or --config FILE")),
    }
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Runs `hexadob design`.
pub fn run(args: &DesignArgs) -> anyhow::Result<()> {
    let (scenario, origin) = load(&args.source)?;
    let c = &scenario.controller;
    if c.kind == ControllerKind::Pid {
        return Err(bad_input(format!(
            "{origin}: controller.kind = \"pid\" has no Riccati design; design computes the LQR \
             of eqs. 20-23 (kind = \"lqr\" or \"lqr+dob\")"
        )));
    }
    let v_nominal = scenario.vehicle.v_diag();
    let q = SMatrix::<f64, 9, 9>::from_diagonal(&c.q_diag.into());
    let r = SMatrix::<f64, 3, 3>::from_diagonal(&c.r_diag.into());
    let lqr = design_attitude_lqr(
        &v_nominal,
        &q,
        &r,
        InputUnits::RotorSpeedSquared,
        &CareSettings::default(),
    )
    .map_err(|e| bad_input(format!("{origin}: {e}")))?;
    let g = Vector3::from(c.observer_bandwidth_rad_s);
    let a_h = lqr.closed_loop_matrix();
    let dg = delta_g(&a_h, &lqr.b, &g, &L1Settings::default()).map_err(|e| match e {
        // Bandwidths δ_G cannot be computed for are the scenario's.
        DesignError::TooStiff { .. } | DesignError::InvalidParameter { .. } => bad_input(format!(
            "{origin}: delta_G for controller.observer_bandwidth_rad_s = [{}]: {e}",
            c.observer_bandwidth_rad_s.map(fmt_num).join(", ")
        )),
        _ => anyhow::anyhow!("{origin}: delta_G: {e}"),
    })?;
    let poles: Vec<[f64; 2]> = lqr.closed_loop_poles.iter().map(|p| [p.re, p.im]).collect();

    if args.json {
        let out = json!({
            "scenario": scenario.name,
            "v_nominal": [v_nominal[0], v_nominal[1], v_nominal[2]],
            "k": rows(&lqr.k),
            "s": rows(&lqr.s),
            "closed_loop_poles": poles,
            "care_relative_residual": lqr.diagnostics.relative_residual,
            "care_iterations": lqr.diagnostics.iterations,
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
            let row: Vec<String> = (0..9).map(|j| format!("{:11.4e}", lqr.k[(i, j)])).collect();
            writeln!(t, "  {}", row.join(" "))?;
        }
        writeln!(t, "closed-loop poles of A - BK (eq. 24):")?;
        for p in &poles {
            writeln!(t, "  {:12.5e} {:+12.5e}i rad/s", p[0], p[1])?;
        }
        writeln!(
            t,
            "CARE relative residual {:.3e} ({} iterations)",
            lqr.diagnostics.relative_residual, lqr.diagnostics.iterations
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
