//! The scenario presets compiled into the binary.
//!
//! Each preset is a TOML scenario file in the repository's `presets/`
//! directory, embedded with `include_str!` so that the binary works anywhere.
//! The preset's name is its file name without `.toml` (and equals the
//! scenario's `name`); its description is the scenario's `description`.
//!
//! To add a preset, put `presets/NAME.toml` in the repository and add one
//! line `"NAME",` to the list in [`PRESETS`]. A unit test fails if a file in
//! `presets/` is not listed.

use crate::exit::bad_input;
use hexadob_sim::Scenario;

/// A built-in scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preset {
    /// The preset's name: its file name without `.toml`.
    pub name: &'static str,
    /// The file's text, comments included.
    pub text: &'static str,
}

/// Embeds `presets/NAME.toml` for each listed name.
macro_rules! presets {
    ($($name:literal,)*) => {
        &[$(Preset {
            name: $name,
            text: include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../presets/", $name, ".toml")),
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
];

impl Preset {
    /// The preset parsed and validated.
    pub fn scenario(&self) -> anyhow::Result<Scenario> {
        Scenario::from_toml_str(self.text)
            .map_err(|e| bad_input(format!("preset {}: {e}", self.name)))
    }

    /// The scenario's one-line description, or why the preset cannot be read.
    pub fn description(&self) -> String {
        match self.scenario() {
            Ok(s) => s.description,
            Err(e) => format!("(unusable: {e:#})"),
        }
    }
}

/// The preset called `name`, or a bad-input error listing the known names.
pub fn find(name: &str) -> anyhow::Result<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name).ok_or_else(|| {
        let known: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        bad_input(format!(
            "unknown preset `{name}`; known presets: {}",
            known.join(", ")
        ))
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
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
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
    fn unknown_name_is_bad_input_listing_the_known_ones() {
        let err = find("nope").unwrap_err();
        assert_eq!(crate::exit::code_for(&err), crate::exit::EXIT_BAD_INPUT);
        let msg = err.to_string();
        assert!(msg.contains("`nope`") && msg.contains("paper-case3-aggressive"));
        assert_eq!(find("paper-case2-hover").unwrap().name, "paper-case2-hover");
    }
}
