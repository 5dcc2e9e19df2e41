//! `hexadob simulate (--preset NAME | SCENARIO.toml) [--out DIR] [--force]`:
//! runs one scenario and writes its time series, metrics, scenario and
//! figures, with a copy of each disturbance series file in `series/`, to DIR
//! (default `out/<scenario name>`).

use crate::out_dir::{print_summary, OutputDir};
use crate::progress;
use crate::scenario_source::{self, plain_file_name, write_copies, ScenarioArgs};
use anyhow::Context as _;
use clap::Args;
use hexadob_report::folder::run_files::{write_run_files, RunRecorder};
use hexadob_report::terminal::{sig4, summary_table};
use hexadob_sim::SimError;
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
/// The run happens inside the output folder being built: `timeseries.csv` is
/// written row by row as the simulation goes (memory flat in the run's
/// length), then `metrics.json`, `scenario.toml`, the series copies and the
/// figures. A failed run leaves nothing behind.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let loaded = args.source.load()?;
    let out_path = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&loaded.display_name));
    let out_path = out_path.as_path();
    let out = OutputDir::prepare(out_path, "simulate", args.force)?;
    let mut sim = scenario_source::simulation(&loaded)?;
    let rotors_modelled = sim.rotors_modelled();
    let bar = progress::fraction_bar(format!("simulating {}", loaded.display_name));
    let dir = out.staging();
    let mut recorder = RunRecorder::create(&dir.join("timeseries.csv"), rotors_modelled)
        .with_context(|| format!("cannot write the results to {}", out_path.display()))?;
    let result = sim.run_with(&mut recorder, |f| progress::set_fraction(&bar, f));
    bar.finish_and_clear();
    let summary = match result {
        Ok(summary) => summary,
        Err(SimError::Recording { source, .. }) => {
            return Err(anyhow::anyhow!(
                "cannot write the results to {}: cannot write timeseries.csv: {}",
                out_path.display(),
                source.inner()
            ))
        }
        Err(e) => return Err(scenario_source::run_error(&loaded, e)),
    };

    let (scenario, copies) = loaded.for_run_folder();
    let (written, reduced) = (|| {
        let (csv, figures) = recorder.finish()?;
        let mut written = vec![csv];
        written.extend(write_run_files(
            dir,
            &scenario,
            &summary.metrics,
            &figures,
            rotors_modelled,
            &loaded.display_name,
        )?);
        write_copies(dir, &copies)?;
        anyhow::Ok((written, figures.is_reduced()))
    })()
    .with_context(|| format!("cannot write the results to {}", out_path.display()))?;
    out.commit()
        .with_context(|| format!("cannot write the results to {}", out_path.display()))?;

    let mut names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    if !copies.is_empty() {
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
