//! The table of a Monte Carlo campaign, one row per run, as `runs.csv` and
//! `runs.parquet` (issue 13): the same columns, in the same order, with the
//! same values.
//!
//! | column | Parquet type | CSV |
//! |---|---|---|
//! | `run_index`, `seed` | UINT_64, required | decimal |
//! | each dispersed field path | DOUBLE, required | shortest round-trip decimal |
//! | the metrics of [`METRICS`] | DOUBLE, null for a diverged run | same; empty when null |
//! | `failed`, `diverged` | BOOLEAN, required | `true` / `false` |
//! | `diverged_at_s` | DOUBLE, null for a completed run | same; empty when null |
//!
//! Rust's `f64` formatting is the shortest decimal that parses back to the
//! same bits, so both files hold the same bits and either rebuilds the rows.
//!
//! The file is written and read with the `parquet` crate's column API, without
//! its Arrow layer, whose crates would cost most of the build; any Parquet
//! reader (pyarrow, pandas, polars, DuckDB, Spark) reads it.
//!
//! **Memory.** [`ParquetRuns`] buffers at most [`ROW_GROUP_RUNS`] rows
//! (about 200 bytes each) and writes them out as one row group, so a
//! campaign of any size writes with the same few hundred kilobytes; the
//! reader ([`ParquetRunsReader`]) holds one row group at a time. No compression
//! (the codecs are left out of the build): a row of 23 columns is about 180
//! bytes, 180 MB at the 10⁶-run cap.
//!
//! **Files.** The table is written to any [`Write`] and read from any
//! [`ChunkReader`] (a [`File`](std::fs::File), bytes in memory): the caller
//! opens the files and decides where they go.

use crate::montecarlo::METRICS;
use hexadob_sim::monte_carlo::{RowMetrics, RunRow};
use parquet::basic::{IntType, LogicalType, Repetition, Type as Physical};
use parquet::column::reader::ColumnReader;
use parquet::column::writer::ColumnWriter;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{ChunkReader, FileReader, RowGroupReader};
use parquet::file::serialized_reader::SerializedFileReader;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{Type, TypePtr};
use std::io::Write;
use std::sync::Arc;

/// Rows per Parquet row group (and per batch read back).
pub const ROW_GROUP_RUNS: usize = 1024;

/// One row of the table: what the files hold of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    /// k.
    pub run_index: u64,
    /// s_k.
    pub seed: u64,
    /// The drawn values, one per dispersed column.
    pub dispersed: Vec<f64>,
    /// A completed run's figures (`None`: it diverged).
    pub metrics: Option<RowMetrics>,
    /// The `[failure]` verdict.
    pub failed: bool,
    /// Whether it diverged.
    pub diverged: bool,
    /// When, s.
    pub diverged_at_s: Option<f64>,
}

impl From<&RunRow> for TableRow {
    fn from(row: &RunRow) -> Self {
        Self {
            run_index: row.run_index,
            seed: row.seed,
            dispersed: row.dispersed.clone(),
            metrics: row.metrics().copied(),
            failed: row.verdict.failed(),
            diverged: row.diverged(),
            diverged_at_s: row.diverged_at_s(),
        }
    }
}

/// The header: run_index, seed, the dispersed field paths, the metrics of
/// [`METRICS`], failed, diverged, diverged_at_s.
pub fn header(columns: &[String]) -> Vec<String> {
    let mut header = vec!["run_index".to_owned(), "seed".to_owned()];
    header.extend(columns.iter().cloned());
    header.extend(METRICS.iter().map(|(name, _)| (*name).to_owned()));
    header.extend(["failed", "diverged", "diverged_at_s"].map(str::to_owned));
    header
}

/// One CSV record (a diverged run's metrics are empty fields).
pub fn csv_record(row: &TableRow) -> Vec<String> {
    let mut record = vec![row.run_index.to_string(), row.seed.to_string()];
    record.extend(row.dispersed.iter().map(f64::to_string));
    match &row.metrics {
        Some(m) => record.extend(METRICS.iter().map(|(_, get)| get(m).to_string())),
        None => record.extend(METRICS.iter().map(|_| String::new())),
    }
    record.push(row.failed.to_string());
    record.push(row.diverged.to_string());
    record.push(row.diverged_at_s.map_or(String::new(), |t| t.to_string()));
    record
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// UINT_64 (INT64 with the unsigned logical type), required.
    U64,
    /// DOUBLE, required.
    F64,
    /// DOUBLE, optional.
    OptionalF64,
    /// BOOLEAN, required.
    Bool,
}

