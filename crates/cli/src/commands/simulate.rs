//! `hexadob simulate (--preset NAME | SCENARIO.toml) [--out DIR] [--force]`:
//! runs one scenario and writes its time series, metrics, scenario and
//! figures, with a copy of each disturbance series file in `series/`, to DIR
//! (default `out/<scenario name>`).

use crate::out_dir::{print_summary, OutputDir};
use crate::progress;
use crate::scenario_source::{self, plain_file_name, ScenarioArgs};
use anyhow::Context as _;
use clap::Args;
use hexadob_report::folder::simulate_run::{simulate_into, SimulateError, SimulatedRun};
use hexadob_report::terminal::{sig4, summary_table};
use std::path::{Path, PathBuf};

/// Arguments of `hexadob simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario.
    #[command(flatten)]
    pub source: ScenarioArgs,
    /// Output folder (default `out/<scenario name>`: the scenario's `name`,
    /// else the preset's name or the file's stem), checked before the run. A
    /// new one appears complete or not at all; in an existing one only files
    /// an earlier hexadob run wrote (listed in its .hexadob-manifest.json,
    /// unchanged) are replaced, and any other content makes the command
    /// refuse (see --force).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into DIR even though it holds files hexadob did not write: they
    /// are kept untouched, and only hexadob's own files are replaced or
    /// removed. A file that is not hexadob's is never overwritten: if the run
    /// would write one of the same name, the command refuses.
    #[arg(long)]
    pub force: bool,
}

/// Runs `hexadob simulate`.
///
/// The run happens inside the output folder being built
/// ([`hexadob_report::folder::simulate_run`]): `timeseries.csv` is written
/// row by row as the simulation goes (memory flat in the run's length), then
/// `metrics.json`, `scenario.toml`, the series copies and the figures. A failed run leaves nothing behind.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let loaded = args.source.load()?;
    let out_path = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&loaded.display_name));
    let out_path = out_path.as_path();
    let out = OutputDir::prepare(out_path, "simulate", args.force)?;
    let sim = scenario_source::simulation(&loaded)?;
    let bar = progress::fraction_bar(format!("simulating {}", loaded.display_name));
    let result = simulate_into(&loaded, sim, out.staging(), &|f| {
        progress::set_fraction(&bar, f)
    });
    bar.finish_and_clear();
    let results_to = || format!("cannot write the results to {}", out_path.display());
    let SimulatedRun {
        summary,
        written,
        reduced,
        has_series,
    } = match result {
        Ok(run) => run,
        Err(SimulateError::Sim(e)) => return Err(scenario_source::run_error(&loaded, e)),
        Err(SimulateError::Recording(source)) => {
            return Err(anyhow::anyhow!(
                "{}: cannot write timeseries.csv: {}",
                results_to(),
                source.inner()
            ))
        }
        Err(other) => return Err(anyhow::Error::new(other).context(results_to())),
    };
    out.commit().with_context(results_to)?;

    let mut names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    if has_series {
        names.push("series/".to_owned());
    }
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
            hexadob_report::trace_buffer::MIN_BUCKETS
        ));
    }
    print_summary(
        out_path,
        &format!(
            "{} ({}): {} s simulated\n{}{notes}wrote {}: {} ({} rows in timeseries.csv)\n",
            loaded.display_name,
            loaded.origin,
            sig4(simulated_s),
            summary_table(metrics),
            out_path.display(),
            names.join(", "),
            summary.recorded,
        ),
    )
}

/// The default output folder of a run: `out/<name>`, the name made a plain
/// file name (so that it stays a folder inside `out/`).
fn default_out(name: &str) -> PathBuf {
    Path::new("out").join(plain_file_name(name, "scenario"))
}
