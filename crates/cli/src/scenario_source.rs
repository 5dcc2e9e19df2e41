//! Where a command's scenario comes from (`--preset NAME` or a TOML file),
//! and sorting simulator errors into bad input (exit 2) and failed runs
//! (exit 1). Reading the scenario and its disturbance series files, and the
//! copies a run folder keeps of them, is
//! [`hexadob_report::folder::scenario_files`].

use crate::exit::bad_input;
use crate::presets;
use clap::Args;
pub use hexadob_report::folder::scenario_files::{
    plain_file_name, write_copies, ScenarioFiles as LoadedScenario,
};
use hexadob_sim::SimError;
use std::path::{Path, PathBuf};

/// The scenario argument of every command that takes one (`design`, `simulate`, `bench`,
/// `montecarlo`): exactly one of a preset name or a scenario file.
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

impl ScenarioArgs {
    /// Loads the preset or file; series files are resolved relative to the
    /// scenario file's directory (for a preset: the current directory).
    /// Every error is bad input and names the file, line or field.
    pub fn load(&self) -> anyhow::Result<LoadedScenario> {
        let loaded = match (&self.preset, &self.scenario) {
            (Some(name), _) => LoadedScenario::new(
                presets::scenario(name)?,
                Path::new(""),
                format!("preset {name}"),
                name.clone(),
            ),
            (None, Some(path)) => LoadedScenario::from_file(path),
            (None, None) => return Err(bad_input("give a scenario file or --preset NAME")),
        };
        loaded.map_err(bad_input)
    }
}

/// A fresh simulation of `loaded` (designs the controller).
pub fn simulation(loaded: &LoadedScenario) -> anyhow::Result<hexadob_sim::Simulation> {
    loaded
        .simulation()
        .map_err(|e| sim_error(e, &loaded.origin))
}

/// A simulator error of `loaded`'s run ([`sim_error`]); the divergence of a
/// campaign run that is expected to diverge (the torque-entry run of `reproduce`,
/// [`hexadob_study::campaign::expected_divergence`]) says so.
pub fn run_error(loaded: &LoadedScenario, e: SimError) -> anyhow::Error {
    let expected = match e {
        SimError::Diverged { .. } => {
            hexadob_study::campaign::expected_divergence(&loaded.scenario.name)
        }
        _ => None,
    };
    let err = sim_error(e, &loaded.origin);
    match expected {
        Some(why) => err.context(format!("the run diverged, as expected ({why})")),
        None => err,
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
