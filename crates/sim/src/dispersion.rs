//! `[[dispersion]]`: the scenario fields a Monte Carlo campaign varies, run
//! by run, and the distributions they are drawn from.
//!
//! ```toml
//! [[dispersion]]
//! field = "uncertainty.vehicle.inertia"   # an array: one draw per entry, or per_axis = false
//! distribution = "uniform"                # uniform | normal | truncated-normal | log-uniform | choice
//! low = 0.85
//! high = 1.15
//! [[dispersion]]
//! field = "disturbance.sine[0].phase_rad"
//! distribution = "uniform"
//! low = 0.0
//! high = 6.283185307179586
//! ```
//!
//! Keys: `field` (a [`crate::field_path`] path to a number or an array of
//! numbers of the scenario), `distribution` and its parameters — `low`, `high`
//! (uniform, log-uniform), `mean`, `std_dev` (normal), all four
//! (truncated-normal), `values` and optional `weights` (choice) — and
//! `per_axis` (arrays only, default true: every entry gets its own draw;
//! false: one draw for all entries). A draw *replaces* the field's value. The
//! moments of each distribution are in [`crate::distributions`].
//!
//! Refused before any run, each error naming the entry, its field and the
//! reason: an unknown or malformed path; a field that is not a number (a
//! string, a table); an integer field (such as `sensors.delay_samples`) with a
//! distribution other than `choice` of integers; the seeds (every run draws
//! its own, [`crate::monte_carlo`]); two entries on the same number; missing,
//! superfluous or inconsistent parameters; and a distribution that can draw a
//! value making the scenario invalid (its bounds, or μ ± 6σ for a normal, or
//! any choice, checked with the scenario's own `validate()`, with the other
//! fields at their nominal values). Each run's scenario is validated again.

use crate::distributions::Distribution;
use crate::error::SimError;
use crate::field_path::{describe, FieldPath, ResolveErrorKind, Segment};
use crate::scenario::Scenario;
use hexadob_design::error::Num;
use serde::{Deserialize, Serialize};
use toml::Value;

/// Most `[[dispersion]]` entries a scenario may have.
pub const MAX_DISPERSIONS: usize = 256;
/// Most values of one `choice`.
pub const MAX_CHOICES: usize = 10_000;

/// The distribution's name in a `[[dispersion]]` entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistributionName {
    /// `low`, `high`.
    Uniform,
    /// `mean`, `std_dev`.
    Normal,
    /// `mean`, `std_dev`, `low`, `high`.
    TruncatedNormal,
    /// `low`, `high` (> 0).
    LogUniform,
    /// `values`, optional `weights`.
    Choice,
}

impl DistributionName {
    fn as_str(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Normal => "normal",
            Self::TruncatedNormal => "truncated-normal",
            Self::LogUniform => "log-uniform",
            Self::Choice => "choice",
        }
    }

    /// The parameters it takes (besides `field` and `per_axis`).
    fn parameters(self) -> &'static [&'static str] {
        match self {
            Self::Uniform | Self::LogUniform => &["low", "high"],
            Self::Normal => &["mean", "std_dev"],
            Self::TruncatedNormal => &["mean", "std_dev", "low", "high"],
            Self::Choice => &["values", "weights"],
        }
    }
}

/// One `[[dispersion]]` entry as written in the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionSpec {
    /// Path of the field, e.g. `uncertainty.vehicle.inertia`.
    pub field: String,
    /// The distribution.
    pub distribution: DistributionName,
    /// Arrays: one draw per entry (true, the default) or one for all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_axis: Option<bool>,
    /// Lower bound (uniform, truncated-normal, log-uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low: Option<f64>,
    /// Upper bound (uniform, truncated-normal, log-uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub high: Option<f64>,
    /// μ (normal, truncated-normal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// σ (normal, truncated-normal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub std_dev: Option<f64>,
    /// The values (choice).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// Their weights (choice; default equal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
}

