//! The files of a Monte Carlo campaign's table, `runs.csv` and
//! `runs.parquet`: the table itself (its columns, rows, CSV records and
//! Parquet encoding) is [`hexadob_study::campaign_table`]; this module opens
//! the files it is written to ([`RunsWriter`], both at once) and read from.

use hexadob_sim::monte_carlo::RowMetrics;
pub use hexadob_study::campaign_table::{csv_record, header, ParquetRunsReader, TableRow};
use hexadob_study::campaign_table::{ParquetRuns, TableError};
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::Path;

/// `runs.csv` and `runs.parquet` of a campaign being written, the same
/// rows to both in run-index order.
pub struct RunsWriter {
    csv: csv::Writer<BufWriter<File>>,
    parquet: ParquetRuns<BufWriter<File>>,
}

impl RunsWriter {
    /// Creates both files in `dir` (they must not exist) for a table with
    /// `columns` dispersed, the CSV header written.
    pub fn create(dir: &Path, columns: &[String]) -> anyhow::Result<Self> {
        let file = File::create_new(dir.join("runs.csv"))?;
        let mut csv = csv::Writer::from_writer(BufWriter::new(file));
        csv.write_record(header(columns))?;
        let file = File::create_new(dir.join("runs.parquet"))?;
        let parquet = ParquetRuns::new(BufWriter::new(file), columns)?;
        Ok(RunsWriter { csv, parquet })
    }

    /// Writes the next row to both.
    pub fn push(&mut self, row: TableRow) -> anyhow::Result<()> {
        self.csv.write_record(csv_record(&row))?;
        self.parquet.push(row)?;
        Ok(())
    }

    /// Flushes both files and closes them.
    pub fn finish(self) -> anyhow::Result<()> {
        let RunsWriter { mut csv, parquet } = self;
        csv.flush()?;
        drop(csv);
        parquet.finish()?.flush()?;
        Ok(())
    }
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