/// The columns, in order, of the table with `columns` dispersed.
fn layout(columns: &[String]) -> Vec<(String, Kind)> {
    let mut out = vec![
        ("run_index".to_owned(), Kind::U64),
        ("seed".to_owned(), Kind::U64),
    ];
    out.extend(columns.iter().map(|c| (c.clone(), Kind::F64)));
    out.extend(
        METRICS
            .iter()
            .map(|(name, _)| ((*name).to_owned(), Kind::OptionalF64)),
    );
    out.push(("failed".to_owned(), Kind::Bool));
    out.push(("diverged".to_owned(), Kind::Bool));
    out.push(("diverged_at_s".to_owned(), Kind::OptionalF64));
    out
}

/// The Parquet schema of the table with `columns` dispersed.
pub fn schema(columns: &[String]) -> Result<TypePtr, TableError> {
    let fields = layout(columns)
        .into_iter()
        .map(|(name, kind)| {
            let (physical, repetition) = match kind {
                Kind::U64 => (Physical::INT64, Repetition::REQUIRED),
                Kind::F64 => (Physical::DOUBLE, Repetition::REQUIRED),
                Kind::OptionalF64 => (Physical::DOUBLE, Repetition::OPTIONAL),
                Kind::Bool => (Physical::BOOLEAN, Repetition::REQUIRED),
            };
            let logical = (kind == Kind::U64).then_some(LogicalType::Integer(IntType {
                bit_width: 64,
                is_signed: false,
            }));
            Ok(Arc::new(
                Type::primitive_type_builder(&name, physical)
                    .with_repetition(repetition)
                    .with_logical_type(logical)
                    .build()?,
            ))
        })
        .collect::<Result<Vec<_>, TableError>>()?;
    Ok(Arc::new(
        Type::group_type_builder("hexadob_runs")
            .with_fields(fields)
            .build()?,
    ))
}

/// Why a table could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The Parquet encoder or decoder failed (or the file is not Parquet).
    #[error(transparent)]
    Parquet(#[from] parquet::errors::ParquetError),
    /// The file cannot be opened or written (by the caller, who opens it).
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The file's columns are not those of a campaign's table.
    #[error("its columns are not a campaign table's: {0}")]
    Columns(String),
    /// A row breaks the table's rules.
    #[error("row {row}: {why}")]
    Row {
        /// 0-based row of the file.
        row: u64,
        /// What is wrong.
        why: String,
    },
}

/// `runs.parquet` being written: rows go in with [`ParquetRuns::push`] and
/// out in row groups of [`ROW_GROUP_RUNS`].
pub struct ParquetRuns<W: Write + Send> {
    writer: SerializedFileWriter<W>,
    dispersed: usize,
    rows: Vec<TableRow>,
}

impl<W: Write + Send> ParquetRuns<W> {
    /// A table with `columns` dispersed, written to `out`.
    pub fn new(out: W, columns: &[String]) -> Result<Self, TableError> {
        let props = WriterProperties::builder()
            .set_max_row_group_row_count(Some(ROW_GROUP_RUNS))
            .build();
        Ok(Self {
            writer: SerializedFileWriter::new(out, schema(columns)?, Arc::new(props))?,
            dispersed: columns.len(),
            rows: Vec::with_capacity(ROW_GROUP_RUNS),
        })
    }

