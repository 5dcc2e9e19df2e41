//! The files of a run: `timeseries.csv`, `metrics.json`, `scenario.toml` and
//! the figures of [`crate::run_figures`].
//!
//! Floats are written with Rust's shortest round-trip formatting, so reading
//! the CSV back gives the recorded values bit for bit.

use crate::figures::write_figure;
use crate::run_figures::run_figures;
use anyhow::Context as _;
use hexadob_sim::run::{ROTOR_COLUMNS, TIMESERIES_COLUMNS};
use hexadob_sim::{Metrics, RunOutput, Sample, Scenario};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The header of `timeseries.csv`: [`TIMESERIES_COLUMNS`], then
/// [`ROTOR_COLUMNS`] when rotors are modelled.
pub fn timeseries_header(rotors_modelled: bool) -> Vec<&'static str> {
    let mut header = TIMESERIES_COLUMNS.to_vec();
    if rotors_modelled {
        header.extend(ROTOR_COLUMNS);
    }
    header
}

/// The samples as CSV text with [`timeseries_header`], one row per sample.
pub fn timeseries_csv(samples: &[Sample], rotors_modelled: bool) -> anyhow::Result<Vec<u8>> {
    let header = timeseries_header(rotors_modelled);
    let mut writer = csv::Writer::from_writer(Vec::with_capacity(
        samples.len().saturating_mul(header.len() * 12),
    ));
    writer.write_record(&header)?;
    let mut fields: Vec<String> = vec![String::new(); header.len()];
    for sample in samples {
        let rotors: &[f64] = if rotors_modelled {
            &sample.rotor_speed_rad_s
        } else {
            &[]
        };
        for (field, value) in fields
            .iter_mut()
            .zip(sample.leading_values().iter().chain(rotors))
        {
            field.clear();
            // Debug formatting of f64 is the shortest text that round-trips.
            write!(field, "{value:?}")?;
        }
        writer.write_record(&fields)?;
    }
    writer
        .into_inner()
        .map_err(|e| anyhow::anyhow!("cannot encode CSV: {}", e.error()))
}

/// The metrics as pretty-printed JSON, with a final newline.
pub fn metrics_json(metrics: &Metrics) -> anyhow::Result<String> {
    let mut text = serde_json::to_string_pretty(metrics).context("cannot encode metrics")?;
    text.push('\n');
    Ok(text)
}

fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<PathBuf> {
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes the standard files of a run into the existing directory `dir`:
/// `timeseries.csv`, `metrics.json`, `scenario.toml` (the scenario as run)
/// and `attitude`, `errors`, `inputs`, `disturbance` (+ `rotors`) as SVG and
/// PNG, figures titled `title`. Returns the paths written.
///
/// Files are written in place: call it on a directory being built by
/// `out_dir::OutputDir` for all-or-nothing output.
pub fn write_run_files(
    dir: &Path,
    scenario: &Scenario,
    output: &RunOutput,
    title: &str,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = vec![
        write(
            &dir.join("timeseries.csv"),
            &timeseries_csv(&output.samples, output.rotors_modelled)?,
        )?,
        write(
            &dir.join("metrics.json"),
            metrics_json(&output.metrics)?.as_bytes(),
        )?,
        write(
            &dir.join("scenario.toml"),
            scenario
                .to_toml_string()
                .context("cannot encode the scenario")?
                .as_bytes(),
        )?,
    ];
    for (stem, figure) in run_figures(output, title, scenario.disturbance.entry) {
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
            rotor_speed_rad_s: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        }
    }

    #[test]
    fn csv_has_the_header_and_round_trips_every_value() {
        let samples = [sample(0.0), sample(0.001)];
        for rotors in [false, true] {
            let text = String::from_utf8(timeseries_csv(&samples, rotors).unwrap()).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            assert_eq!(header.len(), if rotors { 28 } else { 22 });
            assert_eq!(header[..22], TIMESERIES_COLUMNS);
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
                .collect();
            assert_eq!(rows.len(), 2);
            assert_eq!(rows[1][..22], samples[1].leading_values());
            if rotors {
                assert_eq!(rows[0][22..], samples[0].rotor_speed_rad_s);
            }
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
