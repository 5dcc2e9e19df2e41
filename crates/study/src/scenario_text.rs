//! A scenario as a complete, commented TOML file: what `hexadob presets show` prints, so
//! that a user can switch on rotors, sensors or a disturbance by editing one value.
//!
//! Every section and key is written out, defaults included (the one key whose default
//! depends on another, `simulation.settle_time_s`, is written as a comment with the value
//! it takes); each section opens with a comment saying what it holds, every key with a
//! fixed set of values lists them beside it, and numbers are written as a reader expects
//! them: scientific notation below 10⁻³ and from 10⁵ up (`1.882858886e-13`), plain
//! decimals between, each the shortest text that reads back as the same `f64`. The text
//! parses back to the same scenario.
//!
//! The keys and their order are the scenario's serialization ([`Scenario::to_toml_string`]);
//! this module re-renders its values and adds the comments.

use hexadob_sim::{Scenario, SimError};

/// What each section holds: the comment lines written above its header.
const SECTIONS: &[(&str, &str)] = &[
    (
        "vehicle",
        "The nominal vehicle of Table 1, SI units: the controller is designed for it.",
    ),
    (
        "actuators",
        "How u reaches the plant: \"ideal\" (J⁻¹τ = V·u, eq. 11), or \"rotors\": six rotors\n\
         with speed limits and a first-order motor lag, u allocated by the mixer (eqs. 8–10).",
    ),
    (
        "uncertainty",
        "The true vehicle against the nominal one: input_gain_scale multiplies V (eq. 12);\n\
         [uncertainty.vehicle] scales the true vehicle's mass, arm, coefficients and inertia.",
    ),
    (
        "uncertainty.vehicle",
        "Factors on the true vehicle's parameters (1 = nominal).",
    ),
    (
        "disturbance",
        "The external disturbance w (eq. 48): entry = \"input\" adds w to u (rad²/s²),\n\
         \"torque\" makes it a body torque (N·m). Components, any number of each, summed:\n\
         [[disturbance.sine]] amplitude, frequency_rad_s, phase_rad;\n\
         [[disturbance.constant]] value; [[disturbance.step]] time_s, value;\n\
         [[disturbance.gust]] std_dev, correlation_time_s, seed, sample_period_s (Gauss–Markov);\n\
         [[disturbance.series]] file (CSV with columns t_s, w_phi, w_theta, w_psi).",
    ),
    (
        "disturbance.sine",
        "w = amplitude · sin(frequency_rad_s · t + phase_rad), per axis.",
    ),
    ("disturbance.constant", "w = value from t = 0, per axis."),
    (
        "disturbance.step",
        "w = value from t = time_s on, per axis.",
    ),
    (
        "disturbance.gust",
        "First-order Gauss–Markov turbulence per axis: std_dev, correlation_time_s, drawn\n\
         every sample_period_s from its own seed.",
    ),
    (
        "disturbance.series",
        "w read from a CSV file (relative to this file), linear between its rows.",
    ),
    (
        "sensors",
        "What the controller measures: white gyro noise and bias, attitude noise, a delay\n\
         in controller samples, noise drawn from seed; all zero for ideal sensors.",
    ),
    (
        "reference",
        "The attitude to track: \"hover\" holds attitude_deg; \"square\" is eq. 47, square\n\
         waves of amplitude_deg and period_s, shifted by phase_s, through the prefilter\n\
         1/(τs + 1)² with τ = prefilter_time_constant_s.",
    ),
    (
        "controller",
        "The controller: kind, the LQR weights Q (9, on x1, x2, x3) and r (3) of eq. 20, the\n\
         observer bandwidths g of eq. 29 (\"lqr+dob\"), its discretisation and start, the\n\
         rate, the arithmetic, the PID baseline's bandwidths and the pitch guard.",
    ),
    (
        "simulation",
        "The run: duration, plant RK4 steps per controller step, every how many samples one\n\
         is recorded, the start of the ultimate-bound window, the initial state and the\n\
         pitch beyond which the run stops as diverged.",
    ),
    (
        "failure",
        "When a Monte Carlo run counts as failed (besides diverging).",
    ),
    (
        "dispersion",
        "A Monte Carlo draw: field (a path such as uncertainty.vehicle.inertia), distribution\n\
         and its parameters (low, high; mean, std_dev; values, weights), per_axis.",
    ),
];