    /// Adds a row; a full row group is written out.
    pub fn push(&mut self, row: TableRow) -> Result<(), TableError> {
        if row.dispersed.len() != self.dispersed {
            return Err(TableError::Row {
                row: row.run_index,
                why: format!(
                    "{} dispersed values for {} columns",
                    row.dispersed.len(),
                    self.dispersed
                ),
            });
        }
        self.rows.push(row);
        if self.rows.len() == ROW_GROUP_RUNS {
            self.write_rows()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group.
    fn write_rows(&mut self) -> Result<(), TableError> {
        if self.rows.is_empty() {
            return Ok(());
        }
        let rows = &self.rows;
        let mut group = self.writer.next_row_group()?;
        let mut c = 0;
        while let Some(mut column) = group.next_column()? {
            match column.untyped() {
                ColumnWriter::Int64ColumnWriter(w) => {
                    // UINT_64 is stored in INT64's bits.
                    let get = if c == 0 {
                        |r: &TableRow| r.run_index
                    } else {
                        |r: &TableRow| r.seed
                    };
                    let v: Vec<i64> = rows.iter().map(|r| get(r) as i64).collect();
                    w.write_batch(&v, None, None)?;
                }
                ColumnWriter::DoubleColumnWriter(w) => {
                    let values: Vec<Option<f64>> = rows.iter().map(|r| double(r, c)).collect();
                    let present: Vec<f64> = values.iter().flatten().copied().collect();
                    if c < 2 + self.dispersed {
                        w.write_batch(&present, None, None)?;
                    } else {
                        let levels: Vec<i16> =
                            values.iter().map(|v| i16::from(v.is_some())).collect();
                        w.write_batch(&present, Some(&levels), None)?;
                    }
                }
                ColumnWriter::BoolColumnWriter(w) => {
                    // `failed`, then `diverged`.
                    let is_failed = c == 2 + self.dispersed + METRICS.len();
                    let v: Vec<bool> = rows
                        .iter()
                        .map(|r| if is_failed { r.failed } else { r.diverged })
                        .collect();
                    w.write_batch(&v, None, None)?;
                }
                _ => unreachable!("the schema has INT64, DOUBLE and BOOLEAN columns only"),
            }
            column.close()?;
            c += 1;
        }
        group.close()?;
        self.rows.clear();
        Ok(())
    }

    /// Writes the last rows and the footer; returns the output.
    pub fn finish(mut self) -> Result<W, TableError> {
        self.write_rows()?;
        Ok(self.writer.into_inner()?)
    }
}

/// The value of DOUBLE column `c` (counted over all columns) in `r`.
fn double(r: &TableRow, c: usize) -> Option<f64> {
    let d = r.dispersed.len();
    if c < 2 + d {
        return Some(r.dispersed[c - 2]);
    }
    match METRICS.get(c - 2 - d) {
        Some((_, get)) => r.metrics.as_ref().map(get),
        None => r.diverged_at_s,
    }
}

/// `runs.parquet` being read, one row group in memory at a time.
pub struct ParquetRunsReader<R: ChunkReader + 'static> {
    reader: SerializedFileReader<R>,
    dispersed: usize,
    next_group: usize,
    rows: std::collections::VecDeque<TableRow>,
    rows_read: u64,
}

impl<R: ChunkReader + 'static> ParquetRunsReader<R> {
    /// Reads the table in `file`, whose dispersed columns must be `columns`.
    pub fn new(file: R, columns: &[String]) -> Result<Self, TableError> {
        let reader = SerializedFileReader::new(file)?;
        let expected = schema(columns)?;
        let found = reader.metadata().file_metadata().schema();
        if found.get_fields() != expected.get_fields() {
            let names = |t: &Type| -> Vec<String> {
                t.get_fields().iter().map(|f| f.name().to_owned()).collect()
            };
            return Err(TableError::Columns(format!(
                "found {:?}, expected {:?} (same names, types and nullability)",
                names(found),
                names(&expected)
            )));
        }
        Ok(Self {
            reader,
            dispersed: columns.len(),
            next_group: 0,
            rows: std::collections::VecDeque::new(),
            rows_read: 0,
        })
    }

    /// The rows in the file.
    pub fn num_rows(&self) -> u64 {
        let groups = self.reader.metadata().row_groups();
        groups.iter().map(|g| g.num_rows().max(0) as u64).sum()
    }

    /// The next row, `None` after the last.
    pub fn next_row(&mut self) -> Result<Option<TableRow>, TableError> {
        while self.rows.is_empty() && self.next_group < self.reader.num_row_groups() {
            let group = self.reader.get_row_group(self.next_group)?;
            self.next_group += 1;
            let first = self.rows_read + self.rows.len() as u64;
            self.rows = read_group(group.as_ref(), self.dispersed, first)?.into();
        }
        let row = self.rows.pop_front();
        self.rows_read += u64::from(row.is_some());
        Ok(row)
    }
}

/// Reads the table in `file`, whose dispersed columns must be `columns`,
/// handing its rows to `each` in file order, one row group in memory at a
/// time. Returns the number of rows.
#[cfg(test)]
pub fn read_parquet<R, F>(file: R, columns: &[String], mut each: F) -> Result<u64, TableError>
where
    R: ChunkReader + 'static,
    F: FnMut(TableRow) -> Result<(), TableError>,
{
    let mut reader = ParquetRunsReader::new(file, columns)?;
    while let Some(row) = reader.next_row()? {
        each(row)?;
    }
    Ok(reader.rows_read)
}

