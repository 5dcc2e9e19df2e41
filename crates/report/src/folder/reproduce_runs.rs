//! The runs of `hexadob reproduce` and the report assembled from them, written
//! into the output folder being built (the command's staging folder).
//!
//! [`jobs`] lists the campaign of section 5
//! ([`hexadob_study::campaign()`]); [`reproduce`] runs every job in parallel
//! (rayon; each run is independent and deterministic, results are collected
//! in list order, so nothing but wall times depends on the number of
//! threads), writing each run's folder as it goes ([`run_job`]: the time
//! series streamed to `timeseries.csv`, Δ̂ against w accumulated alongside;
//! for a run that diverged, `scenario.toml` and `outcome.json`), then draws
//! the paper's figures and the Bode figures (G(s) of eq. 29 and the loop's
//! |S|, |T| per axis), evaluates the claims of each half and writes the
//! report ([`super::reproduce_files`]). It returns the terminal summary as
//! text: nothing here prints.

use super::figure_files::{write_figure, WriteFigureError};
use super::reproduce_files::{
    write_diverged_run, write_paper_figures, write_report, FinishedRun, ReproduceFilesError,
};
use super::run_files::{write_run_files, RunFilesError, RunRecorder};
use crate::reproduce::bode::bode_figures;
use crate::reproduce::{runs_wall_text, terminal_summary, ReportInput, RunRecord};
use hexadob_design::robustness::L1Settings;
use hexadob_sim::run::SinkError;
use hexadob_sim::scenario::ControllerKind;
use hexadob_sim::{Scenario, SimError, Simulation};
use hexadob_study::campaign::{campaign, Half};
use hexadob_study::claims::{self, Claim, Outcome, RunFacts};
use hexadob_study::vs_w::{has_external_disturbance, w_scale, VsWAccumulator};
use hexadob_study::PresetError;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why `reproduce` could not run or write its report.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// The campaign of section 5 cannot be built.
    #[error("cannot build the runs of section 5")]
    Campaign(#[source] PresetError),
    /// The simulator refused the run `name` or failed during it (a
    /// divergence is not an error: it is an outcome).
    #[error("run {name}")]
    Sim {
        /// The run.
        name: String,
        /// What the simulator said.
        #[source]
        source: SimError,
    },
    /// The run's `timeseries.csv` could not be written while it ran.
    #[error("cannot write {}", path.display())]
    Recording {
        /// The file.
        path: PathBuf,
        /// The sink's error.
        #[source]
        source: SinkError,
    },
    /// A run's folder cannot be created.
    #[error("cannot create {}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The partial `timeseries.csv` of a run that diverged cannot be removed.
    #[error("cannot remove {}", path.display())]
    RemoveCsv {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A completed run's files cannot be written.
    #[error(transparent)]
    RunFiles(#[from] RunFilesError),
    /// A figure, the report or a diverged run's files cannot be written.
    #[error(transparent)]
    Files(#[from] ReproduceFilesError),
    /// A Bode figure cannot be drawn or written.
    #[error(transparent)]
    Figure(#[from] WriteFigureError),
}

/// One run to make.
#[derive(Debug, Clone)]
pub struct Job {
    /// The half of the report it belongs to.
    pub half: Half,
    /// Its name, also its folder's.
    pub name: String,
    /// What to run.
    pub scenario: Scenario,
}

/// The runs of `halves`, in report order: the campaign of section 5
/// ([`hexadob_study::campaign()`]), each run `duration_s` long when given.
pub fn jobs(halves: &[Half], duration_s: Option<f64>) -> Result<Vec<Job>, ReproduceError> {
    let runs = campaign(halves, duration_s).map_err(ReproduceError::Campaign)?;
    Ok(runs
        .into_iter()
        .map(|run| Job {
            half: run.id.half(),
            name: run.name(),
            scenario: run.scenario,
        })
        .collect())
}

/// Runs `jobs` of `halves` into `dir` (one folder per run), then writes the
/// figures and the report there; returns the terminal summary. Progress goes
/// to `on_progress(task, fraction)`: task `i < jobs.len()` is job `i`, task
/// `jobs.len()` the figures and the report. `duration_override_s` is what
/// the report says of a shortened run.
pub fn reproduce(
    halves: &[Half],
    jobs: &[Job],
    duration_override_s: Option<f64>,
    dir: &Path,
    on_progress: &(dyn Fn(usize, f64) + Sync),
) -> Result<String, ReproduceError> {
    let threads = rayon::current_num_threads();
    let runs_started = Instant::now();
    let done: Vec<FinishedRun> = jobs
        .par_iter()
        .enumerate()
        .map(|(i, job)| run_job(job, dir, &|f| on_progress(i, f)))
        .collect::<Result<_, _>>()?;
    let runs_wall_s = runs_started.elapsed().as_secs_f64();

    let report_task = jobs.len();
    let figures = write_paper_figures(halves, &done, dir, &|f| on_progress(report_task, 0.9 * f))?;
    let records: Vec<RunRecord> = done.iter().map(|d| d.record.clone()).collect();
    for bode in bode_figures(&records) {
        write_figure(&bode.figure, &dir.join("figures").join(&bode.stem))?;
    }
    let facts: Vec<RunFacts> = records.iter().map(|r| r.facts.clone()).collect();
    let claims_by_half: Vec<(Half, Vec<Claim>)> = halves
        .iter()
        .map(|&h| (h, claims::evaluate(h, &facts)))
        .collect();
    let input = ReportInput {
        runs: &records,
        halves,
        figures: &figures,
        claims: &claims_by_half,
        duration_override_s,
        threads,
        runs_wall_s,
    };
    write_report(dir, &input)?;
    on_progress(report_task, 1.0);
    Ok(format!(
        "{}{}, as report.md states.\n",
        terminal_summary(&records, &claims_by_half, figures.len()),
        runs_wall_text(&input)
    ))
}

/// Runs one job and writes its folder into `dir`: the time series streamed
/// to `timeseries.csv` as the run goes, Δ̂ against w accumulated alongside;
/// `on_progress(fraction)` as it goes.
pub fn run_job(
    job: &Job,
    dir: &Path,
    on_progress: &(dyn Fn(f64) + Sync),
) -> Result<FinishedRun, ReproduceError> {
    let sim_error = |source| ReproduceError::Sim {
        name: job.name.clone(),
        source,
    };
    let mut sim = Simulation::new(&job.scenario, &[]).map_err(sim_error)?;
    let design = sim.design().clone();
    let v_true = sim.v_true();
    let rotors_modelled = sim.rotors_modelled();
    let delta_g = (job.scenario.controller.kind == ControllerKind::LqrDob).then(|| {
        design
            .delta_g(&L1Settings::default())
            .map_err(|e| e.to_string())
    });
    let run_dir = dir.join(&job.name);
    std::fs::create_dir(&run_dir).map_err(|source| ReproduceError::CreateDir {
        path: run_dir.clone(),
        source,
    })?;
    let mut vs_w = has_external_disturbance(&job.scenario)
        .then(|| VsWAccumulator::new(w_scale(&job.scenario, &v_true)));
    let csv_path = run_dir.join("timeseries.csv");
    let mut recorder = RunRecorder::create(&csv_path, sim.rotor_count())?.with_observer(|s| {
        if let Some(acc) = vs_w.as_mut() {
            acc.add(s);
        }
    });
    let result = sim.run_with(&mut recorder, |f| on_progress(0.3 * f));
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
            std::fs::remove_file(&csv_path).map_err(|source| ReproduceError::RemoveCsv {
                path: csv_path.clone(),
                source,
            })?;
            write_diverged_run(&run_dir, &job.name, &job.scenario, t_s, &reason)?;
            (Outcome::Diverged { t_s, reason }, None)
        }
        Err(SimError::Recording { source, .. }) => {
            return Err(ReproduceError::Recording {
                path: csv_path,
                source,
            })
        }
        Err(e) => return Err(sim_error(e)),
    };
    on_progress(1.0);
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
