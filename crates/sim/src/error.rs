//! Errors of the simulator: settings that cannot be used and time series that
//! cannot be read.
//!
//! No equations live here. Every error names *where* the problem is (a settings
//! path such as `vehicle.inertia_kg_m2[1]`, or a line of CSV text) and *why*,
//! so that a scenario author can fix the input without reading the code.

use hexadob_design::error::Num;
use thiserror::Error;

/// Everything that can go wrong while building the simulator's parts.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A setting has a value the simulator cannot use.
    ///
    /// Displays as `"{field} {reason}"`, e.g.
    /// `vehicle.inertia_kg_m2[1] must be positive and finite, got -0.1`.
    #[error("{field} {reason}")]
    InvalidParameter {
        /// Settings path of the offending value, e.g. `vehicle.inertia_kg_m2[1]`.
        field: String,
        /// Why it is rejected, including the value, e.g. `must be positive and finite, got -0.1`.
        reason: String,
    },

    /// A time series given as CSV text cannot be used.
    ///
    /// Displays as `"line {line}: {reason}"`; the caller that knows the file
    /// name is expected to add it.
    #[error("line {line}: {reason}")]
    BadSeries {
        /// 1-based line of the CSV text (line 1 is the header).
        line: u64,
        /// Why the line is rejected.
        reason: String,
    },

    /// The number of time series handed to the disturbance builder differs
    /// from the number of `[[disturbance.series]]` entries.
    #[error("disturbance.series lists {expected} series but {got} were supplied")]
    SeriesCountMismatch {
        /// Entries in `disturbance.series`.
        expected: usize,
        /// Time series handed in by the caller.
        got: usize,
    },

    /// The scenario text is not valid TOML or does not match the scenario
    /// format (unknown key, wrong type, missing field).
    #[error("scenario: {message}")]
    Scenario {
        /// The parser's message, naming the key and the line.
        message: String,
    },

    /// The LQR design of the scenario's controller failed (eqs. 20–23), or its closed-loop
    /// poles could not be computed.
    #[error("controller design: {source}")]
    Design {
        /// The design tool's error.
        #[source]
        source: hexadob_design::DesignError,
    },

    /// The flight controller rejected its settings.
    #[error("controller settings: {source}")]
    Controller {
        /// The controller's error, naming the field.
        #[source]
        source: hexadob_control::SettingsError,
    },

    /// The flight controller rejected (held its last command instead of using) more of
    /// its samples than a run may: the run's numbers would describe a controller that did
    /// not run. See [`crate::metrics::MAX_REJECTED_FRACTION`].
    #[error(
        "the controller rejected {rejected} of its first {steps} samples (the first at t = {} s: {reason}), more than the {} % a run may reject; the results would not describe the controller",
        Num(*.first_t_s), Num(100.0 * crate::metrics::MAX_REJECTED_FRACTION)
    )]
    InputRejected {
        /// Samples rejected so far.
        rejected: u64,
        /// Samples run so far.
        steps: u64,
        /// Time of the first rejected sample, s.
        first_t_s: f64,
        /// Why the first was rejected.
        reason: &'static str,
    },

    /// The sample sink of [`crate::Simulation::run_with`] failed (writing the time series).
    #[error("recording the samples failed at t = {} s", Num(*.t_s))]
    Recording {
        /// Simulated time of the sample that could not be recorded, s.
        t_s: f64,
        /// The sink's error.
        #[source]
        source: crate::run::SinkError,
    },

    /// A `[[dispersion]]` entry can draw a value that makes the scenario invalid.
    #[error(
        "dispersion[{index}]: {field} = {} (a value its {distribution} distribution can draw) makes the scenario invalid: {source}",
        Num(*.value)
    )]
    DispersionInvalid {
        /// Index of the entry in `[[dispersion]]`.
        index: usize,
        /// Its field path.
        field: String,
        /// The value tried.
        value: f64,
        /// The distribution's name.
        distribution: &'static str,
        /// Why the scenario with that value is invalid.
        #[source]
        source: Box<SimError>,
    },

    /// The scenario drawn for one run of a campaign is invalid (a combination of
    /// dispersed values that each alone are valid) or cannot be built (its controller
    /// design fails).
    #[error("run {run_index} (seed {seed}): the drawn scenario cannot be run: {source}")]
    DrawnRunInvalid {
        /// Index k of the run in the campaign.
        run_index: u64,
        /// The run's seed.
        seed: u64,
        /// Why the drawn scenario is invalid.
        #[source]
        source: Box<SimError>,
    },

    /// The closed loop left the region where the simulation means anything.
    #[error("simulation diverged at t = {} s: {reason}", Num(*.t_s))]
    Diverged {
        /// Simulated time of the failure, s.
        t_s: f64,
        /// What happened (non-finite state, pitch at the Euler singularity...).
        reason: String,
    },
}

impl SimError {
    /// An [`SimError::InvalidParameter`] for `field` with `reason`.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// `Ok` if `value` is positive and finite, otherwise an error naming `field`.
pub fn require_positive(field: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::invalid(
            field,
            format!("must be positive and finite, got {}", Num(value)),
        ))
    }
}

/// `Ok` if `value` is zero or positive and finite, otherwise an error naming `field`.
pub fn require_non_negative(field: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SimError::invalid(
            field,
            format!("must be non-negative and finite, got {}", Num(value)),
        ))
    }
}

/// `Ok` if `value` is finite, otherwise an error naming `field`.
pub fn require_finite(field: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::invalid(
            field,
            format!("must be finite, got {}", Num(value)),
        ))
    }
}

/// Applies `check` to each component of `values`, naming the failing one as `field[i]`.
pub fn require_each<const N: usize>(
    field: &str,
    values: &[f64; N],
    check: fn(&str, f64) -> Result<(), SimError>,
) -> Result<(), SimError> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(i, &v)| check(&format!("{field}[{i}]"), v))
}
