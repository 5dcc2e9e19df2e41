//! `hexadob simulate (--preset NAME | SCENARIO.toml) --out DIR`: runs one
//! scenario and writes its time series, metrics, scenario and figures.

use crate::atomic::write_dir_atomic;
use crate::output::write_run_files;
use crate::progress;
use crate::report::{print, sig4, summary_table};
use crate::scenario_source::{sim_error, ScenarioArgs};
use anyhow::Context as _;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `hexadob simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario.
    #[command(flatten)]
    pub source: ScenarioArgs,
    /// Output directory: written completely or not at all. An existing one is
    /// replaced when the run succeeds (only if it is empty or holds an
    /// earlier run's metrics.json).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `hexadob simulate`.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    crate::output::check_out_dir(&args.out, "metrics.json", "simulate")?;
    let loaded = args.source.load()?;
    let mut sim = loaded.simulation()?;
    let bar = progress::fraction_bar(format!("simulating {}", loaded.display_name));
    let result = sim.run(true, |f| progress::set_fraction(&bar, f));
    bar.finish_and_clear();
    let output = result.map_err(|e| sim_error(e, &loaded.origin))?;

    let mut written = Vec::new();
    write_dir_atomic(&args.out, |tmp| {
        written = write_run_files(tmp, &loaded.scenario, &output, &loaded.display_name)?;
        Ok(())
    })
    .with_context(|| format!("cannot write the results to {}", args.out.display()))?;

    let names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    let simulated_s = output.metrics.steps as f64 / loaded.scenario.controller.rate_hz;
    print(&format!(
        "{} ({}): {} s simulated\n{}wrote {}: {} ({} rows in timeseries.csv)\n",
        loaded.display_name,
        loaded.origin,
        sig4(simulated_s),
        summary_table(&output.metrics),
        args.out.display(),
        names.join(", "),
        output.samples.len(),
    ))
}
