//! The built-in scenario presets, owned by this crate.
//!
//! Each preset is a TOML scenario file in this crate's `presets/` folder,
//! embedded with `include_str!` so that every program built on the crate
//! works anywhere. The preset's name is its file name without `.toml` (and
//! equals the scenario's `name`); its description is the scenario's
//! `description`.
//!
//! To add a preset, put `presets/NAME.toml` in this crate and add one line
//! `"NAME",` to the list in [`PRESETS`]. A unit test fails if a file in
//! `presets/` is not listed.

use crate::scenario_text;
use hexadob_sim::{Scenario, SimError};

/// A built-in scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preset {
    /// The preset's name: its file name without `.toml`.
    pub name: &'static str,
    /// The file's text, comments included.
    pub text: &'static str,
}

/// Why a preset could not be found or read.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// No preset has this name.
    #[error("unknown preset `{name}`; known presets: {}", known.join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
        /// Every preset's name, in listing order.
        known: Vec<&'static str>,
    },
    /// The preset's file is not a valid scenario.
    #[error("preset {name}")]
    Invalid {
        /// The preset's name.
        name: &'static str,
        /// Why the scenario is not valid.
        #[source]
        source: SimError,
    },
}

/// Embeds `presets/NAME.toml` for each listed name.
macro_rules! presets {
    ($($name:literal,)*) => {
        &[$(Preset {
            name: $name,
            text: include_str!(concat!("../presets/", $name, ".toml")),
        },)*]
    };
}

/// Every preset, in the order `hexadob presets` lists them (one line each).
pub const PRESETS: &[Preset] = presets![
    "paper-case1-hover",
    "paper-case1-aggressive",
    "paper-case2-hover",
    "paper-case2-aggressive",
    "paper-case3-hover",
    "paper-case3-aggressive",
    "paper-case3-hover-dispersed",
    "tuned-case2-hover",
    "tuned-case2-aggressive",
    "tuned-case3-hover",
    "tuned-case3-aggressive",
    "hexa-x-550",
    "quad-x-250",
    "hexa-x-rotor-out-known",
    "paper-hexa-rotor-out",
    "octa-x-rotor-out",
];

impl Preset {
    /// The preset parsed and validated.
    pub fn scenario(&self) -> Result<Scenario, PresetError> {
        Scenario::from_toml_str(self.text).map_err(|source| PresetError::Invalid {
            name: self.name,
            source,
        })
    }

    /// The comment lines that open the preset's file (where it comes from, how its numbers
    /// were chosen).
    pub fn header(&self) -> &'static str {
        let end = self
            .text
            .lines()
            .take_while(|l| l.starts_with('#') || l.trim().is_empty())
            .map(|l| l.len() + 1)
            .sum::<usize>()
            .min(self.text.len());
        &self.text[..end]
    }

    /// The preset as a complete, commented scenario file: its header, then every section and
    /// key with defaults written out ([`crate::scenario_text`]). It parses back to
    /// [`Preset::scenario`].
    pub fn complete_text(&self) -> Result<String, PresetError> {
        let scenario = self.scenario()?;
        scenario_text::commented_toml(&scenario, self.header()).map_err(|e| match e {
            scenario_text::ScenarioTextError::Serialize(source) => PresetError::Invalid {
                name: self.name,
                source,
            },
        })
    }
}

/// The preset called `name`.
pub fn find(name: &str) -> Result<&'static Preset, PresetError> {
    PRESETS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| PresetError::Unknown {
            name: name.to_owned(),
            known: PRESETS.iter().map(|p| p.name).collect(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_preset_parses_and_is_named_after_its_file() {
        for p in PRESETS {
            let s = p.scenario().unwrap();
            assert_eq!(s.name, p.name, "preset file {}.toml", p.name);
            assert!(!s.description.is_empty(), "{} has no description", p.name);
            assert!(
                p.text.starts_with('#'),
                "{} lacks its comment lines",
                p.name
            );
        }
    }

    #[test]
    fn every_file_in_presets_is_listed_once() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                name.strip_suffix(".toml").map(str::to_owned)
            })
            .collect();
        on_disk.sort();
        let mut listed: Vec<String> = PRESETS.iter().map(|p| p.name.to_owned()).collect();
        listed.sort();
        assert_eq!(
            listed, on_disk,
            "add each presets/*.toml to PRESETS in src/presets.rs"
        );
    }

    #[test]
    fn the_complete_text_keeps_the_header_and_parses_back() {
        for p in PRESETS {
            let text = p.complete_text().unwrap();
            assert!(p.header().starts_with('#'), "{}", p.name);
            assert!(p
                .header()
                .lines()
                .all(|l| l.starts_with('#') || l.is_empty()));
            assert!(text.starts_with(p.header()), "{}", p.name);
            assert!(!p.text[p.header().len()..].starts_with('#'), "{}", p.name);
            assert_eq!(
                Scenario::from_toml_str(&text).unwrap(),
                p.scenario().unwrap()
            );
        }
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let msg = find("nope").unwrap_err().to_string();
        assert!(
            msg.contains("`nope`") && msg.contains("paper-case3-aggressive"),
            "{msg}"
        );
        assert_eq!(find("paper-case2-hover").unwrap().name, "paper-case2-hover");
    }
}