impl DispersionSpec {
    /// The distribution, its parameters checked; errors name `dispersion[index].<key>`.
    pub fn to_distribution(&self, index: usize) -> Result<Distribution, SimError> {
        let name = self.distribution;
        let key = |k: &str| format!("dispersion[{index}].{k}");
        let given: [(&str, bool); 6] = [
            ("low", self.low.is_some()),
            ("high", self.high.is_some()),
            ("mean", self.mean.is_some()),
            ("std_dev", self.std_dev.is_some()),
            ("values", self.values.is_some()),
            ("weights", self.weights.is_some()),
        ];
        let takes = name.parameters();
        if let Some((k, _)) = given.iter().find(|(k, set)| *set && !takes.contains(k)) {
            return Err(SimError::invalid(
                key(k),
                format!(
                    "does not apply to distribution = \"{}\" (it takes {})",
                    name.as_str(),
                    takes.join(", ")
                ),
            ));
        }
        let need = |k: &str, v: Option<f64>| -> Result<f64, SimError> {
            let v = v.ok_or_else(|| {
                SimError::invalid(
                    key(k),
                    format!("is required by distribution = \"{}\"", name.as_str()),
                )
            })?;
            if v.is_nan() {
                return Err(SimError::invalid(key(k), "must be a number, got NaN"));
            }
            Ok(v)
        };
        let finite = |k: &str, v: f64| -> Result<f64, SimError> {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(SimError::invalid(
                    key(k),
                    format!("must be finite, got {}", Num(v)),
                ))
            }
        };
        let ordered = |low: f64, high: f64| -> Result<(), SimError> {
            if low < high {
                Ok(())
            } else {
                Err(SimError::invalid(
                    key("high"),
                    format!("must exceed low = {}, got {}", Num(low), Num(high)),
                ))
            }
        };
        match name {
            DistributionName::Uniform => {
                let low = finite("low", need("low", self.low)?)?;
                let high = finite("high", need("high", self.high)?)?;
                ordered(low, high)?;
                Ok(Distribution::Uniform { low, high })
            }
            DistributionName::LogUniform => {
                let low = finite("low", need("low", self.low)?)?;
                let high = finite("high", need("high", self.high)?)?;
                if low <= 0.0 {
                    return Err(SimError::invalid(
                        key("low"),
                        format!("must be positive for a log-uniform, got {}", Num(low)),
                    ));
                }
                ordered(low, high)?;
                Ok(Distribution::LogUniform { low, high })
            }
            DistributionName::Normal | DistributionName::TruncatedNormal => {
                let mean = finite("mean", need("mean", self.mean)?)?;
                let std_dev = finite("std_dev", need("std_dev", self.std_dev)?)?;
                if std_dev <= 0.0 {
                    return Err(SimError::invalid(
                        key("std_dev"),
                        format!("must be positive, got {}", Num(std_dev)),
                    ));
                }
                if name == DistributionName::Normal {
                    return Ok(Distribution::Normal { mean, std_dev });
                }
                let low = need("low", self.low)?;
                let high = need("high", self.high)?;
                ordered(low, high)?;
                let d = Distribution::TruncatedNormal {
                    mean,
                    std_dev,
                    low,
                    high,
                };
                // Mass of [low, high] under the parent normal, in the tail where it is precise.
                let (alpha, beta) = ((low - mean) / std_dev, (high - mean) / std_dev);
                let far = if alpha > 0.0 { alpha } else { -beta };
                if far > 37.0 || !(low.is_finite() || high.is_finite()) {
                    return Err(SimError::invalid(
                        key("low"),
                        format!(
                            "[{}, {}] must have a finite end and reach within 37 standard deviations of the mean {}",
                            Num(low),
                            Num(high),
                            Num(mean)
                        ),
                    ));
                }
                Ok(d)
            }
            DistributionName::Choice => {
                let values = self.values.clone().ok_or_else(|| {
                    SimError::invalid(key("values"), "is required by distribution = \"choice\"")
                })?;
                if values.is_empty() || values.len() > MAX_CHOICES {
                    return Err(SimError::invalid(
                        key("values"),
                        format!("must list 1 to {MAX_CHOICES} values, got {}", values.len()),
                    ));
                }
                for (i, v) in values.iter().enumerate() {
                    finite(&format!("values[{i}]"), *v)?;
                }
                let weights = self
                    .weights
                    .clone()
                    .unwrap_or_else(|| vec![1.0; values.len()]);
                if weights.len() != values.len() {
                    return Err(SimError::invalid(
                        key("weights"),
                        format!(
                            "must have one weight per value ({}), got {}",
                            values.len(),
                            weights.len()
                        ),
                    ));
                }
                for (i, w) in weights.iter().enumerate() {
                    if !(w.is_finite() && *w > 0.0) {
                        return Err(SimError::invalid(
                            key(&format!("weights[{i}]")),
                            format!("must be positive and finite, got {}", Num(*w)),
                        ));
                    }
                }
                Ok(Distribution::Choice { values, weights })
            }
        }
    }
}