/// Keys that take one of a fixed set of values, and those values.
pub const CHOICES: &[(&str, &str, &[&str])] = &[
    ("actuators", "model", &["ideal", "rotors"]),
    ("disturbance", "entry", &["input", "torque"]),
    ("reference", "kind", &["hover", "square"]),
    ("controller", "kind", &["lqr", "lqr+dob", "pid"]),
    ("controller", "discretization", &["euler", "rk4", "ab2"]),
    ("controller", "precision", &["f32", "f64"]),
    ("controller", "observer_start", &["zero", "bumpless"]),
    (
        "dispersion",
        "distribution",
        &[
            "uniform",
            "normal",
            "truncated-normal",
            "log-uniform",
            "choice",
        ],
    ),
];

/// Why a scenario could not be written as text.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioTextError {
    /// The scenario could not be serialized.
    #[error("cannot write the scenario as TOML")]
    Serialize(#[source] SimError),
}

/// `x` as TOML: scientific notation for 0 < |x| < 10⁻³ and |x| ≥ 10⁵, decimals otherwise,
/// always the shortest text that reads back as `x`.
pub fn float_text(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x:?}")
    }
}

/// A value as TOML with [`float_text`] for its numbers; `None` for what is written as it is
/// (strings, dates, inline tables).
fn value_text(v: &toml::Value) -> Option<String> {
    match v {
        toml::Value::Float(x) => Some(float_text(*x)),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Boolean(b) => Some(b.to_string()),
        toml::Value::Array(items) => {
            let parts: Option<Vec<String>> = items
                .iter()
                .map(|item| match item {
                    toml::Value::String(_) => Some(item.to_string()),
                    other => value_text(other),
                })
                .collect();
            parts.map(|p| format!("[{}]", p.join(", ")))
        }
        toml::Value::String(_) | toml::Value::Datetime(_) | toml::Value::Table(_) => None,
    }
}

fn comment_lines(out: &mut String, text: &str) {
    for line in text.lines() {
        out.push_str("# ");
        out.push_str(line);
        out.push('\n');
    }
}

