//! The files of a run: `timeseries.csv`, `metrics.json`, `scenario.toml` and
//! the figures of [`crate::run_figures`].
//!
//! The time series is streamed: [`RunRecorder`] is the run's sample sink and
//! writes each recorded sample as a CSV row as the simulation makes it (a csv
//! writer over a buffered file in the output folder being built), so memory
//! stays flat in the run's length; it also keeps the bounded
//! [`TraceBuffer`] the figures are drawn from.
//!
//! Floats are written with Rust's shortest round-trip formatting, so reading
//! the CSV back gives the recorded values bit for bit.

use super::figure_files::{write_figure, WriteFigureError};
use super::write_error::WriteError;
use crate::run_figures::run_figures;
use crate::TraceBuffer;
use hexadob_sim::run::{SampleSink, SinkError, ROTOR_COLUMNS, TIMESERIES_COLUMNS};
use hexadob_sim::{Metrics, Sample, Scenario, SimError};
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why a run's files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RunFilesError {
    /// A file cannot be created.
    #[error("cannot create {}", path.display())]
    Create {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A file, or the CSV header, cannot be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The metrics cannot be encoded.
    #[error("cannot encode metrics")]
    Metrics(#[source] serde_json::Error),
    /// The scenario cannot be encoded.
    #[error("cannot encode the scenario")]
    Scenario(#[source] SimError),
    /// A figure cannot be drawn or written.
    #[error(transparent)]
    Figure(#[from] WriteFigureError),
}

/// The header of `timeseries.csv`: [`TIMESERIES_COLUMNS`], then the first
/// `rotors` of [`ROTOR_COLUMNS`] (one per modelled rotor; 0: none).
pub fn timeseries_header(rotors: usize) -> Vec<&'static str> {
    let mut header = TIMESERIES_COLUMNS.to_vec();
    header.extend(&ROTOR_COLUMNS[..rotors.min(ROTOR_COLUMNS.len())]);
    header
}

/// Writes samples as rows of `timeseries.csv` to `W`.
struct CsvRows<W: Write> {
    writer: csv::Writer<W>,
    fields: Vec<String>,
    rotors: usize,
}

impl<W: Write> CsvRows<W> {
    /// A writer that has written the header.
    fn new(out: W, rotors: usize) -> csv::Result<Self> {
        let header = timeseries_header(rotors);
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(&header)?;
        Ok(CsvRows {
            writer,
            fields: vec![String::new(); header.len()],
            rotors,
        })
    }

    fn row(&mut self, sample: &Sample) -> csv::Result<()> {
        let speeds = &sample.rotor_speed_rad_s;
        let rotors = &speeds[..self.rotors.min(speeds.len())];
        for (field, value) in self
            .fields
            .iter_mut()
            .zip(sample.leading_values().iter().chain(rotors))
        {
            field.clear();
            // Debug formatting of f64 is the shortest text that round-trips.
            let _ = write!(field, "{value:?}");
        }
        self.writer.write_record(&self.fields)
    }
}

/// The samples as CSV text with [`timeseries_header`], one row per sample
/// (what [`RunRecorder`] writes to the file, for tests).
#[cfg(test)]
pub fn timeseries_csv(samples: &[Sample], rotors: usize) -> csv::Result<Vec<u8>> {
    let mut rows = CsvRows::new(Vec::new(), rotors)?;
    for sample in samples {
        rows.row(sample)?;
    }
    rows.writer
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))
}

/// The sample sink of a recorded run: each sample becomes a row of
/// `timeseries.csv` at once, and goes to the figures' [`TraceBuffer`] and to
/// an optional observer (the reproduce report's running comparisons).
pub struct RunRecorder<'a> {
    path: PathBuf,
    rows: CsvRows<BufWriter<File>>,
    figures: TraceBuffer,
    observer: Option<Observer<'a>>,
}

/// What else sees each recorded sample.
type Observer<'a> = Box<dyn FnMut(&Sample) + 'a>;

impl<'a> RunRecorder<'a> {
    /// Creates `path` (which must not exist) and writes the header, with the
    /// speeds of `rotors` rotors (0: none modelled).
    pub fn create(path: &Path, rotors: usize) -> Result<Self, RunFilesError> {
        let file = File::create_new(path).map_err(|source| RunFilesError::Create {
            path: path.to_owned(),
            source,
        })?;
        let rows = CsvRows::new(BufWriter::with_capacity(1 << 16, file), rotors)
            .map_err(WriteError::csv(path))?;
        Ok(RunRecorder {
            path: path.to_path_buf(),
            rows,
            figures: TraceBuffer::new(),
            observer: None,
        })
    }

    /// Also hands every sample to `observer`.
    pub fn with_observer(mut self, observer: impl FnMut(&Sample) + 'a) -> Self {
        self.observer = Some(Box::new(observer));
        self
    }

