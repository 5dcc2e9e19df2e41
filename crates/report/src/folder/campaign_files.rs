//! The files of a Monte Carlo campaign's folder, as `montecarlo` and `merge`
//! write them: `runs.csv` and `runs.parquet` written together
//! ([`RunsWriter`]), `runs.parquet` read back ([`open_parquet`],
//! [`read_metrics`]), and the report's files ([`write_report`]):
//! `report.html`, its figure (`cdf.svg`, `cdf.png`) and `replay/run-K.toml`
//! of the worst runs; and what `merge` reads of a shard folder besides its
//! table ([`read_shard_summary`], [`read_shard_scenario`]).
//!
//! The table itself (its columns, rows, CSV records and Parquet encoding) is
//! [`hexadob_study::campaign_table`], what the report says
//! [`crate::campaign`]. Memory: one chunk of rows on the way out; on the way
//! back one row group at a time, the table being read once for the worst
//! runs and up to eight times more for the CDFs, which keep no per-run value.

use super::figure_files::{write_figure, WriteFigureError};
use super::input::{read_capped, read_text_capped, ReadError, SERIES_CSV_MAX_BYTES};
use super::scenario_files::{read_scenario_file, ScenarioFileError};
use super::write_error::WriteError;
use crate::campaign::{CampaignCdfs, CampaignReportError, CampaignRows};
use hexadob_sim::monte_carlo::RowMetrics;
use hexadob_sim::Scenario;
use hexadob_study::campaign_table::{
    csv_record, header, ParquetRuns, ParquetRunsReader, TableError, TableRow,
};
use hexadob_study::montecarlo::CampaignSummary;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

/// Why a campaign's files cannot be written or read.
#[derive(Debug, thiserror::Error)]
pub enum CampaignFilesError {
    /// A file or folder cannot be created or written, or a row to `runs.csv`.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// `runs.parquet` cannot be written.
    #[error("cannot write {}", path.display())]
    Table {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: TableError,
    },
    /// `runs.parquet` cannot be read back.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: TableError,
    },
    /// The report cannot be made.
    #[error(transparent)]
    Report(#[from] CampaignReportError),
    /// The CDF figure cannot be written.
    #[error("cannot draw the campaign's CDFs")]
    Figure(#[source] WriteFigureError),
}

fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> CampaignFilesError + '_ {
    |source| WriteError::io(path)(source).into()
}

/// `runs.csv` and `runs.parquet` of a campaign being written, the same
/// rows to both in run-index order.
pub struct RunsWriter {
    csv_path: PathBuf,
    csv: csv::Writer<BufWriter<File>>,
    parquet_path: PathBuf,
    parquet: ParquetRuns<BufWriter<File>>,
}

impl RunsWriter {
    /// Creates both files in `dir` (they must not exist) for a table with
    /// `columns` dispersed, the CSV header written.
    pub fn create(dir: &Path, columns: &[String]) -> Result<Self, CampaignFilesError> {
        let csv_path = dir.join("runs.csv");
        let file = File::create_new(&csv_path).map_err(write_error(&csv_path))?;
        let mut csv = csv::Writer::from_writer(BufWriter::new(file));
        csv.write_record(header(columns))
            .map_err(WriteError::csv(&csv_path))?;
        let parquet_path = dir.join("runs.parquet");
        let file = File::create_new(&parquet_path).map_err(write_error(&parquet_path))?;
        let parquet = ParquetRuns::new(BufWriter::new(file), columns).map_err(|source| {
            CampaignFilesError::Table {
                path: parquet_path.clone(),
                source,
            }
        })?;
        Ok(RunsWriter {
            csv_path,
            csv,
            parquet_path,
            parquet,
        })
    }

    /// Writes the next row to both.
    pub fn push(&mut self, row: TableRow) -> Result<(), CampaignFilesError> {
        self.csv
            .write_record(csv_record(&row))
            .map_err(WriteError::csv(&self.csv_path))?;
        self.parquet
            .push(row)
            .map_err(|source| CampaignFilesError::Table {
                path: self.parquet_path.clone(),
                source,
            })
    }

