//! `hexadob reproduce [--out DIR] [--only paper|tuned] [--duration-s S]`:
//! the paper's section 5 as a report a reader can check.
//!
//! Runs the six paper presets (Cases 1–3 × hover, aggressive), the
//! torque-unit reading of eq. 13 (`paper-case3-hover` with
//! `entry = "torque"`), the four tuned presets (`tuned-case{2,3}-*`) and
//! the tuned controller on the paper's Case 3 scenario
//! (`tuned-gains-paper-case3-*`) in parallel
//! ([`hexadob_report::folder::reproduce_runs`]: nothing but wall times
//! depends on the number of threads), and writes into DIR (default `out/reproduce`, checked before
//! the runs and written as [`crate::out_dir`] describes: only files of
//! earlier hexadob runs are replaced):
//!
//! - `<run>/`: what `hexadob simulate` writes (`timeseries.csv`,
//!   `metrics.json`, `scenario.toml`, figures); for a run that diverged,
//!   `scenario.toml` and `outcome.json`;
//! - `figures/figNN.{svg,png}`: Figs. 5–18 in the paper's layout
//!   (`tuned-figNN` for the tuned design), and `figures/bode-{paper,tuned}`:
//!   G(s) of eq. 29 and the loop's |S|, |T| per axis;
//! - `report.md`, `report.html` (self-contained) and `claims.json`.
//!
//! A divergence is a result (reported, with its time and reason), not a
//! failure of the command.

use crate::exit::bad_input;
use crate::out_dir::{print_summary, OutputDir};
use crate::progress;
use crate::scenario_source::sim_error;
use anyhow::{anyhow, Context as _};
use clap::{Args, ValueEnum};
use hexadob_report::folder::reproduce_runs::{self, jobs, ReproduceError};
use hexadob_study::campaign::Half;
use indicatif::ProgressBar;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

/// Which half of the report to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Only {
    /// The paper's literal design: Cases 1–3 and the torque-unit reading.
    Paper,
    /// The tuned design: `tuned-case{2,3}-{hover,aggressive}` and
    /// `tuned-gains-paper-case3-{hover,aggressive}`.
    Tuned,
}

/// Arguments of `hexadob reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder, checked before the runs. A new one appears complete or
    /// not at all; in an existing one only files an earlier hexadob run wrote
    /// (listed in its .hexadob-manifest.json, unchanged) are replaced, and
    /// any other content makes the command refuse (see --force).
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Write into DIR even though it holds files hexadob did not write: they
    /// are kept untouched, and only hexadob's own files are replaced or
    /// removed. A file that is not hexadob's is never overwritten: if the run
    /// would write one of the same name, the command refuses.
    #[arg(long)]
    pub force: bool,
    /// Run one half only: the paper's literal design or the tuned design.
    #[arg(long, value_enum, value_name = "HALF")]
    pub only: Option<Only>,
    /// For quick looks and tests: run every scenario for SECONDS instead of
    /// its own duration (the ultimate-bound window scales with it). The
    /// report then does not reproduce the paper's numbers.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
}

/// One progress bar over every task, each reporting its own fraction done.
struct Progress {
    bar: ProgressBar,
    parts: Vec<AtomicU64>,
}

impl Progress {
    fn new(tasks: usize) -> Self {
        Progress {
            bar: progress::fraction_bar(format!("reproducing section 5 ({tasks} tasks)")),
            parts: (0..tasks).map(|_| AtomicU64::new(0f64.to_bits())).collect(),
        }
    }

    fn set(&self, task: usize, fraction: f64) {
        if let Some(p) = self.parts.get(task) {
            p.store(fraction.to_bits(), Ordering::Relaxed);
        }
        let sum: f64 = self
            .parts
            .iter()
            .map(|p| f64::from_bits(p.load(Ordering::Relaxed)))
            .sum();
        progress::set_fraction(&self.bar, sum / self.parts.len().max(1) as f64);
    }
}

/// Runs `hexadob reproduce`.
pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    if let Some(d) = args.duration_s {
        if !(d.is_finite() && d > 0.0) {
            return Err(bad_input(format!(
                "--duration-s {}: must be a positive number of seconds",
                hexadob_design::error::fmt_num(d)
            )));
        }
    }
    let halves: Vec<Half> = match args.only {
        None => vec![Half::Paper, Half::Tuned],
        Some(Only::Paper) => vec![Half::Paper],
        Some(Only::Tuned) => vec![Half::Tuned],
    };
    let jobs = jobs(&halves, args.duration_s).map_err(cli_error)?;
    let out = OutputDir::prepare(&args.out, "reproduce", args.force)?;
    let progress = Progress::new(jobs.len() + 1);

    let summary = reproduce_runs::reproduce(
        &halves,
        &jobs,
        args.duration_s,
        out.staging(),
        &|task, f| progress.set(task, f),
    )
    .map_err(cli_error)
    .and_then(|summary| out.commit().map(|_| summary))
    .with_context(|| format!("cannot write the report to {}", args.out.display()));
    progress.bar.finish_and_clear();
    let summary = summary?;

    print_summary(
        &args.out,
        &format!(
        "{summary}wrote {dir}: report.md, report.html, claims.json, figures/, one folder per run\n",
        dir = args.out.display(),
    ),
    )
}

/// A library error as the CLI's: a simulator error sorted into a failed run
/// or bad input ([`sim_error`]), anything else a failed run.
fn cli_error(e: ReproduceError) -> anyhow::Error {
    match e {
        ReproduceError::Sim { name, source } => sim_error(source, &format!("run {name}")),
        ReproduceError::Recording { path, source } => {
            anyhow!("cannot write {}: {}", path.display(), source.inner())
        }
        other => anyhow::Error::new(other),
    }
}