    /// Flushes the file; returns its path and the figures' samples.
    pub fn finish(self) -> Result<(PathBuf, TraceBuffer), RunFilesError> {
        let path = self.path;
        let cannot_write = |source| WriteError::io(&path)(source);
        let file = self
            .rows
            .writer
            .into_inner()
            .map_err(|e| cannot_write(e.into_error()))?;
        file.into_inner()
            .map_err(|e| cannot_write(e.into_error()))?;
        Ok((path, self.figures))
    }
}

impl SampleSink for RunRecorder<'_> {
    fn record(&mut self, sample: &Sample) -> Result<(), SinkError> {
        self.rows.row(sample).map_err(SinkError::new)?;
        self.figures.push(sample);
        if let Some(observer) = self.observer.as_mut() {
            observer(sample);
        }
        Ok(())
    }
}

/// The metrics as pretty-printed JSON, with a final newline.
pub fn metrics_json(metrics: &Metrics) -> Result<String, RunFilesError> {
    let mut text = serde_json::to_string_pretty(metrics).map_err(RunFilesError::Metrics)?;
    text.push('\n');
    Ok(text)
}

fn write(path: &Path, bytes: &[u8]) -> Result<PathBuf, RunFilesError> {
    std::fs::write(path, bytes).map_err(WriteError::io(path))?;
    Ok(path.to_path_buf())
}

/// Writes the files of a run besides its streamed `timeseries.csv` into the
/// existing directory `dir`: `metrics.json`, `scenario.toml` (the scenario as
/// run) and `attitude`, `errors`, `inputs`, `disturbance` (+ `rotors`) as SVG
/// and PNG, figures titled `title` drawn from `figures`. Returns the paths
/// written.
///
/// Files are written in place: call it on a directory being built by
/// [`super::OutputDir`] for all-or-nothing output.
pub fn write_run_files(
    dir: &Path,
    scenario: &Scenario,
    metrics: &Metrics,
    figures: &TraceBuffer,
    rotors_modelled: bool,
    title: &str,
) -> Result<Vec<PathBuf>, RunFilesError> {
    let mut written = vec![
        write(&dir.join("metrics.json"), metrics_json(metrics)?.as_bytes())?,
        write(
            &dir.join("scenario.toml"),
            scenario
                .to_toml_string()
                .map_err(RunFilesError::Scenario)?
                .as_bytes(),
        )?,
    ];
    for (stem, mut figure) in run_figures(figures, rotors_modelled, title, scenario) {
        if let Some(fault) = &metrics.fault {
            crate::run_figures::mark_fault(&mut figure, fault);
        }
        written.extend(write_figure(&figure, &dir.join(stem))?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64) -> Sample {
        Sample {
            t_s: t,
            eta_deg: [-1.0, 1.0, 0.1 + 0.2],
            ref_deg: [0.0; 3],
            err_deg: [1e-300, -2.5e17, 1.0 / 3.0],
            u: [0.0; 3],
            delta_hat: [0.0; 3],
            delta: [0.0; 3],
            w: [0.0; 3],
            rotor_speed_rad_s: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0].into(),
        }
    }

    #[test]
    fn csv_has_the_header_and_round_trips_every_value() {
        let samples = [sample(0.0), sample(0.001)];
        for rotors in [0, 6] {
            let text = String::from_utf8(timeseries_csv(&samples, rotors).unwrap()).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            assert_eq!(header.len(), 22 + rotors);
            assert_eq!(header[..22], TIMESERIES_COLUMNS);
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
                .collect();
            assert_eq!(rows.len(), 2);
            assert_eq!(rows[1][..22], samples[1].leading_values());
            if rotors > 0 {
                assert_eq!(rows[0][22..], samples[0].rotor_speed_rad_s[..]);
            }
        }
    }

    #[test]
    fn the_recorder_streams_the_same_bytes_and_keeps_the_figures_samples() {
        let dir = tempfile::tempdir().unwrap();
        let samples: Vec<Sample> = (0..5000).map(|k| sample(f64::from(k) * 1e-3)).collect();
        for rotors in [0, 6] {
            let path = dir.path().join(format!("ts-{rotors}.csv"));
            let mut seen = 0;
            let mut recorder = RunRecorder::create(&path, rotors)
                .unwrap()
                .with_observer(|_| seen += 1);
            for s in &samples {
                recorder.record(s).unwrap();
            }
            let (written, figures) = recorder.finish().unwrap();
            assert_eq!(written, path);
            assert_eq!(
                std::fs::read(&path).unwrap(),
                timeseries_csv(&samples, rotors).unwrap()
            );
            assert_eq!(seen, samples.len());
            let (t, _) = figures.trace(crate::trace_buffer::Channel::Err(1));
            assert_eq!(t.len(), samples.len());
            // An existing file is never overwritten.
            assert!(RunRecorder::create(&path, rotors).is_err());
        }
    }

    #[test]
    fn metrics_json_is_an_object_of_the_metrics() {
        let m = Metrics {
            scenario: "s".into(),
            steps: 7,
            ..Metrics::default()
        };
        let text = metrics_json(&m).unwrap();
        let back: Metrics = serde_json::from_str(&text).unwrap();
        assert_eq!(back, m);
        assert!(text.contains("\n  \"axes\": {"));
    }
}