    /// Flushes both files and closes them.
    pub fn finish(self) -> Result<(), CampaignFilesError> {
        let RunsWriter {
            csv_path,
            mut csv,
            parquet_path,
            parquet,
        } = self;
        csv.flush().map_err(write_error(&csv_path))?;
        drop(csv);
        let table = |source| CampaignFilesError::Table {
            path: parquet_path.clone(),
            source,
        };
        parquet
            .finish()
            .map_err(table)?
            .flush()
            .map_err(|e| table(e.into()))
    }
}

/// Opens the table at `path`, whose dispersed columns must be `columns`.
pub fn open_parquet(
    path: &Path,
    columns: &[String],
) -> Result<ParquetRunsReader<File>, TableError> {
    ParquetRunsReader::new(File::open(path)?, columns)
}

/// One read of the table at `path` for the quantiles and CDFs: each
/// completed run's figures to `visit`, in run-index order (the summary and
/// the CDFs read it up to eight times each, so no per-run value is kept in
/// memory).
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

/// Writes `report.html`, `cdf.svg`, `cdf.png` and `replay/run-K.toml` of the
/// worst runs into `dir`, which holds the campaign's `runs.parquet` with
/// `columns` dispersed. `scenario` is the folder's `scenario.toml` (series
/// files under `series/`), `name` its display name.
pub fn write_report(
    dir: &Path,
    summary: &CampaignSummary,
    scenario: &Scenario,
    name: &str,
    columns: &[String],
) -> Result<(), CampaignFilesError> {
    let path = dir.join("runs.parquet");
    let cannot_read = |source| CampaignFilesError::Read {
        path: path.clone(),
        source,
    };
    let mut reader = open_parquet(&path, columns).map_err(cannot_read)?;
    let mut rows = CampaignRows::new();
    while let Some(row) = reader.next_row().map_err(cannot_read)? {
        rows.add(row);
    }
    let cdfs =
        CampaignCdfs::select(|visit| read_metrics(&path, columns, visit)).map_err(cannot_read)?;
    let report = rows.report(summary, cdfs, scenario, name)?;
    if !report.replays.is_empty() {
        let replay = dir.join("replay");
        std::fs::create_dir_all(&replay).map_err(write_error(&replay))?;
    }
    for (rel, text) in &report.replays {
        let file = dir.join(rel);
        std::fs::write(&file, text).map_err(write_error(&file))?;
    }
    if let Some(figure) = &report.figure {
        write_figure(figure, &dir.join("cdf")).map_err(CampaignFilesError::Figure)?;
    }
    let html = dir.join("report.html");
    std::fs::write(&html, report.html).map_err(write_error(&html))
}

/// Largest `summary.json` read from a shard folder: 1 MiB.
pub const SUMMARY_MAX_BYTES: u64 = 1 << 20;

/// Why a shard folder's `summary.json` or scenario cannot be read (bad
/// input: each names the file).
#[derive(Debug, thiserror::Error)]
pub enum ShardFolderError {
    /// `summary.json` is missing or too large.
    #[error("{}: not a Monte Carlo folder: cannot read summary.json: {source}", dir.display())]
    Summary {
        /// The folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: ReadError,
    },
    /// `scenario.toml` cannot be read or is not a valid scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioFileError),
    /// A series file `scenario.toml` names cannot be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: ReadError,
    },
    /// A series file outside the folder.
    #[error("{}: series file {file:?} is not inside the folder", path.display())]
    Outside {
        /// `scenario.toml`.
        path: PathBuf,
        /// The entry's file.
        file: String,
    },
}

/// The text of the shard folder `dir`'s `summary.json`.
pub fn read_shard_summary(dir: &Path) -> Result<String, ShardFolderError> {
    read_text_capped(&dir.join("summary.json"), SUMMARY_MAX_BYTES).map_err(|source| {
        ShardFolderError::Summary {
            dir: dir.to_owned(),
            source,
        }
    })
}