/// The scenario as a complete, commented TOML file (module doc), after `header` (comment
/// lines, written first as they are).
pub fn commented_toml(scenario: &Scenario, header: &str) -> Result<String, ScenarioTextError> {
    let plain = scenario
        .to_toml_string()
        .map_err(ScenarioTextError::Serialize)?;
    let mut out = String::from(header);
    if !header.is_empty() && !header.ends_with('\n') {
        out.push('\n');
    }
    comment_lines(
        &mut out,
        "Every section and key of a scenario, defaults written out; edit any value\n\
         (`hexadob simulate FILE`). name: the scenario's name (simulate's default output\n\
         folder is out/<name>); description: one line for `hexadob presets`.",
    );
    let mut section = String::new();
    for line in plain.lines() {
        let trimmed = line.trim();
        if let Some(name) = trimmed
            .strip_prefix("[[")
            .and_then(|s| s.strip_suffix("]]"))
            .or_else(|| trimmed.strip_prefix('[').and_then(|s| s.strip_suffix(']')))
        {
            section = name.to_owned();
            if let Some((_, text)) = SECTIONS.iter().find(|(s, _)| *s == name) {
                comment_lines(&mut out, text);
            }
            out.push_str(line);
            out.push('\n');
            if name == "simulation" && scenario.simulation.settle_time_s.is_none() {
                out.push_str(&format!(
                    "# settle_time_s = {}  # default: half of duration_s; set it to fix the window\n",
                    float_text(scenario.simulation.settle_time_s())
                ));
            }
            continue;
        }
        let Some((key, value)) = line.split_once(" = ") else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        // A value that does not stand on its line alone is written as it is.
        let text = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|parsed| parsed.get("v").and_then(value_text))
            .unwrap_or_else(|| value.to_owned());
        out.push_str(key);
        out.push_str(" = ");
        out.push_str(&text);
        if let Some((_, _, choices)) = CHOICES
            .iter()
            .find(|(s, k, _)| *s == section && *k == key.trim())
        {
            let quoted: Vec<String> = choices.iter().map(|c| format!("\"{c}\"")).collect();
            out.push_str("  # ");
            out.push_str(&quoted.join(" | "));
        }
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::PRESETS;

    #[test]
    fn floats_are_scientific_outside_a_thousandth_to_a_hundred_thousand() {
        assert_eq!(float_text(1.882858886e-13), "1.882858886e-13");
        assert_eq!(float_text(2.8625e-7), "2.8625e-7");
        assert_eq!(float_text(-4.6e6), "-4.6e6");
        assert_eq!(float_text(1e5), "1e5");
        assert_eq!(float_text(99999.5), "99999.5");
        assert_eq!(float_text(1e-3), "0.001");
        assert_eq!(float_text(-1e-3), "-0.001");
        assert_eq!(float_text(0.00099), "9.9e-4");
        assert_eq!(float_text(0.0), "0.0");
        assert_eq!(float_text(30.0), "30.0");
        assert_eq!(float_text(f64::INFINITY), "inf");
        assert_eq!(float_text(f64::NEG_INFINITY), "-inf");
        assert_eq!(float_text(f64::NAN), "nan");
        for x in [
            1.882858886e-13,
            0.1 + 0.2,
            std::f64::consts::TAU,
            1e300,
            -5e-324,
        ] {
            let back: toml::Table = toml::from_str(&format!("v = {}", float_text(x))).unwrap();
            assert_eq!(back["v"].as_float(), Some(x));
        }
    }

    #[test]
    fn every_preset_shows_complete_and_parses_back_to_the_same_scenario() {
        for p in PRESETS {
            let scenario = p.scenario().unwrap();
            let text = commented_toml(&scenario, "# header\n").unwrap();
            let back = Scenario::from_toml_str(&text)
                .unwrap_or_else(|e| panic!("{}: {e}\n{text}", p.name));
            assert_eq!(back, scenario, "{}", p.name);
            assert!(text.starts_with("# header\n"));
            for section in [
                "[vehicle]",
                "[actuators]",
                "[uncertainty]",
                "[uncertainty.vehicle]",
                "[disturbance]",
                "[sensors]",
                "[reference]",
                "[controller]",
                "[simulation]",
                "[failure]",
            ] {
                let at = text
                    .find(&format!("\n{section}\n"))
                    .unwrap_or_else(|| panic!("{}: no {section}", p.name));
                let before = text[..at].lines().last().unwrap_or("");
                assert!(
                    before.starts_with("# "),
                    "{}: {section} uncommented",
                    p.name
                );
            }
            assert!(
                !text.contains("0.0000"),
                "{}: a small number in plain decimals\n{text}",
                p.name
            );
        }
    }

    #[test]
    fn small_and_large_numbers_are_written_as_scientific() {
        let p = crate::presets::find("tuned-case3-aggressive").unwrap();
        let text = commented_toml(&p.scenario().unwrap(), "").unwrap();
        assert!(text.contains("thrust_coeff_n_s2 = 2.8625e-7\n"), "{text}");
        assert!(text.contains("r_diag = [1.882858886e-13, "), "{text}");
        assert!(text.contains("mass_kg = 1.52\n"), "{text}");
        assert!(
            text.contains("model = \"rotors\"  # \"ideal\" | \"rotors\"\n"),
            "{text}"
        );
        // settle_time_s is given there; the default is written as a comment where it is not.
        assert!(text.contains("\nsettle_time_s = 15.0\n"), "{text}");
        let mut s = p.scenario().unwrap();
        s.simulation.settle_time_s = None;
        s.simulation.duration_s = 12.0;
        let text = commented_toml(&s, "").unwrap();
        assert!(
            text.contains("\n# settle_time_s = 6.0  # default"),
            "{text}"
        );
        assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    }

    #[test]
    fn every_listed_choice_is_accepted_and_others_are_not() {
        for (section, key, choices) in CHOICES {
            for value in choices.iter().copied().chain(["no-such-value"]) {
                let ok = if *section == "dispersion" {
                    toml::Value::String(value.to_owned())
                        .try_into::<hexadob_sim::dispersion::DistributionName>()
                        .is_ok()
                } else {
                    let toml = format!("[{section}]\n{key} = \"{value}\"\n");
                    Scenario::from_toml_str(&toml).is_ok()
                };
                assert_eq!(ok, value != "no-such-value", "{section}.{key} = {value}");
            }
        }
    }
}
