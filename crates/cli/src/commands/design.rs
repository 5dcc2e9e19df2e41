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
use hexadob_report::design_summary::LqrReport;
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::{ControllerDesign, SimError};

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
    let report = LqrReport {
        scenario,
        origin,
        design: &design,
        s: &s,
        residual,
        iterations,
        delta_g: &dg,
    };
    if args.json {
        print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&report.json())?
        ))
    } else {
        print(&report.text())
    }
}