/// One column of a row group, decoded.
enum Column {
    U64(Vec<u64>),
    /// Values, one per row (`None`: null).
    F64(Vec<Option<f64>>),
    Bool(Vec<bool>),
}

/// Reads all `n` values of column `c` of `group` (its schema checked).
fn read_column(group: &dyn RowGroupReader, c: usize, n: usize) -> Result<Column, TableError> {
    let short = || TableError::Columns(format!("column {c} ends before its row group"));
    // Values and definition levels, read until n records are in.
    macro_rules! read_all {
        ($reader:expr, $values:expr, $levels:expr) => {{
            let mut got = 0;
            while got < n {
                let (records, _, _) = $reader.read_records(n - got, $levels, None, $values)?;
                if records == 0 {
                    return Err(short());
                }
                got += records;
            }
        }};
    }
    Ok(match group.get_column_reader(c)? {
        ColumnReader::Int64ColumnReader(mut r) => {
            let mut v: Vec<i64> = Vec::with_capacity(n);
            read_all!(r, &mut v, None);
            Column::U64(v.into_iter().map(|x| x as u64).collect())
        }
        ColumnReader::BoolColumnReader(mut r) => {
            let mut v: Vec<bool> = Vec::with_capacity(n);
            read_all!(r, &mut v, None);
            Column::Bool(v)
        }
        ColumnReader::DoubleColumnReader(mut r) => {
            let mut v: Vec<f64> = Vec::with_capacity(n);
            let mut levels: Vec<i16> = Vec::with_capacity(n);
            let optional = group.metadata().column(c).column_descr().max_def_level() > 0;
            if optional {
                read_all!(r, &mut v, Some(&mut levels));
                let mut present = v.into_iter();
                let mut out = Vec::with_capacity(n);
                for l in levels {
                    out.push(if l > 0 {
                        Some(present.next().ok_or_else(short)?)
                    } else {
                        None
                    });
                }
                Column::F64(out)
            } else {
                read_all!(r, &mut v, None);
                Column::F64(v.into_iter().map(Some).collect())
            }
        }
        _ => {
            return Err(TableError::Columns(format!(
                "column {c} has a foreign type"
            )))
        }
    })
}