/// A shard folder's scenario (its `scenario.toml`, parsed and as text) and
/// the series files it names, relative to the folder, with their bytes.
pub type ShardScenario = (Scenario, String, Vec<(String, Vec<u8>)>);

/// The scenario of the shard folder `dir`: each series file it names must be
/// inside the folder, and is read once.
pub fn read_shard_scenario(dir: &Path) -> Result<ShardScenario, ShardFolderError> {
    let path = dir.join("scenario.toml");
    let (scenario, text) = read_scenario_file(&path)?;
    let mut copies: Vec<(String, Vec<u8>)> = Vec::new();
    for spec in &scenario.disturbance.series {
        let rel = spec.file.clone();
        if copies.iter().any(|(r, _)| *r == rel) {
            continue;
        }
        let plain = Path::new(&rel)
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)));
        if !plain {
            return Err(ShardFolderError::Outside { path, file: rel });
        }
        let file = dir.join(&rel);
        let bytes = read_capped(&file, SERIES_CSV_MAX_BYTES)
            .map_err(|source| ShardFolderError::Read { path: file, source })?;
        copies.push((rel, bytes));
    }
    Ok((scenario, text, copies))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_tables_hold_the_same_rows_and_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let columns = vec!["x".to_owned()];
        let mut w = RunsWriter::create(dir.path(), &columns).unwrap();
        let row = |k: u64, ub: f64| TableRow {
            run_index: k,
            seed: 10 + k,
            dispersed: vec![0.5 * k as f64],
            metrics: Some(RowMetrics {
                ultimate_bound_deg: [ub; 3],
                rms_err_deg: [1.0; 3],
                max_abs_err_deg: [2.0; 3],
                saturation_fraction: 0.0,
            }),
            failed: false,
            diverged: false,
            diverged_at_s: None,
        };
        w.push(row(0, 3.0)).unwrap();
        w.push(row(1, 4.0)).unwrap();
        w.finish().unwrap();
        let csv = std::fs::read_to_string(dir.path().join("runs.csv")).unwrap();
        assert_eq!(csv.lines().count(), 3);
        assert!(csv.starts_with("run_index,seed,x,"), "{csv}");
        let mut ub = Vec::new();
        read_metrics(&dir.path().join("runs.parquet"), &columns, &mut |m| {
            ub.push(m.ultimate_bound_deg[0])
        })
        .unwrap();
        assert_eq!(ub, [3.0, 4.0]);
        // Neither file is replaced.
        assert!(matches!(
            RunsWriter::create(dir.path(), &columns),
            Err(CampaignFilesError::Write(WriteError::Io { .. }))
        ));
    }

    #[test]
    fn a_shard_scenario_brings_its_series_once_and_none_from_outside() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("series")).unwrap();
        std::fs::write(d.join("series/w.csv"), "t_s,w_phi,w_theta,w_psi\n0,1,2,3\n").unwrap();
        let entry = |file: &str| format!("[[disturbance.series]]\nfile = \"{file}\"\n");
        let text = entry("series/w.csv") + &entry("series/w.csv");
        std::fs::write(d.join("scenario.toml"), &text).unwrap();
        let (scenario, read_text, copies) = read_shard_scenario(d).unwrap();
        assert_eq!(read_text, text);
        assert_eq!(scenario.disturbance.series.len(), 2);
        assert_eq!(copies.len(), 1);
        assert_eq!(copies[0].0, "series/w.csv");
        std::fs::write(d.join("scenario.toml"), entry("../w.csv")).unwrap();
        let e = read_shard_scenario(d).unwrap_err().to_string();
        assert!(
            e.ends_with("scenario.toml: series file \"../w.csv\" is not inside the folder"),
            "{e}"
        );
        let e = read_shard_summary(d).unwrap_err().to_string();
        assert!(
            e.contains("not a Monte Carlo folder: cannot read summary.json"),
            "{e}"
        );
    }
}
