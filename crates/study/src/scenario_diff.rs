//! Two scenarios compared field by field: every key of the scenario as its
//! TOML file writes it (tables flattened to dotted paths, lists of tables
//! indexed, `disturbance.sine[0].amplitude`), and the fields whose values
//! differ. The report's table of what the tuned runs change besides the
//! gains is this, computed from the scenarios as run, never typed.

use crate::scenario_text::float_text;
use hexadob_sim::Scenario;
use std::collections::BTreeMap;

/// Why a scenario could not be flattened.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioDiffError {
    /// The scenario could not be serialized.
    #[error("cannot write the scenario as TOML values")]
    Serialize(#[source] toml::ser::Error),
}

/// The fields that name or describe a scenario rather than set it up: left
/// out of the comparison.
pub const LABEL_FIELDS: [&str; 2] = ["name", "description"];

/// Every field of `scenario` (but [`LABEL_FIELDS`]) as `path → value text`,
/// in path order. A list of tables is written as its length (`gust` →
/// `1 entry`, `none` when empty) and per entry (`gust[0].seed`); numbers as
/// in `scenario.toml`.
pub fn flatten(scenario: &Scenario) -> Result<BTreeMap<String, String>, ScenarioDiffError> {
    let value = toml::Value::try_from(scenario).map_err(ScenarioDiffError::Serialize)?;
    let mut out = BTreeMap::new();
    if let toml::Value::Table(table) = value {
        for (key, v) in table {
            if !LABEL_FIELDS.contains(&key.as_str()) {
                flatten_into(&mut out, key, &v);
            }
        }
    }
    Ok(out)
}

fn flatten_into(out: &mut BTreeMap<String, String>, path: String, v: &toml::Value) {
    match v {
        toml::Value::Table(t) => {
            for (key, inner) in t {
                flatten_into(out, format!("{path}.{key}"), inner);
            }
        }
        toml::Value::Array(items) if items.is_empty() => {
            out.insert(path, "none".to_owned());
        }
        toml::Value::Array(items) if items.iter().any(toml::Value::is_table) => {
            let count = match items.len() {
                1 => "1 entry".to_owned(),
                n => format!("{n} entries"),
            };
            out.insert(path.clone(), count);
            for (i, item) in items.iter().enumerate() {
                flatten_into(out, format!("{path}[{i}]"), item);
            }
        }
        other => {
            out.insert(path, value_text(other));
        }
    }
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => float_text(*x),
        toml::Value::Array(items) => format!(
            "[{}]",
            items.iter().map(value_text).collect::<Vec<_>>().join(", ")
        ),
        other => other.to_string(),
    }
}

/// One field that differs between scenarios.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldDiff {
    /// Dotted path, as in `scenario.toml` (`actuators.model`).
    pub field: String,
    /// Its value in each scenario, in the order given ([`ABSENT`] where a
    /// scenario has no such field: an optional one left to its default, or
    /// a second gust).
    pub values: Vec<String>,
}

/// What a scenario without the field shows in a [`FieldDiff`].
pub const ABSENT: &str = "not set";

/// The fields whose values are not the same in every one of `scenarios`, in
/// path order, with each scenario's value.
pub fn differing_fields(scenarios: &[&Scenario]) -> Result<Vec<FieldDiff>, ScenarioDiffError> {
    let flat: Vec<BTreeMap<String, String>> = scenarios
        .iter()
        .map(|s| flatten(s))
        .collect::<Result<_, _>>()?;
    let mut keys: Vec<&String> = flat.iter().flat_map(BTreeMap::keys).collect();
    keys.sort();
    keys.dedup();
    Ok(keys
        .into_iter()
        .filter_map(|k| {
            let values: Vec<String> = flat
                .iter()
                .map(|f| f.get(k).cloned().unwrap_or_else(|| ABSENT.to_owned()))
                .collect();
            (values.iter().any(|v| *v != values[0])).then(|| FieldDiff {
                field: k.clone(),
                values,
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_sim::disturbance::{GustSpec, SineSpec};
    use hexadob_sim::scenario::ActuatorModel;

    #[test]
    fn the_same_scenario_differs_in_nothing_and_labels_are_left_out() {
        let a = Scenario::default();
        let mut b = a.clone();
        b.name = "other".into();
        b.description = "another".into();
        assert_eq!(differing_fields(&[&a, &b]).unwrap(), []);
        let flat = flatten(&a).unwrap();
        assert!(flat.contains_key("controller.q_diag"));
        assert!(!flat.contains_key("name"));
    }

    #[test]
    fn every_changed_field_is_listed_with_each_value() {
        let a = Scenario::default();
        let mut b = a.clone();
        b.actuators.model = ActuatorModel::Rotors;
        b.controller.observer_bandwidth_rad_s[2] = 8.0;
        b.simulation.settle_time_s = Some(15.0);
        b.disturbance.sine = vec![SineSpec::eq48()];
        b.disturbance.gust.push(GustSpec {
            std_dev: [1.0; 3],
            correlation_time_s: [2.0; 3],
            seed: 11,
            sample_period_s: 0.01,
        });
        let c = a.clone();
        let d = differing_fields(&[&a, &b, &c]).unwrap();
        let field = |name: &str| {
            d.iter()
                .find(|f| f.field == name)
                .unwrap_or_else(|| panic!("{name} not in {d:?}"))
                .values
                .clone()
        };
        assert_eq!(field("actuators.model")[1], "\"rotors\"");
        assert_eq!(field("actuators.model")[0], field("actuators.model")[2]);
        let g = a.controller.observer_bandwidth_rad_s;
        assert_eq!(
            field("controller.observer_bandwidth_rad_s")[1],
            format!("[{}, {}, 8.0]", float_text(g[0]), float_text(g[1]))
        );
        assert_eq!(field("simulation.settle_time_s"), [ABSENT, "15.0", ABSENT]);
        assert_eq!(field("disturbance.gust[0].seed"), [ABSENT, "11", ABSENT]);
        let gusts = a.disturbance.gust.len();
        let count = |n: usize| match n {
            0 => "none".to_owned(),
            1 => "1 entry".to_owned(),
            n => format!("{n} entries"),
        };
        assert_eq!(
            field("disturbance.gust"),
            [count(gusts), count(gusts + 1), count(gusts)]
        );
        // Nothing else differs.
        let fields: Vec<&str> = d.iter().map(|f| f.field.as_str()).collect();
        assert!(
            fields.iter().all(|f| f.starts_with("actuators.model")
                || f.starts_with("controller.observer")
                || f.starts_with("simulation.settle")
                || f.starts_with("disturbance.")),
            "{fields:?}"
        );
    }
}
