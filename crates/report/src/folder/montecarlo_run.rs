//! A Monte Carlo campaign run into the output folder being built (what
//! `hexadob montecarlo` writes before its summary): each run's row streamed
//! in run-index order to `runs.csv` and `runs.parquet` ([`RunsWriter`]) as
//! [`run_campaign`] makes it, then the campaign summarized from the
//! `runs.parquet` it wrote ([`read_metrics`]), so memory stays flat in the
//! number of runs. Nothing here prints.

use super::campaign_files::{read_metrics, CampaignFilesError, RunsWriter};
use super::scenario_files::ScenarioFiles;
use hexadob_study::campaign_table::{TableError, TableRow};
use hexadob_study::montecarlo::{run_campaign, CampaignError, CampaignSettings, CampaignSummary};
use std::path::{Path, PathBuf};

/// Why a campaign could not be run or its table written or read back.
#[derive(Debug, thiserror::Error)]
pub enum MonteCarloRunError {
    /// `runs.csv` or `runs.parquet` cannot be created or finished.
    #[error(transparent)]
    Table(#[from] CampaignFilesError),
    /// The campaign failed (bad settings, a scenario the simulator refuses,
    /// a row that cannot be written).
    #[error("the campaign failed")]
    Campaign(#[source] CampaignError),
    /// `runs.parquet` cannot be read back for the summary.
    #[error("cannot read {}", path.display())]
    Read {
        /// The table.
        path: PathBuf,
        /// Why.
        #[source]
        source: TableError,
    },
}

/// Runs the campaign `settings` of `loaded` (its dispersions' `columns`),
/// writing `runs.csv` and `runs.parquet` into `dir`, and returns its
/// summary; `on_progress(fraction)` after each run.
pub fn run_montecarlo_into(
    dir: &Path,
    loaded: &ScenarioFiles,
    settings: &CampaignSettings,
    columns: &[String],
    on_progress: &dyn Fn(f64),
) -> Result<CampaignSummary, MonteCarloRunError> {
    let mut table = RunsWriter::create(dir, columns)?;
    let total = settings.shard.run_indices(settings.runs).count();
    let mut done = 0usize;
    let run = run_campaign(&loaded.scenario, &loaded.series(), settings, |row| {
        table.push(TableRow::from(row))?;
        done += 1;
        on_progress(done as f64 / total.max(1) as f64);
        Ok(())
    })
    .map_err(MonteCarloRunError::Campaign)?;
    table.finish()?;
    let path = dir.join("runs.parquet");
    run.summarize(|visit| read_metrics(&path, columns, visit))
        .map_err(|source| MonteCarloRunError::Read { path, source })
}
