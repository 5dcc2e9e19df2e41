//! The tuned presets' LQR weights generated from their rule.
//!
//! The `q_diag` and `r_diag` lines of `presets/tuned-case{2,3}-{hover,aggressive}.toml`
//! are not typed in: they are Bryson's rule ([`crate::tuning::bryson_weights`], eq. 20)
//! applied to [`BrysonSpec::project_tuned`] on the preset's own nominal vehicle, each
//! weight rounded to [`SIGNIFICANT_DIGITS`] significant digits and written by
//! [`crate::scenario_text::float_text`]. [`regenerate`] rewrites a preset's text with the
//! rule's lines; a unit test checks that every checked-in tuned preset is its own
//! regeneration, so the file and the rule cannot drift apart.

use crate::campaign::{preset_name, Half, Mission};
use crate::scenario_text::float_text;
use crate::tuning::{bryson_weights, BrysonSpec};
use hexadob_sim::{Scenario, SimError, VehicleParams};

/// Significant digits the presets keep of each generated weight.
pub const SIGNIFICANT_DIGITS: usize = 10;

/// The names of the presets whose weights the rule generates, in campaign order.
pub fn tuned_preset_names() -> Vec<String> {
    Half::Tuned
        .cases()
        .iter()
        .flat_map(|&case| {
            [Mission::Hover, Mission::Aggressive].map(|m| preset_name(Half::Tuned, case, m))
        })
        .collect()
}

/// `x` rounded to [`SIGNIFICANT_DIGITS`] significant digits (the nearest `f64` to the
/// rounded decimal).
pub fn rounded(x: f64) -> f64 {
    format!("{x:.prec$e}", prec = SIGNIFICANT_DIGITS - 1)
        .parse()
        .unwrap_or(x)
}

/// The rule's weights for `vehicle` as the presets hold them: (q_diag, r_diag), each
/// rounded by [`rounded`].
pub fn preset_weights(
    spec: &BrysonSpec,
    vehicle: &VehicleParams,
) -> Result<([f64; 9], [f64; 3]), SimError> {
    let (q, r) = bryson_weights(spec, vehicle)?;
    Ok((q.map(rounded), r.map(rounded)))
}

/// `key = [a, b, …]` with [`float_text`] for each number.
fn array_line(key: &str, values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&x| float_text(x)).collect();
    format!("{key} = [{}]", items.join(", "))
}

/// Why a preset's text could not be regenerated.
#[derive(Debug, thiserror::Error)]
pub enum RegenerateError {
    /// The text is not a valid scenario.
    #[error("the preset is not a valid scenario")]
    Scenario(#[source] SimError),
    /// The rule refused its spec on the preset's vehicle.
    #[error("Bryson's rule refused the spec on the preset's vehicle")]
    Rule(#[source] SimError),
    /// The `[controller]` section lacks a line the rule writes.
    #[error("the [controller] section has no `{key} = [...]` line")]
    MissingLine {
        /// `q_diag` or `r_diag`.
        key: &'static str,
    },
}

/// `text` with the `q_diag` and `r_diag` lines of its `[controller]` section replaced by
/// the rule's ([`preset_weights`] on the scenario's nominal vehicle); every other line
/// as it is.
pub fn regenerate(text: &str, spec: &BrysonSpec) -> Result<String, RegenerateError> {
    let scenario = Scenario::from_toml_str(text).map_err(RegenerateError::Scenario)?;
    let (q, r) = preset_weights(spec, &scenario.vehicle).map_err(RegenerateError::Rule)?;
    let mut lines: Vec<(&'static str, String, bool)> = vec![
        ("q_diag", array_line("q_diag", &q), false),
        ("r_diag", array_line("r_diag", &r), false),
    ];
    let mut section = "";
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') {
            section = trimmed;
        }
        let generated = lines.iter_mut().find(|(key, _, _)| {
            section.starts_with("[controller]")
                && trimmed
                    .strip_prefix(key)
                    .is_some_and(|rest| rest.trim_start().starts_with('='))
        });
        match generated {
            Some((_, new, seen)) => {
                *seen = true;
                out.push_str(new);
                if line.ends_with('\n') {
                    out.push('\n');
                }
            }
            None => out.push_str(line),
        }
    }
    match lines.iter().find(|(_, _, seen)| !seen) {
        Some((key, _, _)) => Err(RegenerateError::MissingLine { key }),
        None => Ok(out),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::find;

    #[test]
    fn every_tuned_preset_holds_the_rules_weights() {
        let names = tuned_preset_names();
        assert_eq!(
            names,
            [
                "tuned-case2-hover",
                "tuned-case2-aggressive",
                "tuned-case3-hover",
                "tuned-case3-aggressive"
            ]
        );
        let spec = BrysonSpec::project_tuned();
        for name in &names {
            let preset = find(name).unwrap();
            let generated = regenerate(preset.text, &spec).unwrap();
            assert!(
                generated == preset.text,
                "presets/{name}.toml is not the rule's output; its [controller] weights \
                 should read:\n{}",
                generated
                    .lines()
                    .filter(|l| l.starts_with("q_diag") || l.starts_with("r_diag"))
                    .collect::<Vec<_>>()
                    .join("\n")
            );
            // The values flown are the rule's, rounded, bit for bit.
            let s = preset.scenario().unwrap();
            let (q, r) = preset_weights(&spec, &s.vehicle).unwrap();
            assert_eq!(s.controller.q_diag, q, "{name}");
            assert_eq!(s.controller.r_diag, r, "{name}");
        }
    }

    #[test]
    fn rounding_keeps_ten_significant_digits() {
        assert_eq!(rounded(51.293_849_220_6), 51.293_849_22);
        assert_eq!(rounded(1.882_858_886_4e-13), 1.882_858_886e-13);
        assert_eq!(rounded(32.828_063_500_1), 32.828_063_5);
        assert_eq!(rounded(0.25), 0.25);
        assert_eq!(rounded(-123_456_789_049.0), -123_456_789_000.0);
    }

    #[test]
    fn regenerate_replaces_only_the_controller_weights() {
        let spec = BrysonSpec::project_tuned();
        let text =
            "name = \"x\"\n[controller]\nq_diag = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n\
                    r_diag = [1.0, 1.0, 1.0]  # old\nrate_hz = 1000.0\n";
        let out = regenerate(text, &spec).unwrap();
        let (q, r) = preset_weights(&spec, &VehicleParams::table1()).unwrap();
        let mut lines = out.lines();
        assert_eq!(lines.next(), Some("name = \"x\""));
        assert_eq!(lines.next(), Some("[controller]"));
        assert_eq!(lines.next(), Some(array_line("q_diag", &q).as_str()));
        assert_eq!(lines.next(), Some(array_line("r_diag", &r).as_str()));
        assert_eq!(lines.next(), Some("rate_hz = 1000.0"));
        assert_eq!(lines.next(), None);
        let missing = regenerate("name = \"x\"\n[controller]\nrate_hz = 1000.0\n", &spec);
        assert!(matches!(
            missing,
            Err(RegenerateError::MissingLine { key: "q_diag" })
        ));
        assert!(matches!(
            regenerate("bogus = 1\n", &spec),
            Err(RegenerateError::Scenario(_))
        ));
    }
}
