//! One numeric scenario field swept by a single scalar, for the failure
//! boundary search of a campaign (`--find-limit`, issue 13).
//!
//! The field is named by a [`crate::field_path`] path, as `[[dispersion]]`
//! names it: `disturbance.sine[0].amplitude`, `sensors.delay_samples`,
//! `rotors.motor_time_constant_s`, `uncertainty.input_gain_scale`. What the
//! scalar x does depends on the field's numbers:
//!
//! | field | x | the field becomes |
//! |---|---|---|
//! | a float, or an array of floats (all entries together) | a multiplier m ≥ 0 | m × its value in the run (the drawn value when it is dispersed, else the nominal) |
//! | an integer (such as `sensors.delay_samples`) | a whole value n ≥ 0 | n (a multiplier of a delay of 0 samples could not move it) |
//!
//! Refused when the search is set up, each error naming the field and why: a
//! path that does not resolve, a field that is not a number or an array of
//! numbers (a string, a table, a boolean), an array of integers, the seeds
//! (each run draws its own), `[[dispersion]]` and `[failure]` (not properties
//! of the simulated case), a float field that is zero with no dispersion
//! (no multiplier moves it), and an integer field that is dispersed (the
//! search sets it). A value of x that makes the scenario invalid (a negative
//! time constant, a delay past its cap) is found by [`FieldScale::apply`],
//! with the scenario's own `validate()` message.

use crate::error::SimError;
use crate::field_path::{describe, FieldPath};
use crate::scenario::Scenario;
use hexadob_design::error::Num;
use toml::Value;

/// How the scalar x acts on the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScaleKind {
    /// x multiplies the float field (every entry of an array).
    Multiplier,
    /// x is the integer field's whole value.
    WholeValue,
}

impl ScaleKind {
    /// `"multiplier"` or `"value"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Multiplier => "multiplier",
            Self::WholeValue => "value",
        }
    }
}

/// A checked field of a scenario that a scalar sweeps (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldScale {
    field: FieldPath,
    kind: ScaleKind,
    nominal: Vec<f64>,
}

/// The error naming the swept field.
fn refuse(field: &str, reason: impl Into<String>) -> SimError {
    SimError::invalid(format!("limit field \"{field}\""), reason)
}

impl FieldScale {
    /// Checks `field` (a path) on `scenario`, whose `[[dispersion]]` entries
    /// say whether the field is dispersed.
    pub fn new(scenario: &Scenario, field: &str) -> Result<Self, SimError> {
        let path = FieldPath::parse(field).map_err(|reason| refuse(field, reason))?;
        match path.root_key() {
            "dispersion" | "failure" => {
                return Err(refuse(
                    field,
                    format!(
                        "is not a property of the simulated case: [{}] cannot be swept",
                        path.root_key()
                    ),
                ))
            }
            _ if path.last_key() == "seed" => {
                return Err(refuse(
                    field,
                    "is a seed: every run of a campaign draws its own seeds",
                ))
            }
            _ => {}
        }
        let dispersed = scenario
            .dispersion
            .iter()
            .any(|d| FieldPath::parse(&d.field).is_ok_and(|p| p.overlaps(&path)));
        let mut base = scenario.clone();
        base.dispersion.clear();
        // Seeds may exceed TOML's integers; the path cannot name them anyway.
        base.sensors.seed = 0;
        for gust in &mut base.disturbance.gust {
            gust.seed = 0;
        }
        let value = Value::try_from(&base).map_err(|e| SimError::Scenario {
            message: e.to_string(),
        })?;
        let target = path
            .resolve(&value)
            .map_err(|e| refuse(field, format!("cannot be resolved: {e}")))?;
        let not_numeric = |what: String| refuse(field, format!("is {what}, not a number"));
        let (kind, nominal) = match target {
            Value::Float(x) => (ScaleKind::Multiplier, vec![*x]),
            Value::Integer(n) => (ScaleKind::WholeValue, vec![*n as f64]),
            Value::Array(entries) => {
                let floats: Option<Vec<f64>> = entries
                    .iter()
                    .map(|e| match e {
                        Value::Float(x) => Some(*x),
                        _ => None,
                    })
                    .collect();
                match floats {
                    Some(v) if !v.is_empty() => (ScaleKind::Multiplier, v),
                    _ => {
                        let holds = entries
                            .first()
                            .map_or_else(|| "nothing".to_owned(), describe);
                        return Err(not_numeric(format!(
                            "an array of {} entries holding {holds}",
                            entries.len()
                        )));
                    }
                }
            }
            other => return Err(not_numeric(describe(other))),
        };
        match kind {
            ScaleKind::Multiplier if !dispersed && nominal.iter().all(|x| *x == 0.0) => {
                return Err(refuse(
                    field,
                    "is 0 in this scenario and not dispersed: no multiplier can change it",
                ))
            }
            ScaleKind::WholeValue if dispersed => return Err(refuse(
                field,
                "is dispersed: the search sets this integer's value, so remove its [[dispersion]]",
            )),
            _ => {}
        }
        Ok(Self {
            field: path,
            kind,
            nominal,
        })
    }

