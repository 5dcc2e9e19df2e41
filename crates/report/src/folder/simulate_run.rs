//! One scenario run into the output folder being built (the files of
//! `hexadob simulate`): `timeseries.csv` written row by row as the
//! simulation goes (memory flat in the run's length, [`RunRecorder`]), then
//! `metrics.json`, `scenario.toml` and the figures ([`write_run_files`]) and
//! the copies of its disturbance series files in `series/`
//! ([`ScenarioFiles::for_run_folder`]). Nothing here prints.

use super::run_files::{write_run_files, RunFilesError, RunRecorder};
use super::scenario_files::{write_copies, CopyError, ScenarioFiles};
use hexadob_sim::run::{RunSummary, SinkError};
use hexadob_sim::{SimError, Simulation};
use std::path::{Path, PathBuf};

/// Why a run could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The simulator failed during the run (a divergence, rejected samples).
    #[error("the run failed")]
    Sim(#[source] SimError),
    /// `timeseries.csv` could not be written while the run went.
    #[error("cannot write timeseries.csv")]
    Recording(#[source] SinkError),
    /// A file of the run cannot be created or written.
    #[error(transparent)]
    RunFiles(#[from] RunFilesError),
    /// A series copy cannot be written.
    #[error(transparent)]
    Copies(#[from] CopyError),
}

/// What [`simulate_into`] made and wrote.
#[derive(Debug)]
pub struct SimulatedRun {
    /// The run's summary (metrics, samples recorded).
    pub summary: RunSummary,
    /// The files written into the folder, `timeseries.csv` first (the series
    /// copies, in `series/`, not included).
    pub written: Vec<PathBuf>,
    /// Whether the figures show the traces reduced to buckets
    /// ([`crate::TraceBuffer::is_reduced`]).
    pub reduced: bool,
    /// Whether series copies were written into `series/`.
    pub has_series: bool,
}

/// Runs `sim` (a simulation of `loaded`) and writes its files into `dir`;
/// `on_progress(fraction)` as the run goes.
pub fn simulate_into(
    loaded: &ScenarioFiles,
    mut sim: Simulation,
    dir: &Path,
    on_progress: &dyn Fn(f64),
) -> Result<SimulatedRun, SimulateError> {
    let rotors_modelled = sim.rotors_modelled();
    let mut recorder = RunRecorder::create(&dir.join("timeseries.csv"), sim.rotor_count())?;
    let summary = match sim.run_with(&mut recorder, on_progress) {
        Ok(summary) => summary,
        Err(SimError::Recording { source, .. }) => return Err(SimulateError::Recording(source)),
        Err(e) => return Err(SimulateError::Sim(e)),
    };
    let (scenario, copies) = loaded.for_run_folder();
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
    Ok(SimulatedRun {
        summary,
        written,
        reduced: figures.is_reduced(),
        has_series: !copies.is_empty(),
    })
}
