//! `hexadob reproduce [--out DIR] [--only paper|tuned] [--duration-s S]`:
//! the paper's section 5 as a report a reader can check.
//!
//! Runs the six paper presets (Cases 1–3 × hover, aggressive), the
//! torque-unit reading of eq. 13 (`paper-case3-hover` with
//! `entry = "torque"`), the four tuned presets (`tuned-case{2,3}-*`) and
//! the tuned controller on the paper's Case 3 scenario
//! (`tuned-gains-paper-case3-*`) in parallel (rayon; each run is independent and deterministic, results are
//! collected in list order, so nothing but wall times depends on the number
//! of threads), and writes into DIR (default `out/reproduce`, checked before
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
use hexadob_design::robustness::L1Settings;
use hexadob_report::folder::figure_files::write_figure;
use hexadob_report::folder::reproduce_files::{
    write_diverged_run, write_paper_figures, write_report, FinishedRun,
};
use hexadob_report::folder::run_files::{write_run_files, RunRecorder};
use hexadob_report::reproduce::bode::bode_figures;
use hexadob_report::reproduce::{runs_wall_text, terminal_summary, ReportInput, RunRecord};
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::{Scenario, SimError, Simulation};
use hexadob_study::campaign;
use hexadob_study::campaign::Half;
use hexadob_study::claims::{self, Claim, Outcome, RunFacts};
use hexadob_study::vs_w::{has_external_disturbance, w_scale, VsWAccumulator};
use indicatif::ProgressBar;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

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

/// One run to make.
#[derive(Debug, Clone)]
struct Job {
    half: Half,
    name: String,
    scenario: Scenario,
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
    let jobs = jobs(&halves, args.duration_s)?;
    let out = OutputDir::prepare(&args.out, "reproduce", args.force)?;
    let progress = Progress::new(jobs.len() + 1);
    let threads = rayon::current_num_threads();

    let summary = (|| {
        let tmp = out.staging();
        let runs_started = Instant::now();
        let done: Vec<FinishedRun> = jobs
            .par_iter()
            .enumerate()
            .map(|(i, job)| run_job(job, tmp, &progress, i))
            .collect::<anyhow::Result<_>>()?;
        let runs_wall_s = runs_started.elapsed().as_secs_f64();

        let figures =
            write_paper_figures(&halves, &done, tmp, &|f| progress.set(jobs.len(), 0.9 * f))?;
        let records: Vec<RunRecord> = done.iter().map(|d| d.record.clone()).collect();
        for bode in bode_figures(&records) {
            write_figure(&bode.figure, &tmp.join("figures").join(&bode.stem))?;
        }
        let facts: Vec<RunFacts> = records.iter().map(|r| r.facts.clone()).collect();
        let claims_by_half: Vec<(Half, Vec<Claim>)> = halves
            .iter()
            .map(|&h| (h, claims::evaluate(h, &facts)))
            .collect();
        let input = ReportInput {
            runs: &records,
            halves: &halves,
            figures: &figures,
            claims: &claims_by_half,
            duration_override_s: args.duration_s,
            threads,
            runs_wall_s,
        };
        write_report(tmp, &input)?;
        progress.set(jobs.len(), 1.0);
        anyhow::Ok(format!(
            "{}{}, as report.md states.\n",
            terminal_summary(&records, &claims_by_half, figures.len()),
            runs_wall_text(&input)
        ))
    })()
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

/// The runs of `halves`, in report order: the campaign of section 5
/// ([`hexadob_study::campaign()`]).
fn jobs(halves: &[Half], duration_s: Option<f64>) -> anyhow::Result<Vec<Job>> {
    let runs = campaign(halves, duration_s).context("cannot build the runs of section 5")?;
    Ok(runs
        .into_iter()
        .map(|run| Job {
            half: run.id.half(),
            name: run.name(),
            scenario: run.scenario,
        })
        .collect())
}

/// Runs one job and writes its folder into `dir`: the time series streamed
/// to `timeseries.csv` as the run goes, Δ̂ against w accumulated alongside.
fn run_job(job: &Job, dir: &Path, progress: &Progress, task: usize) -> anyhow::Result<FinishedRun> {
    let origin = format!("run {}", job.name);
    let mut sim = Simulation::new(&job.scenario, &[]).map_err(|e| sim_error(e, &origin))?;
    let design = sim.design().clone();
    let v_true = sim.v_true();
    let rotors_modelled = sim.rotors_modelled();
    let delta_g = (job.scenario.controller.kind == ControllerKind::LqrDob).then(|| {
        design
            .delta_g(&L1Settings::default())
            .map_err(|e| e.to_string())
    });
    let run_dir = dir.join(&job.name);
    std::fs::create_dir(&run_dir)
        .with_context(|| format!("cannot create {}", run_dir.display()))?;
    let mut vs_w = has_external_disturbance(&job.scenario)
        .then(|| VsWAccumulator::new(w_scale(&job.scenario, &v_true)));
    let csv_path = run_dir.join("timeseries.csv");
    let mut recorder = RunRecorder::create(&csv_path, rotors_modelled)?.with_observer(|s| {
        if let Some(acc) = vs_w.as_mut() {
            acc.add(s);
        }
    });
    let result = sim.run_with(&mut recorder, |f| progress.set(task, 0.3 * f));
    let (outcome, figures) = match result {
        Ok(summary) => {
            let (_, figures) = recorder.finish()?;
            write_run_files(
                &run_dir,
                &job.scenario,
                &summary.metrics,
                &figures,
                rotors_modelled,
                &job.name,
            )?;
            (
                Outcome::Completed {
                    metrics: summary.metrics,
                    vs_w: vs_w.and_then(VsWAccumulator::finish),
                },
                Some(figures),
            )
        }
        Err(SimError::Diverged { t_s, reason }) => {
            // A diverged run's folder holds its scenario and outcome only.
            drop(recorder);
            std::fs::remove_file(&csv_path)
                .with_context(|| format!("cannot remove {}", csv_path.display()))?;
            write_diverged_run(&run_dir, &job.name, &job.scenario, t_s, &reason)?;
            (Outcome::Diverged { t_s, reason }, None)
        }
        Err(SimError::Recording { source, .. }) => {
            return Err(anyhow!(
                "cannot write {}: {}",
                csv_path.display(),
                source.inner()
            ))
        }
        Err(e) => return Err(sim_error(e, &origin)),
    };
    progress.set(task, 1.0);
    Ok(FinishedRun {
        record: RunRecord {
            half: job.half,
            facts: RunFacts {
                name: job.name.clone(),
                scenario: job.scenario.clone(),
                outcome,
            },
            design,
            v_true,
            delta_g,
        },
        figures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_sim::Entry;
    use hexadob_study::TORQUE_RUN;

    #[test]
    fn paper_jobs_are_the_six_presets_and_the_torque_run() {
        let jobs = jobs(&[Half::Paper], Some(2.0)).unwrap();
        let names: Vec<&str> = jobs.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "paper-case1-hover",
                "paper-case1-aggressive",
                "paper-case2-hover",
                "paper-case2-aggressive",
                "paper-case3-hover",
                "paper-case3-aggressive",
                TORQUE_RUN
            ]
        );
        assert!(jobs.iter().all(|j| j.scenario.simulation.duration_s == 2.0));
        assert_eq!(jobs[6].scenario.disturbance.entry, Entry::Torque);
        assert_eq!(jobs[4].scenario.disturbance.entry, Entry::Input);
    }
}
