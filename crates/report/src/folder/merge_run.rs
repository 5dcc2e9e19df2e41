//! The merged rows of a sharded Monte Carlo campaign written into the output
//! folder being built (what `hexadob merge` writes before its summary): the
//! rows, in run-index order, streamed to `runs.csv` and `runs.parquet`
//! ([`RunsWriter`]) and counted by the unsharded run's accumulators
//! ([`CampaignTally`]), then the summary read back from the merged
//! `runs.parquet` ([`read_metrics`]). Nothing here prints.

use super::campaign_files::{read_metrics, CampaignFilesError, RunsWriter};
use hexadob_sim::Scenario;
use hexadob_study::campaign_table::{TableError, TableRow};
use hexadob_study::montecarlo::{CampaignSettings, CampaignSummary, CampaignTally, Shard};
use hexadob_study::shard_merge::{MergeError, ShardInfo};
use std::path::{Path, PathBuf};

/// Why the merged rows could not be written or read back.
#[derive(Debug, thiserror::Error)]
pub enum MergeRunError {
    /// A shard's row is missing, duplicated or foreign.
    #[error(transparent)]
    Row(#[from] MergeError),
    /// `runs.csv` or `runs.parquet` cannot be created or written.
    #[error(transparent)]
    Table(#[from] CampaignFilesError),
    /// The merged `runs.parquet` cannot be read back for the summary.
    #[error("cannot read {}", path.display())]
    Read {
        /// The table.
        path: PathBuf,
        /// Why.
        #[source]
        source: TableError,
    },
}

/// Writes `rows` (the merged rows of the shards `infos`, the first one's
/// `scenario` and dispersed `columns`) into `dir` and returns the summary of
/// the whole campaign, its wall time the sum of the shards'.
pub fn write_merged_runs(
    dir: &Path,
    rows: impl Iterator<Item = Result<TableRow, MergeError>>,
    infos: &[ShardInfo],
    scenario: &Scenario,
    columns: &[String],
) -> Result<CampaignSummary, MergeRunError> {
    let mut table = RunsWriter::create(dir, columns)?;
    let mut tally = CampaignTally::new(scenario);
    for row in rows {
        let row = row?;
        tally.add(row.failed, row.diverged_at_s);
        table.push(row)?;
    }
    table.finish()?;
    let first = &infos[0];
    let settings = CampaignSettings {
        runs: first.campaign_runs,
        seed: first.seed,
        shard: Shard::WHOLE,
    };
    let wall_time_s: f64 = infos.iter().map(|s| s.wall_time_s).sum();
    let path = dir.join("runs.parquet");
    tally
        .finish(
            &settings,
            first.scenario_sha256.clone(),
            wall_time_s,
            |visit| read_metrics(&path, columns, visit),
        )
        .map_err(|source| MergeRunError::Read { path, source })
}
