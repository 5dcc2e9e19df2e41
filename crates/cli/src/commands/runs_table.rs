//! The files of a Monte Carlo campaign's table, `runs.csv` and
//! `runs.parquet`: the table itself (its columns, rows, CSV records and
//! Parquet encoding) is [`hexadob_study::campaign_table`]; this module opens
//! the files it is written to and read from.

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
