//! The built-in scenario presets of `hexadob-study`, with their errors as bad
//! input (exit code 2).

use crate::exit::bad_input_error;
use hexadob_sim::Scenario;
pub use hexadob_study::presets::{Preset, PRESETS};

/// The preset called `name`, or a bad-input error listing the known names.
pub fn find(name: &str) -> anyhow::Result<&'static Preset> {
    hexadob_study::presets::find(name).map_err(bad_input_error)
}

/// The preset called `name`, parsed and validated.
pub fn scenario(name: &str) -> anyhow::Result<Scenario> {
    find(name)?.scenario().map_err(bad_input_error)
}

/// The preset's one-line description, or why it cannot be read.
pub fn description(preset: &Preset) -> String {
    match preset.scenario() {
        Ok(s) => s.description,
        Err(e) => format!("(unusable: {:#})", anyhow::Error::new(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_name_is_bad_input_listing_the_known_ones() {
        let err = find("nope").unwrap_err();
        assert_eq!(crate::exit::code_for(&err), crate::exit::EXIT_BAD_INPUT);
        let msg = err.to_string();
        assert!(msg.contains("`nope`") && msg.contains("paper-case3-aggressive"));
        assert_eq!(find("paper-case2-hover").unwrap().name, "paper-case2-hover");
        assert_eq!(
            scenario("paper-case2-hover").unwrap().name,
            "paper-case2-hover"
        );
    }

    #[test]
    fn every_preset_has_its_description() {
        for p in PRESETS {
            assert_eq!(description(p), p.scenario().unwrap().description);
        }
    }
}