    /// The field's path.
    pub fn field(&self) -> &FieldPath {
        &self.field
    }

    /// How x acts on it.
    pub fn kind(&self) -> ScaleKind {
        self.kind
    }

    /// The field's nominal value(s) (one for a scalar), before any dispersion.
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// x of the nominal scenario: 1 for a multiplier, the nominal value for a
    /// whole value.
    pub fn nominal_x(&self) -> f64 {
        match self.kind {
            ScaleKind::Multiplier => 1.0,
            ScaleKind::WholeValue => self.nominal[0],
        }
    }

    /// `scenario` (a drawn run's, without dispersions, or the nominal one)
    /// with x applied to the field, validated. Errors: x negative, not finite
    /// or (for a whole value) not whole, naming the field; a scenario that
    /// refuses the new value, with its own message.
    pub fn apply(&self, scenario: &Scenario, x: f64) -> Result<Scenario, SimError> {
        let field = self.field.to_string();
        if !(x.is_finite() && x >= 0.0) {
            return Err(refuse(
                &field,
                format!(
                    "needs a finite non-negative {}, got {}",
                    self.kind.name(),
                    Num(x)
                ),
            ));
        }
        if self.kind == ScaleKind::WholeValue && (x.fract() != 0.0 || x > 4_294_967_295.0) {
            return Err(refuse(
                &field,
                format!("is an integer: its value must be whole, got {}", Num(x)),
            ));
        }
        // A run's seeds are u64 words, beyond TOML's integers: they go round
        // the serde value as 0 and are put back.
        let mut unseeded = scenario.clone();
        unseeded.sensors.seed = 0;
        for gust in &mut unseeded.disturbance.gust {
            gust.seed = 0;
        }
        let mut value = Value::try_from(&unseeded).map_err(|e| SimError::Scenario {
            message: e.to_string(),
        })?;
        let slot = self
            .field
            .resolve_mut(&mut value)
            .map_err(|e| refuse(&field, format!("cannot be resolved: {e}")))?;
        match (self.kind, slot) {
            (ScaleKind::WholeValue, slot) => *slot = Value::Integer(x as i64),
            (ScaleKind::Multiplier, Value::Float(v)) => *v *= x,
            (ScaleKind::Multiplier, Value::Array(entries)) => {
                for e in entries {
                    if let Value::Float(v) = e {
                        *v *= x;
                    }
                }
            }
            (ScaleKind::Multiplier, other) => {
                return Err(refuse(
                    &field,
                    format!("is {}, not a number", describe(other)),
                ))
            }
        }
        let mut scaled: Scenario =
            value
                .try_into()
                .map_err(|e: toml::de::Error| SimError::Scenario {
                    message: e.to_string(),
                })?;
        scaled.sensors.seed = scenario.sensors.seed;
        for (gust, seeded) in scaled
            .disturbance
            .gust
            .iter_mut()
            .zip(&scenario.disturbance.gust)
        {
            gust.seed = seeded.seed;
        }
        scaled.validate()?;
        Ok(scaled)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(text: &str) -> Scenario {
        Scenario::from_toml_str(text).unwrap()
    }

    const SINE: &str = r#"
        [[disturbance.sine]]
        amplitude = [70.0, 60.0, 5000.0]
        frequency_rad_s = [1.2, 1.2, 0.5]
    "#;

    #[test]
    fn a_multiplier_scales_every_entry_and_a_whole_value_replaces() {
        let s = scenario(SINE);
        let amp = FieldScale::new(&s, "disturbance.sine[0].amplitude").unwrap();
        assert_eq!(amp.kind(), ScaleKind::Multiplier);
        assert_eq!(amp.nominal(), [70.0, 60.0, 5000.0]);
        assert_eq!(amp.nominal_x(), 1.0);
        let scaled = amp.apply(&s, 0.5).unwrap();
        assert_eq!(scaled.disturbance.sine[0].amplitude, [35.0, 30.0, 2500.0]);
        assert_eq!(scaled.disturbance.sine[0].frequency_rad_s, [1.2, 1.2, 0.5]);

        let delay = FieldScale::new(&s, "sensors.delay_samples").unwrap();
        assert_eq!(delay.kind(), ScaleKind::WholeValue);
        assert_eq!(delay.nominal_x(), 0.0);
        assert_eq!(delay.apply(&s, 7.0).unwrap().sensors.delay_samples, 7);
        let e = delay.apply(&s, 2.5).unwrap_err().to_string();
        assert!(
            e.contains("sensors.delay_samples") && e.contains("whole"),
            "{e}"
        );
    }

    #[test]
    fn bad_fields_are_refused_naming_the_field_and_why() {
        let s = scenario(SINE);
        for (field, needle) in [
            ("name", "is a string, not a number"),
            ("sensors", "is a table, not a number"),
            ("sensors.nope", "has no field `nope`"),
            ("sensors.seed", "is a seed"),
            ("failure.max_ultimate_bound_deg", "cannot be swept"),
            ("disturbance.sine[0].phase_rad", "is 0 in this scenario"),
            ("a..b", "expected a key"),
        ] {
            let e = FieldScale::new(&s, field).unwrap_err().to_string();
            assert!(
                e.contains(&format!("limit field \"{field}\"")) && e.contains(needle),
                "{field}: {e}"
            );
        }
    }

    #[test]
    fn a_dispersed_integer_is_refused_and_a_dispersed_zero_float_is_not() {
        let delay = scenario(
            r#"
            [[dispersion]]
            field = "sensors.delay_samples"
            distribution = "choice"
            values = [0.0, 1.0]
            "#,
        );
        let e = FieldScale::new(&delay, "sensors.delay_samples")
            .unwrap_err()
            .to_string();
        assert!(e.contains("is dispersed"), "{e}");
        let phase = scenario(&format!(
            "{SINE}\n[[dispersion]]\nfield = \"disturbance.sine[0].phase_rad\"\n\
             distribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n"
        ));
        assert!(FieldScale::new(&phase, "disturbance.sine[0].phase_rad").is_ok());
    }

    #[test]
    fn a_run_s_seeds_beyond_toml_integers_are_kept() {
        let mut s = scenario(SINE);
        s.sensors.seed = u64::MAX;
        let amp = FieldScale::new(&s, "disturbance.sine[0].amplitude").unwrap();
        let scaled = amp.apply(&s, 2.0).unwrap();
        assert_eq!(scaled.sensors.seed, u64::MAX);
        assert_eq!(
            scaled.disturbance.sine[0].amplitude,
            [140.0, 120.0, 10000.0]
        );
    }

    #[test]
    fn values_the_scenario_refuses_say_so() {
        let s = scenario(SINE);
        let amp = FieldScale::new(&s, "disturbance.sine[0].amplitude").unwrap();
        for x in [-1.0, f64::NAN, f64::INFINITY] {
            let e = amp.apply(&s, x).unwrap_err().to_string();
            assert!(e.contains("finite non-negative multiplier"), "{e}");
        }
        let delay = FieldScale::new(&s, "sensors.delay_samples").unwrap();
        let e = delay.apply(&s, 1e9).unwrap_err().to_string();
        assert!(e.contains("delay_samples"), "{e}");
    }
}
