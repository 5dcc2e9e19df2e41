//! Where a command's scenario comes from (`--preset NAME` or a TOML file),
//! loading it with its disturbance series files, and sorting simulator
//! errors into bad input (exit 2) and failed runs (exit 1).

use crate::exit::bad_input;
use crate::presets;
use clap::Args;
use hexadob_sim::{Scenario, SimError, Simulation, TimeSeries};
use std::path::{Path, PathBuf};

/// The scenario argument shared by `simulate` and `bench`: exactly one of a
/// preset name or a scenario file.
#[derive(Debug, Clone, Args)]
#[group(required = true, multiple = false)]
pub struct ScenarioArgs {
    /// Use a built-in scenario (list them with `hexadob presets`).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Scenario file (TOML; `hexadob presets show NAME` prints an example).
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: Option<PathBuf>,
}

/// A parsed, validated scenario with its disturbance series loaded.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The `[[disturbance.series]]` data, in order.
    pub series: Vec<TimeSeries>,
    /// Where it came from, for messages: `preset NAME` or the file path.
    pub origin: String,
    /// A short name for titles and reports: the scenario's `name`, else the
    /// preset name or file stem.
    pub display_name: String,
}

impl ScenarioArgs {
    /// Loads the preset or file; series files are resolved relative to the
    /// scenario file's directory (for a preset: the current directory).
    /// Every error is bad input and names the file, line or field.
    pub fn load(&self) -> anyhow::Result<LoadedScenario> {
        match (&self.preset, &self.scenario) {
            (Some(name), _) => {
                let preset = presets::find(name)?;
                let scenario = preset.scenario()?;
                finish(
                    scenario,
                    Path::new(""),
                    format!("preset {name}"),
                    name.clone(),
                )
            }
            (None, Some(path)) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    bad_input(format!("cannot read scenario file {}: {e}", path.display()))
                })?;
                let scenario = Scenario::from_toml_str(&text)
                    .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
                let base = path.parent().unwrap_or(Path::new(""));
                let stem = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                finish(scenario, base, path.display().to_string(), stem)
            }
            (None, None) => Err(bad_input("give a scenario file or --preset NAME")),
        }
    }
}

fn finish(
    scenario: Scenario,
    base: &Path,
    origin: String,
    fallback_name: String,
) -> anyhow::Result<LoadedScenario> {
    let series = load_series(&scenario, base, &origin)?;
    let display_name = if scenario.name.trim().is_empty() {
        fallback_name
    } else {
        scenario.name.clone()
    };
    Ok(LoadedScenario {
        scenario,
        series,
        origin,
        display_name,
    })
}

/// Reads and parses every `[[disturbance.series]]` file, relative to `base`
/// (empty: the current directory; absolute paths stay as they are).
/// Errors name the scenario (`origin`), the entry, the file and, for bad
/// data, the line.
/// The series' tables and the gusts' together must fit the budget of
/// [`hexadob_sim::disturbance::MAX_TABLE_BYTES`]: checked after each file, so
/// that loading stops at the first one beyond it.
fn load_series(scenario: &Scenario, base: &Path, origin: &str) -> anyhow::Result<Vec<TimeSeries>> {
    let mut table_bytes = 0u64;
    scenario
        .disturbance
        .series
        .iter()
        .enumerate()
        .map(|(i, spec)| {
            let path = base.join(&spec.file);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                bad_input(format!(
                    "{origin}: disturbance.series[{i}].file: cannot read {}: {e}",
                    path.display()
                ))
            })?;
            let series = TimeSeries::from_csv_str(&text).map_err(|e| {
                bad_input(format!(
                    "{origin}: disturbance.series[{i}].file: {}: {e}",
                    path.display()
                ))
            })?;
            table_bytes += series.table_bytes();
            scenario
                .disturbance
                .check_table_budget(scenario.horizon_s(), table_bytes)
                .map_err(|e| {
                    bad_input(format!(
                        "{origin}: with disturbance.series[{i}] ({}): {e}",
                        path.display()
                    ))
                })?;
            Ok(series)
        })
        .collect()
}

impl LoadedScenario {
    /// A fresh simulation of the scenario (designs the controller).
    pub fn simulation(&self) -> anyhow::Result<Simulation> {
        Simulation::new(&self.scenario, &self.series).map_err(|e| sim_error(e, &self.origin))
    }
}

/// A simulator error as a CLI error prefixed with `origin`: a divergence, a
/// run whose samples the controller rejected, or a failure to record the
/// samples is a failed run (exit 1), anything else is a problem with the
/// input (exit 2).
pub fn sim_error(e: SimError, origin: &str) -> anyhow::Error {
    match e {
        SimError::Diverged { .. } | SimError::InputRejected { .. } => {
            anyhow::anyhow!("{origin}: {e}")
        }
        SimError::Recording { ref source, .. } => {
            anyhow::anyhow!("{origin}: {e}: {}", source.inner())
        }
        other => bad_input(format!("{origin}: {other}")),
    }
}
