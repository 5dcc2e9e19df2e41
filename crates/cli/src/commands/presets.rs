//! `hexadob presets [list]` and `hexadob presets show NAME`.

use crate::presets::{self, PRESETS};
use crate::stdout::print;
use clap::{Args, Subcommand};

/// Arguments of `hexadob presets`.
#[derive(Debug, Args)]
pub struct PresetsArgs {
    /// What to do (default: list).
    #[command(subcommand)]
    pub action: Option<PresetsAction>,
}

/// `hexadob presets` subcommands.
#[derive(Debug, Subcommand)]
pub enum PresetsAction {
    /// List the built-in scenarios with their descriptions (the default).
    List,
    /// Print one built-in scenario as a complete, editable TOML file: every
    /// section and key with defaults written out, comments included.
    Show {
        /// Preset name, as listed by `hexadob presets`.
        name: String,
    },
}

/// Runs `hexadob presets`.
pub fn run(args: &PresetsArgs) -> anyhow::Result<()> {
    match &args.action {
        None | Some(PresetsAction::List) => print(&listing()),
        Some(PresetsAction::Show { name }) => print(
            &presets::find(name)?
                .complete_text()
                .map_err(crate::exit::bad_input_error)?,
        ),
    }
}

/// One line per preset: the name, padded, then the description.
fn listing() -> String {
    let width = PRESETS.iter().map(|p| p.name.len()).max().unwrap_or(0);
    PRESETS
        .iter()
        .map(|p| format!("{:<width$}  {}\n", p.name, presets::description(p)))
        .collect()
}