/// The rows of one row group whose schema is the table's (`first_row`
/// numbers them in messages).
fn read_group(
    group: &dyn RowGroupReader,
    dispersed: usize,
    first_row: u64,
) -> Result<Vec<TableRow>, TableError> {
    let n = usize::try_from(group.metadata().num_rows())
        .ok()
        .filter(|&n| n <= ROW_GROUP_RUNS)
        .ok_or_else(|| {
            TableError::Columns(format!(
                "a row group of {} rows, more than the {ROW_GROUP_RUNS} this table writes",
                group.metadata().num_rows()
            ))
        })?;
    let kinds = 2 + dispersed + METRICS.len() + 3;
    let mut u64s = Vec::new();
    let mut f64s = Vec::new();
    let mut bools = Vec::new();
    for c in 0..kinds {
        match read_column(group, c, n)? {
            Column::U64(v) => u64s.push(v),
            Column::F64(v) => f64s.push(v),
            Column::Bool(v) => bools.push(v),
        }
    }
    // The schema was checked: 2 UINT_64, dispersed + metrics + 1 DOUBLE, 2 BOOLEAN.
    let (dispersed_cols, rest) = f64s.split_at(dispersed);
    let (metric_cols, at_col) = rest.split_at(METRICS.len());
    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let bad = |why: &str| TableError::Row {
            row: first_row + i as u64,
            why: why.to_owned(),
        };
        let values: Option<Vec<f64>> = dispersed_cols.iter().map(|col| col[i]).collect();
        let metric: Vec<Option<f64>> = metric_cols.iter().map(|col| col[i]).collect();
        let metrics = match metric.iter().flatten().count() {
            0 => None,
            k if k == METRICS.len() => {
                let v: Vec<f64> = metric.iter().flatten().copied().collect();
                Some(RowMetrics {
                    ultimate_bound_deg: [v[0], v[1], v[2]],
                    rms_err_deg: [v[3], v[4], v[5]],
                    max_abs_err_deg: [v[6], v[7], v[8]],
                    saturation_fraction: v[9],
                })
            }
            _ => return Err(bad("some metrics are missing and others not")),
        };
        let row = TableRow {
            run_index: u64s[0][i],
            seed: u64s[1][i],
            dispersed: values.ok_or_else(|| bad("a dispersed value is missing"))?,
            metrics,
            failed: bools[0][i],
            diverged: bools[1][i],
            diverged_at_s: at_col[0][i],
        };
        if row.diverged != row.metrics.is_none() || row.diverged != row.diverged_at_s.is_some() {
            return Err(bad(
                "diverged, diverged_at_s and the metrics disagree (a diverged run has a time and no metrics)",
            ));
        }
        rows.push(row);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs::File;

    fn row(k: u64, diverged: bool) -> TableRow {
        let x = k as f64;
        TableRow {
            run_index: k,
            seed: u64::MAX - k,
            dispersed: vec![0.1 * x, -1.0 / (x + 3.0)],
            metrics: (!diverged).then_some(RowMetrics {
                ultimate_bound_deg: [x, x + 0.5, 1e-300],
                rms_err_deg: [f64::MIN_POSITIVE, 2.0, 3.0],
                max_abs_err_deg: [7.0, 8.0, x.sqrt()],
                saturation_fraction: 1.0 / 3.0,
            }),
            failed: k % 3 == 0,
            diverged,
            diverged_at_s: diverged.then_some(0.1 + x),
        }
    }

    #[test]
    fn rows_come_back_from_parquet_as_they_went_in_over_several_row_groups() {
        let columns = vec!["a.b[0]".to_owned(), "c".to_owned()];
        let rows: Vec<TableRow> = (0..ROW_GROUP_RUNS as u64 * 2 + 5)
            .map(|k| row(k, k % 7 == 2))
            .collect();
        let mut w = ParquetRuns::new(Vec::new(), &columns).unwrap();
        for r in &rows {
            w.push(r.clone()).unwrap();
        }
        let bytes = w.finish().unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("runs.parquet");
        std::fs::write(&path, &bytes).unwrap();
        let open = || File::open(&path).unwrap();
        let reader = SerializedFileReader::new(open()).unwrap();
        assert_eq!(reader.num_row_groups(), 3);
        assert_eq!(
            reader.metadata().row_group(0).num_rows(),
            ROW_GROUP_RUNS as i64
        );
        let mut back = Vec::new();
        let n = read_parquet(open(), &columns, |r| {
            back.push(r);
            Ok(())
        })
        .unwrap();
        assert_eq!(n, rows.len() as u64);
        assert_eq!(back, rows);
        // Other dispersed columns: refused, naming both lists.
        let e = read_parquet(open(), &["a.b[0]".to_owned()], |_| Ok(())).unwrap_err();
        assert!(e.to_string().contains("expected"), "{e}");
    }

    #[test]
    fn the_csv_record_has_one_field_per_header_column() {
        let columns = vec!["x".to_owned()];
        let h = header(&columns);
        assert_eq!(h.len(), 2 + 1 + METRICS.len() + 3);
        let mut r = row(4, false);
        r.dispersed.truncate(1);
        let rec = csv_record(&r);
        assert_eq!(rec.len(), h.len());
        assert_eq!(rec[0], "4");
        assert_eq!(rec[3], "4");
        assert_eq!(rec[h.len() - 1], "");
        let d = csv_record(&TableRow {
            dispersed: vec![1.5],
            ..row(5, true)
        });
        assert_eq!(d[3], "");
        assert_eq!(d[h.len() - 2], "true");
        assert_eq!(d[h.len() - 1], "5.1");
    }

    #[test]
    fn inconsistent_rows_are_refused_naming_the_row() {
        let columns = vec!["x".to_owned()];
        let mut bad = row(1, true);
        bad.dispersed.truncate(1);
        bad.diverged_at_s = None;
        let good = TableRow {
            dispersed: vec![2.0],
            ..row(0, false)
        };
        let mut w = ParquetRuns::new(Vec::new(), &columns).unwrap();
        w.push(good).unwrap();
        w.push(bad).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("runs.parquet");
        std::fs::write(&path, w.finish().unwrap()).unwrap();
        let e = read_parquet(File::open(&path).unwrap(), &columns, |_| Ok(())).unwrap_err();
        assert!(e.to_string().starts_with("row 1: diverged"), "{e}");
    }
}
