//! `hexadob simulate (--preset NAME | SCENARIO.toml) --out DIR`: runs one
//! scenario and writes its time series, metrics, scenario and figures.

use crate::atomic::write_dir_atomic;
use crate::output::{write_run_files, RunRecorder};
use crate::progress;
use crate::report::{print, sig4, summary_table};
use crate::scenario_source::{sim_error, ScenarioArgs};
use anyhow::Context as _;
use clap::Args;
use hexadob_sim::SimError;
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
///
/// The run happens inside the output folder being built: `timeseries.csv` is
/// written row by row as the simulation goes (memory flat in the run's
/// length), then `metrics.json`, `scenario.toml` and the figures. A failed run
/// leaves nothing behind.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    crate::output::check_out_dir(&args.out, "metrics.json", "simulate")?;
    let loaded = args.source.load()?;
    let mut sim = loaded.simulation()?;
    let rotors_modelled = sim.rotors_modelled();
    let bar = progress::fraction_bar(format!("simulating {}", loaded.display_name));
    let mut written = Vec::new();
    let mut outcome = None;
    // A failure of the run itself is reported as such, not as one of writing the folder.
    let mut run_failure = None;
    let result = write_dir_atomic(&args.out, |tmp| {
        let mut recorder = RunRecorder::create(&tmp.join("timeseries.csv"), rotors_modelled)?;
        let summary = match sim.run_with(&mut recorder, |f| progress::set_fraction(&bar, f)) {
            Ok(summary) => summary,
            Err(SimError::Recording { source, .. }) => {
                return Err(anyhow::anyhow!(
                    "cannot write timeseries.csv: {}",
                    source.inner()
                ))
            }
            Err(e) => {
                run_failure = Some(sim_error(e, &loaded.origin));
                anyhow::bail!("the run failed");
            }
        };
        let (csv, figures) = recorder.finish()?;
        written.push(csv);
        written.extend(write_run_files(
            tmp,
            &loaded.scenario,
            &summary.metrics,
            &figures,
            rotors_modelled,
            &loaded.display_name,
        )?);
        outcome = Some((summary, figures.is_reduced()));
        Ok(())
    });
    bar.finish_and_clear();
    if let Some(failure) = run_failure {
        return Err(failure);
    }
    result.with_context(|| format!("cannot write the results to {}", args.out.display()))?;
    let Some((summary, reduced)) = outcome else {
        anyhow::bail!("the run produced no output");
    };

    let names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    let metrics = &summary.metrics;
    let simulated_s = metrics.steps as f64 / loaded.scenario.controller.rate_hz;
    let mut notes = String::new();
    if metrics.rejected_steps > 0 {
        notes.push_str(&format!(
            "note: the controller rejected {} of {} samples (held its last command)\n",
            metrics.rejected_steps, metrics.steps
        ));
    }
    if reduced {
        notes.push_str(&format!(
            "note: the figures show, of each of the {} recorded samples' traces, the first, \
             lowest, highest and last sample of at least {} equal buckets\n",
            summary.recorded,
            crate::trace_buffer::MIN_BUCKETS
        ));
    }
    print(&format!(
        "{} ({}): {} s simulated\n{}{notes}wrote {}: {} ({} rows in timeseries.csv)\n",
        loaded.display_name,
        loaded.origin,
        sig4(simulated_s),
        summary_table(metrics),
        args.out.display(),
        names.join(", "),
        summary.recorded,
    ))
}