/// Whether numbers at a field are floats or integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum NumberKind {
    Float,
    Integer,
}

/// One dispersion, resolved against its scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersed {
    /// The entry's field path.
    pub field: FieldPath,
    /// Its distribution.
    pub distribution: Distribution,
    /// One per draw: the column name and the numbers the draw is written to.
    columns: Vec<(String, Vec<FieldPath>)>,
    kind: NumberKind,
}

/// A scenario's dispersions, resolved and checked: draws them into scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersions {
    /// The scenario without its dispersions: the nominal run.
    base: Scenario,
    /// Its serde value.
    base_value: Value,
    items: Vec<Dispersed>,
}

fn scenario_error(e: impl std::fmt::Display) -> SimError {
    SimError::Scenario {
        message: crate::toml_input::shorten(&e.to_string(), 2 * crate::toml_input::MAX_QUOTE_BYTES),
    }
}

/// The scenario a serde value describes, validated.
fn scenario_from_value(value: Value) -> Result<Scenario, SimError> {
    let scenario: Scenario = value.try_into().map_err(scenario_error)?;
    scenario.validate()?;
    Ok(scenario)
}

impl Dispersions {
    /// Resolves and checks the dispersions of `scenario` (see the module doc).
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        if scenario.dispersion.len() > MAX_DISPERSIONS {
            return Err(SimError::invalid(
                "dispersion",
                format!(
                    "lists {} entries, more than the {MAX_DISPERSIONS} allowed",
                    scenario.dispersion.len()
                ),
            ));
        }
        let mut base = scenario.clone();
        base.dispersion.clear();
        let base_value = Value::try_from(&base).map_err(scenario_error)?;
        let mut items: Vec<Dispersed> = Vec::with_capacity(scenario.dispersion.len());
        for (index, spec) in scenario.dispersion.iter().enumerate() {
            let item = resolve(index, spec, &base_value)?;
            if let Some(j) = items
                .iter()
                .position(|other| other.field.overlaps(&item.field))
            {
                return Err(SimError::invalid(
                    format!("dispersion[{index}].field"),
                    format!(
                        "\"{}\" overlaps dispersion[{j}].field \"{}\": each number is dispersed once",
                        item.field, items[j].field
                    ),
                ));
            }
            items.push(item);
        }
        let me = Self {
            base,
            base_value,
            items,
        };
        for (index, item) in me.items.iter().enumerate() {
            for v in item.distribution.checked_values() {
                let mut value = me.base_value.clone();
                item.write(&mut value, &vec![v; item.columns.len()]);
                scenario_from_value(value).map_err(|source| SimError::DispersionInvalid {
                    index,
                    field: item.field.to_string(),
                    value: v,
                    distribution: item.distribution.name(),
                    source: Box::new(source),
                })?;
            }
        }
        Ok(me)
    }

    /// The nominal scenario (dispersions removed).
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The resolved dispersions, in the scenario's order.
    pub fn items(&self) -> &[Dispersed] {
        &self.items
    }

    /// The names of the drawn values, in draw order: `field` for a scalar or a
    /// `per_axis = false` array, `field[i]` for each entry of a per-axis array.
    pub fn columns(&self) -> Vec<String> {
        self.items
            .iter()
            .flat_map(|i| i.columns.iter().map(|(name, _)| name.clone()))
            .collect()
    }

    /// How many values a run draws.
    pub fn draw_count(&self) -> usize {
        self.items.iter().map(|i| i.columns.len()).sum()
    }

    /// One value per column from `rng` (one word each, in column order).
    pub fn draw(&self, rng: &mut impl rand::RngCore) -> Vec<f64> {
        self.items
            .iter()
            .flat_map(|i| {
                i.columns
                    .iter()
                    .map(|_| i.distribution.sample(rng))
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    /// The scenario with `values` (one per column, as [`Dispersions::draw`] gives them)
    /// written in, validated.
    pub fn apply(&self, values: &[f64]) -> Result<Scenario, SimError> {
        if values.len() != self.draw_count() {
            return Err(SimError::invalid(
                "dispersion",
                format!(
                    "expects {} drawn values, got {}",
                    self.draw_count(),
                    values.len()
                ),
            ));
        }
        if self.items.is_empty() {
            self.base.validate()?;
            return Ok(self.base.clone());
        }
        let mut value = self.base_value.clone();
        let mut rest = values;
        for item in &self.items {
            let (mine, tail) = rest.split_at(item.columns.len());
            item.write(&mut value, mine);
            rest = tail;
        }
        scenario_from_value(value)
    }
}

impl Dispersed {
    /// Writes `values` (one per column) into `root`.
    fn write(&self, root: &mut Value, values: &[f64]) {
        for ((_, targets), v) in self.columns.iter().zip(values) {
            let number = match self.kind {
                NumberKind::Float => Value::Float(*v),
                NumberKind::Integer => Value::Integer(*v as i64),
            };
            for t in targets {
                if let Ok(slot) = t.resolve_mut(root) {
                    *slot = number.clone();
                }
            }
        }
    }
}

/// Resolves entry `index` on the nominal scenario's value.
fn resolve(index: usize, spec: &DispersionSpec, base: &Value) -> Result<Dispersed, SimError> {
    let at = format!("dispersion[{index}].field");
    let field = FieldPath::parse(&spec.field).map_err(|reason| SimError::invalid(&at, reason))?;
    let distribution = spec.to_distribution(index)?;
    let refuse = |reason: String| SimError::invalid(&at, format!("\"{field}\" {reason}"));
    match field.root_key() {
        "dispersion" | "failure" => {
            return Err(refuse(format!(
                "is not a property of the simulated case: [{}] cannot be dispersed",
                field.root_key()
            )))
        }
        _ if field.last_key() == "seed" => {
            return Err(refuse(
                "is a seed: every run of a campaign draws its own seeds".into(),
            ))
        }
        _ => {}
    }
    let target = field.resolve(base).map_err(|e| {
        if matches!(e.kind, ResolveErrorKind::UnknownKey { .. }) && is_unset_optional(base, &field)
        {
            return refuse(
                "is not set in this scenario (its default follows from other fields): \
                 give it a value to disperse it"
                    .into(),
            );
        }
        refuse(format!("cannot be resolved: {e}"))
    })?;
    let number_kind = |v: &Value| match v {
        Value::Float(_) => Some(NumberKind::Float),
        Value::Integer(_) => Some(NumberKind::Integer),
        _ => None,
    };
    let (kind, columns) = match target {
        Value::Array(entries) => {
            let kinds: Option<Vec<NumberKind>> = entries.iter().map(number_kind).collect();
            let kind = match kinds.as_deref() {
                Some([first, rest @ ..]) if rest.iter().all(|k| k == first) => *first,
                _ => {
                    let what = entries
                        .first()
                        .map_or_else(|| "nothing".to_owned(), describe);
                    return Err(refuse(format!(
                        "is an array of {} entries holding {what}, not an array of numbers",
                        entries.len()
                    )));
                }
            };
            let elements: Vec<FieldPath> =
                (0..entries.len()).map(|i| field.with_index(i)).collect();
            let columns = if spec.per_axis.unwrap_or(true) {
                elements
                    .into_iter()
                    .map(|p| (p.to_string(), vec![p]))
                    .collect()
            } else {
                vec![(field.to_string(), elements)]
            };
            (kind, columns)
        }
        other => {
            let kind = number_kind(other)
                .ok_or_else(|| refuse(format!("is {}, not a number", describe(other))))?;
            if spec.per_axis.is_some() {
                return Err(SimError::invalid(
                    format!("dispersion[{index}].per_axis"),
                    format!("applies to arrays only, and \"{field}\" is a single number"),
                ));
            }
            (kind, vec![(field.to_string(), vec![field.clone()])])
        }
    };
    if kind == NumberKind::Integer {
        let integral = match &distribution {
            Distribution::Choice { values, .. } => values
                .iter()
                .all(|v| v.fract() == 0.0 && v.abs() < 9.007_199_254_740_992e15),
            _ => false,
        };
        if !integral {
            return Err(refuse(format!(
                "is an integer: disperse it with distribution = \"choice\" and whole values \
                 (got {})",
                distribution.name()
            )));
        }
    }
    Ok(Dispersed {
        field,
        distribution,
        columns,
        kind,
    })
}

/// Whether the path's last key, missing from its table, is a field of the scenario
/// format that is merely unset (an `Option` written only when given): the scenario
/// with it set still reads.
fn is_unset_optional(base: &Value, field: &FieldPath) -> bool {
    let Some((Segment::Key(last), parent)) = field.split_last() else {
        return false;
    };
    let mut trial = base.clone();
    match parent.resolve_mut(&mut trial) {
        Ok(Value::Table(t)) => {
            t.insert(last.clone(), Value::Float(1.0));
        }
        _ => return false,
    }
    trial.try_into::<Scenario>().is_ok()
}
