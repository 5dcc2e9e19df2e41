//! The files of a Monte Carlo campaign's table, `runs.csv` and
//! `runs.parquet`: the table itself (its columns, rows, CSV records and
//! Parquet encoding) is [`hexadob_study::campaign_table`]; this module opens
//! the files it is written to and read from.

use hexadob_sim::monte_carlo::RowMetrics;
pub use hexadob_study::campaign_table::{csv_record, header, ParquetRunsReader, TableRow};
use hexadob_study::campaign_table::{ParquetRuns, TableError};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Creates `path` (it must not exist) for a table with `columns` dispersed.
pub fn create_parquet(
    path: &Path,
    columns: &[String],
) -> Result<ParquetRuns<BufWriter<File>>, TableError> {
    ParquetRuns::new(BufWriter::new(File::create_new(path)?), columns)
}

/// Opens the table at `path`, whose dispersed columns must be `columns`.
pub fn open_parquet(
    path: &Path,
    columns: &[String],
) -> Result<ParquetRunsReader<File>, TableError> {
    ParquetRunsReader::new(File::open(path)?, columns)
}

/// One read of the table at `path` for the summary's quantiles: each
/// completed run's figures to `visit`, in run-index order
/// ([`hexadob_study::montecarlo::CampaignTally::finish`] reads it up to eight
/// times, so no per-run value is kept in memory).
pub fn read_metrics(
    path: &Path,
    columns: &[String],
    visit: &mut dyn FnMut(&RowMetrics),
) -> Result<(), TableError> {
    let mut reader = open_parquet(path, columns)?;
    while let Some(row) = reader.next_row()? {
        if let Some(m) = &row.metrics {
            visit(m);
        }
    }
    Ok(())
}
