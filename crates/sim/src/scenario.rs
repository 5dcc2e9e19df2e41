//! The scenario file: one TOML document describing a whole simulated test.
//!
//! Sections (every key carries its unit; unknown keys are errors):
//!
//! | section | holds | default |
//! |---|---|---|
//! | `[vehicle]` | the *nominal* vehicle the controller is designed for (Table 1) | Table 1 |
//! | `[airframe]` | the rotors: a named `layout` with `arm_m`, or `[[airframe.rotor]]` entries; their effectiveness matrix drives the plant's rotor torques ([`crate::airframe`]); needs `actuators.model = "rotors"` and, while the flight code's mixer is six-rotor, six rotors | the paper's hexarotor, eq. 9 |
//! | `[actuators]` | `model = "ideal"` (J⁻¹τ = V·u reaches the plant, as in the paper) or `"rotors"` (mixer, speed limits, motor lag) | ideal |
//! | `[uncertainty]` | the true vehicle: `input_gain_scale` s (V = diag(s)·V, the paper's V^Δ = 0.9·V^N is s = 1.9) and physical scales of J, b, k, d, m | none |
//! | `[disturbance]` | w(t): sines (eq. 48), constants, steps, gusts, CSV series; `entry = "input"` or `"torque"` | none |
//! | `[sensors]` | gyro noise and bias, attitude noise, delay in samples | perfect |
//! | `[reference]` | `kind = "hover"` or `"square"` (eq. 47 through the prefilter) | hover at 0 |
//! | `[controller]` | `kind = "lqr"`, `"lqr+dob"` or `"pid"`; Q, r of Table 2, observer bandwidths, rate, discretisation, precision | Table 2, lqr+dob |
//! | `[simulation]` | duration, plant steps per control step, initial attitude, output decimation, settle time | 30 s |
//! | `[failure]` | when a run of a campaign fails: divergence, ultimate bound, saturation ([`crate::failure`]) | 5°, 5 % |
//! | `[[dispersion]]` | fields a Monte Carlo campaign draws per run ([`crate::dispersion`]); a single run uses the nominal values | none |
//!
//! The square-wave defaults follow PAPER-NOTES.md: amplitude (20°, 20°, 30°),
//! period (8 s, 8 s, 16 s), each starting at +amplitude at t = 0, filtered by
//! 1/(s + 1)² from rest. The ultimate bound is measured from `settle_time_s`,
//! by default half the duration.
//!
//! [`Scenario::from_toml_str`] parses and validates; [`Scenario::to_toml_string`]
//! writes a complete, editable file back.

use crate::airframe::AirframeSettings;
use crate::allocation::AllocationName;
use crate::dispersion::DispersionSpec;
use crate::disturbance::DisturbanceSettings;
use crate::error::SimError;
use crate::failure::FailureCriteria;
use crate::faults::{FaultHandling, FaultSpec};
use crate::rotors::RotorSettings;
use crate::sensors::SensorSettings;
use crate::vehicle::{VehicleParams, VehicleScales};
use hexadob_control::{Discretization, ObserverStart};
use serde::{Deserialize, Serialize};

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used in reports (default empty).
    #[serde(default)]
    pub name: String,
    /// One line saying what the scenario shows (default empty).
    #[serde(default)]
    pub description: String,
    /// Nominal vehicle (Table 1).
    #[serde(default)]
    pub vehicle: VehicleParams,
    /// The rotors' geometry (`None`: the paper's hexarotor of eq. 9, evaluated as eq. 9 is written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airframe: Option<AirframeSettings>,
    /// Actuator model.
    #[serde(default)]
    pub actuators: ActuatorSection,
    /// The true vehicle's deviation from the nominal one.
    #[serde(default)]
    pub uncertainty: UncertaintySection,
    /// External disturbance w(t).
    #[serde(default)]
    pub disturbance: DisturbanceSettings,
    /// Sensor imperfections.
    #[serde(default)]
    pub sensors: SensorSettings,
    /// Attitude reference.
    #[serde(default)]
    pub reference: ReferenceSection,
    /// Controller.
    #[serde(default)]
    pub controller: ControllerSection,
    /// Run length and integration.
    #[serde(default)]
    pub simulation: SimulationSection,
    /// When a run of a campaign counts as a failure.
    #[serde(default)]
    pub failure: FailureCriteria,
    /// Rotor faults injected into the plant ([`crate::faults`]; none by default).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fault: Vec<FaultSpec>,
    /// The fields a Monte Carlo campaign disperses (none by default).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dispersion: Vec<DispersionSpec>,
}

/// Which actuator model the plant uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActuatorModel {
    /// u reaches the plant as J·V·u (the paper).
    #[default]
    Ideal,
    /// The mixer turns (u_T, u) into six rotor speeds within limits, with an
    /// optional motor lag; torques come from eq. 9 with the true b, k, d, or
    /// from the effectiveness of `[airframe]` when the scenario has one.
    Rotors,
}

/// `[actuators]`.
///
/// Keys: `model` (`"ideal"` | `"rotors"`, default ideal), and for rotors
/// `speed_min_rad_s` (default 0), `speed_max_rad_s` (default 10000),
/// `motor_time_constant_s` (default 0, no lag).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSection {
    /// The model.
    #[serde(default)]
    pub model: ActuatorModel,
    /// Lowest rotor speed ω_min, rad/s (rotors only).
    #[serde(default)]
    pub speed_min_rad_s: f64,
    /// Highest rotor speed ω_max, rad/s (rotors only).
    #[serde(default = "default_speed_max")]
    pub speed_max_rad_s: f64,
    /// First-order motor time constant, s; 0 for none (rotors only).
    #[serde(default)]
    pub motor_time_constant_s: f64,
}

fn default_speed_max() -> f64 {
    RotorSettings::default().speed_max_rad_s
}

impl Default for ActuatorSection {
    fn default() -> Self {
        let r = RotorSettings::default();
        Self {
            model: ActuatorModel::Ideal,
            speed_min_rad_s: r.speed_min_rad_s,
            speed_max_rad_s: r.speed_max_rad_s,
            motor_time_constant_s: r.motor_time_constant_s,
        }
    }
}

impl ActuatorSection {
    /// The rotor settings of this section.
    pub fn rotor_settings(&self) -> RotorSettings {
        RotorSettings {
            speed_min_rad_s: self.speed_min_rad_s,
            speed_max_rad_s: self.speed_max_rad_s,
            motor_time_constant_s: self.motor_time_constant_s,
        }
    }
}

/// `[uncertainty]`: how the true vehicle differs from the nominal one.
///
/// Keys: `input_gain_scale` = [1, 1, 1] (s: the true input gain is
/// diag(s)·V of the true vehicle; 1.9 is the paper's V^Δ = 0.9·V^N), and the
/// sub-table `[uncertainty.vehicle]` with scales `mass`, `arm`,
/// `thrust_coeff`, `torque_coeff`, `inertia` = [1, 1, 1] of the true physical
/// parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySection {
    /// s of V = diag(s)·V(true vehicle).
    #[serde(
        deserialize_with = "crate::toml_input::uncertainty_input_gain_scale",
        default = "ones3"
    )]
    pub input_gain_scale: [f64; 3],
    /// Scales of the true physical parameters.
    #[serde(default)]
    pub vehicle: VehicleScales,
}

impl Default for UncertaintySection {
    fn default() -> Self {
        Self {
            input_gain_scale: ones3(),
            vehicle: VehicleScales::default(),
        }
    }
}

fn ones3() -> [f64; 3] {
    [1.0; 3]
}

/// The shape of the attitude setpoint p(t) fed to the prefilter (eq. 47).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceKind {
    /// Constant attitude `attitude_deg`.
    #[default]
    Hover,
    /// Square waves of `amplitude_deg`, `period_s`, `phase_s` about `attitude_deg`.
    Square,
}

/// `[reference]`.
///
/// Keys: `kind` (`"hover"` | `"square"`), `attitude_deg` = [0, 0, 0] (hover
/// attitude, or the square waves' centre), `amplitude_deg` = [20, 20, 30],
/// `period_s` = [8, 8, 16], `phase_s` = [0, 0, 0] (time shift: the wave is
/// +amplitude for (t + phase) mod period < period/2), and
/// `prefilter_time_constant_s` = [1, 1, 1] (τ of 1/(τs + 1)², eq. 47).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    /// Hover or square waves.
    #[serde(default)]
    pub kind: ReferenceKind,
    /// Hover attitude, or centre of the square waves, deg.
    #[serde(
        deserialize_with = "crate::toml_input::reference_attitude_deg",
        default
    )]
    pub attitude_deg: [f64; 3],
    /// Square-wave amplitude per axis, deg.
    #[serde(
        deserialize_with = "crate::toml_input::reference_amplitude_deg",
        default = "default_amplitude_deg"
    )]
    pub amplitude_deg: [f64; 3],
    /// Square-wave period per axis, s.
    #[serde(
        deserialize_with = "crate::toml_input::reference_period_s",
        default = "default_period_s"
    )]
    pub period_s: [f64; 3],
    /// Square-wave time shift per axis, s.
    #[serde(deserialize_with = "crate::toml_input::reference_phase_s", default)]
    pub phase_s: [f64; 3],
    /// Prefilter time constants τ, s (eq. 47 uses 1 s).
    #[serde(
        deserialize_with = "crate::toml_input::reference_prefilter_time_constant_s",
        default = "ones3"
    )]
    pub prefilter_time_constant_s: [f64; 3],
}

fn default_amplitude_deg() -> [f64; 3] {
    [20.0, 20.0, 30.0]
}

fn default_period_s() -> [f64; 3] {
    [8.0, 8.0, 16.0]
}

impl Default for ReferenceSection {
    fn default() -> Self {
        Self {
            kind: ReferenceKind::Hover,
            attitude_deg: [0.0; 3],
            amplitude_deg: default_amplitude_deg(),
            period_s: default_period_s(),
            phase_s: [0.0; 3],
            prefilter_time_constant_s: ones3(),
        }
    }
}

/// ⌊x⌋, equal in value to `f64::floor`, by integer truncation where that is exact
/// (|x| < 2⁵²; beyond, every f64 is an integer): the baseline x86-64 target
/// has no rounding instruction and `f64::floor` is a library call there.
#[inline]
fn floor(x: f64) -> f64 {
    const EXACT: f64 = 4_503_599_627_370_496.0; // 2^52
    if x.abs() < EXACT {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x.floor()
    }
}

impl ReferenceSection {
    /// The setpoint p(t) in rad, before the prefilter.
    pub fn setpoint_rad(&self, t_s: f64) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (i, out) in p.iter_mut().enumerate() {
            let centre = self.attitude_deg[i];
            let deg = match self.kind {
                ReferenceKind::Hover => centre,
                ReferenceKind::Square => {
                    let cycles = (t_s + self.phase_s[i]) / self.period_s[i];
                    if cycles - floor(cycles) < 0.5 {
                        centre + self.amplitude_deg[i]
                    } else {
                        centre - self.amplitude_deg[i]
                    }
                }
            };
            *out = deg.to_radians();
        }
        p
    }

    /// p(t_k) at the samples t_k = k·`step_s`, cheaply: see [`SetpointSchedule`].
    pub fn setpoint_schedule(&self, step_s: f64) -> SetpointSchedule {
        SetpointSchedule {
            reference: *self,
            step_s,
            value: [0.0; 3],
            valid: None,
        }
    }

    /// The largest |pitch| the setpoint can ask for, deg.
    pub fn max_abs_pitch_deg(&self) -> f64 {
        match self.kind {
            ReferenceKind::Hover => self.attitude_deg[1].abs(),
            ReferenceKind::Square => self.attitude_deg[1].abs() + self.amplitude_deg[1].abs(),
        }
    }
}

/// p(t_k) at the controller samples t_k = k·h, equal to
/// [`ReferenceSection::setpoint_rad`]`(k·h)` for every k, bit for bit.
///
/// The square waves of eq. 47 are constant between their edges, where
/// (t + phase) crosses a multiple of half a period. The value read at a sample
/// is kept for the samples before the next edge less a margin of 10⁻⁹ of the
/// times involved, far beyond the rounding of (t + phase)/period; from there
/// each sample is evaluated afresh. As (t + phase)/period is monotonic in t
/// in floating point too, the kept value is the one `setpoint_rad` returns.
#[derive(Debug, Clone)]
pub struct SetpointSchedule {
    reference: ReferenceSection,
    step_s: f64,
    value: [f64; 3],
    /// The samples k (first, last) known to have `value`.
    valid: Option<(u64, u64)>,
}

impl SetpointSchedule {
    /// p(t_k), rad, at sample `k`.
    #[inline]
    pub fn at(&mut self, k: u64) -> [f64; 3] {
        if let Some((first, last)) = self.valid {
            if first <= k && k <= last {
                return self.value;
            }
        }
        let t_s = k as f64 * self.step_s;
        self.value = self.reference.setpoint_rad(t_s);
        self.valid = Some((k, self.last_sample_before_edge(k, t_s)));
        self.value
    }

    /// The last sample at or after `k` that lies safely before the next edge.
    fn last_sample_before_edge(&self, k: u64, t_s: f64) -> u64 {
        let r = &self.reference;
        if r.kind == ReferenceKind::Hover {
            return u64::MAX;
        }
        let mut safe_until_s = f64::INFINITY;
        for i in 0..3 {
            let (period, phase) = (r.period_s[i], r.phase_s[i]);
            let half_cycles = floor(2.0 * ((t_s + phase) / period));
            let edge_s = (half_cycles + 1.0) * (0.5 * period) - phase;
            let margin_s = 1e-9 * (period + t_s.abs() + phase.abs());
            safe_until_s = safe_until_s.min(edge_s - margin_s);
        }
        let last = floor(safe_until_s / self.step_s);
        if last.is_nan() || last <= k as f64 {
            // At an edge (or NaN): this sample only.
            k
        } else if last >= u64::MAX as f64 {
            u64::MAX
        } else {
            last as u64
        }
    }
}

/// The controller law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ControllerKind {
    /// LQR only (eq. 22), Cases 1 and 2.
    #[serde(rename = "lqr")]
    Lqr,
    /// LQR plus the disturbance observer (eq. 18), Case 3.
    #[default]
    #[serde(rename = "lqr+dob")]
    LqrDob,
    /// Per-axis PID on the same error signals (the classic baseline).
    #[serde(rename = "pid")]
    Pid,
}

/// The scenario's name of a discretisation (`controller.discretization`, as the
/// serde names of [`Discretization`]): `euler`, `rk4` or `ab2`.
pub fn discretization_key(d: Discretization) -> &'static str {
    match d {
        Discretization::Euler => "euler",
        Discretization::RungeKutta4 => "rk4",
        Discretization::AdamsBashforth2 => "ab2",
    }
}

/// Floating-point type of the flight code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// Single precision, as on a microcontroller FPU.
    F32,
    /// Double precision.
    #[default]
    F64,
}

/// `[controller]`.
///
/// Keys: `kind` (`"lqr"` | `"lqr+dob"` | `"pid"`, default lqr+dob),
/// `q_diag` (9 weights of eq. 20, default Table 2: 700, 700, 700, 1, 1, 1,
/// 0.002, 0.002, 15), `r_diag` (default 1000, 1000, 1000),
/// `observer_bandwidth_rad_s` (g of eq. 29, default 1, 2, 5),
/// `discretization` (`"euler"` | `"rk4"` | `"ab2"`, default rk4),
/// `rate_hz` (default 1000), `precision` (`"f64"` | `"f32"`),
/// `pid_bandwidth_rad_s` (triple closed-loop pole of the PID baseline,
/// default 4, 4, 2), `integral_limit_rad_s` (anti-windup bound on |x3|,
/// default 1000, i.e. none), `observer_start` (`"bumpless"` | `"zero"`),
/// `pitch_guard_deg` (default 80), `fault_handling` (`"none"` | `"known"` |
/// `"observer"`, default none: whether the flight code is told of the
/// `[[fault]]`s or detects them itself, [`FaultHandling`]), `allocation`
/// (`"pseudo-inverse"` | `"sequential-desaturation"` |
/// `"weighted-least-squares"`, default pseudo-inverse: the mixer's method,
/// [`AllocationName`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// The law.
    #[serde(default)]
    pub kind: ControllerKind,
    /// Diagonal of Q (eq. 20), on (x1, x2, x3).
    #[serde(
        deserialize_with = "crate::toml_input::controller_q_diag",
        default = "table2_q"
    )]
    pub q_diag: [f64; 9],
    /// Diagonal of r (eq. 20).
    #[serde(
        deserialize_with = "crate::toml_input::controller_r_diag",
        default = "table2_r"
    )]
    pub r_diag: [f64; 3],
    /// Observer bandwidths g (eq. 29), rad/s.
    #[serde(
        deserialize_with = "crate::toml_input::controller_observer_bandwidth_rad_s",
        default = "table2_g"
    )]
    pub observer_bandwidth_rad_s: [f64; 3],
    /// Observer discretisation (Remark 8).
    #[serde(default)]
    pub discretization: Discretization,
    /// Controller rate, Hz.
    #[serde(default = "default_rate_hz")]
    pub rate_hz: f64,
    /// f32 or f64 flight code.
    #[serde(default)]
    pub precision: Precision,
    /// PID baseline: triple closed-loop pole per axis, rad/s.
    #[serde(
        deserialize_with = "crate::toml_input::controller_pid_bandwidth_rad_s",
        default = "default_pid_bandwidth"
    )]
    pub pid_bandwidth_rad_s: [f64; 3],
    /// Anti-windup bound on |x3|, rad·s.
    #[serde(default = "default_integral_limit")]
    pub integral_limit_rad_s: f64,
    /// Observer start.
    #[serde(default)]
    pub observer_start: ObserverStart,
    /// |θ| beyond which the controller flags the Euler singularity, deg.
    #[serde(default = "default_pitch_guard_deg")]
    pub pitch_guard_deg: f64,
    /// Whether the flight code is told of rotor faults (default: not).
    #[serde(default, skip_serializing_if = "FaultHandling::is_none")]
    pub fault_handling: FaultHandling,
    /// The mixer's allocation method (default: the pseudo-inverse).
    #[serde(default, skip_serializing_if = "AllocationName::is_default")]
    pub allocation: AllocationName,
}

/// Table 2: Q = diag(700, 700, 700, 1, 1, 1, 0.002, 0.002, 15).
pub fn table2_q() -> [f64; 9] {
    [700.0, 700.0, 700.0, 1.0, 1.0, 1.0, 0.002, 0.002, 15.0]
}

/// Table 2: r = diag(1000, 1000, 1000).
pub fn table2_r() -> [f64; 3] {
    [1000.0; 3]
}

/// Table 2: g = (1, 2, 5) rad/s.
pub fn table2_g() -> [f64; 3] {
    [1.0, 2.0, 5.0]
}

fn default_rate_hz() -> f64 {
    1000.0
}

fn default_pid_bandwidth() -> [f64; 3] {
    [4.0, 4.0, 2.0]
}

fn default_integral_limit() -> f64 {
    1000.0
}

fn default_pitch_guard_deg() -> f64 {
    80.0
}

impl Default for ControllerSection {
    fn default() -> Self {
        Self {
            kind: ControllerKind::LqrDob,
            q_diag: table2_q(),
            r_diag: table2_r(),
            observer_bandwidth_rad_s: table2_g(),
            discretization: Discretization::RungeKutta4,
            rate_hz: default_rate_hz(),
            precision: Precision::F64,
            pid_bandwidth_rad_s: default_pid_bandwidth(),
            integral_limit_rad_s: default_integral_limit(),
            observer_start: ObserverStart::Bumpless,
            pitch_guard_deg: default_pitch_guard_deg(),
            fault_handling: FaultHandling::None,
            allocation: AllocationName::PseudoInverse,
        }
    }
}

/// `[simulation]`.
///
/// Keys: `duration_s` (default 30), `plant_steps_per_control` (RK4 steps of
/// the plant per controller step, default 2), `output_every` (record every
/// n-th controller sample, default 1), `settle_time_s` (start of the
/// ultimate-bound window, default half the duration), `initial_attitude_deg`
/// = [0, 0, 0], `initial_rate_deg_s` = [0, 0, 0], `max_abs_pitch_deg`
/// (divergence guard on the true pitch, default 89).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time, s.
    #[serde(default = "default_duration_s")]
    pub duration_s: f64,
    /// Plant RK4 steps per controller step.
    #[serde(default = "default_plant_steps")]
    pub plant_steps_per_control: u32,
    /// Record every n-th controller sample.
    #[serde(default = "default_output_every")]
    pub output_every: u32,
    /// Start of the ultimate-bound window, s (default: duration / 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_time_s: Option<f64>,
    /// Initial roll, pitch, yaw, deg.
    #[serde(
        deserialize_with = "crate::toml_input::simulation_initial_attitude_deg",
        default
    )]
    pub initial_attitude_deg: [f64; 3],
    /// Initial body rates, deg/s.
    #[serde(
        deserialize_with = "crate::toml_input::simulation_initial_rate_deg_s",
        default
    )]
    pub initial_rate_deg_s: [f64; 3],
    /// The run stops with an error when |θ| exceeds this, deg.
    #[serde(default = "default_max_abs_pitch_deg")]
    pub max_abs_pitch_deg: f64,
}

fn default_duration_s() -> f64 {
    30.0
}

fn default_plant_steps() -> u32 {
    2
}

fn default_output_every() -> u32 {
    1
}

fn default_max_abs_pitch_deg() -> f64 {
    89.0
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            duration_s: default_duration_s(),
            plant_steps_per_control: default_plant_steps(),
            output_every: default_output_every(),
            settle_time_s: None,
            initial_attitude_deg: [0.0; 3],
            initial_rate_deg_s: [0.0; 3],
            max_abs_pitch_deg: default_max_abs_pitch_deg(),
        }
    }
}

impl SimulationSection {
    /// Start of the ultimate-bound window, s.
    pub fn settle_time_s(&self) -> f64 {
        self.settle_time_s.unwrap_or(0.5 * self.duration_s)
    }
}

/// Largest number of controller steps a scenario may ask for (bounds memory).
pub const MAX_CONTROL_STEPS: f64 = 5.0e7;

impl Scenario {
    /// Parses TOML text and validates it. Unknown keys are errors.
    pub fn from_toml_str(text: &str) -> Result<Self, SimError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| SimError::Scenario {
            message: crate::toml_input::toml_error_message(text, &e),
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The scenario as a complete TOML file (every key written out).
    pub fn to_toml_string(&self) -> Result<String, SimError> {
        toml::to_string(self).map_err(|e| SimError::Scenario {
            message: e.to_string(),
        })
    }

    /// The time up to which the disturbance is precomputed: the duration and two
    /// controller periods (the last step's RK4 stages reach past the end), s.
    pub fn horizon_s(&self) -> f64 {
        self.simulation.duration_s + 2.0 * (1.0 / self.controller.rate_hz)
    }
}

#[cfg(test)]
mod tests {
    use super::{floor, ReferenceKind, ReferenceSection};

    /// Every sample of the schedule against `setpoint_rad` itself, bit for bit,
    /// with edges on samples (period 8 s at 1 kHz), between samples, and a
    /// negative phase.
    #[test]
    fn setpoint_schedule_equals_the_setpoint_at_every_sample() {
        let cases = [
            ([8.0, 8.0, 16.0], [0.0, 0.0, 0.0], 1e-3, 40_000),
            ([0.37, 1.1, 2.5], [0.123_4, -2.5, 0.0], 1e-3, 40_000),
            ([0.002, 0.003, 0.005], [0.0, 0.001, -0.000_5], 1e-3, 5_000),
            ([1.0, 2.0, 3.0], [0.25, 0.5, 0.75], 1.0 / 3000.0, 60_000),
        ];
        for (period_s, phase_s, h, steps) in cases {
            let reference = ReferenceSection {
                kind: ReferenceKind::Square,
                attitude_deg: [1.0, -2.0, 3.0],
                amplitude_deg: [20.0, 20.0, 30.0],
                period_s,
                phase_s,
                prefilter_time_constant_s: [1.0; 3],
            };
            let mut schedule = reference.setpoint_schedule(h);
            let mut changes = 0;
            let mut last = None;
            for k in 0..steps {
                let want = reference.setpoint_rad(k as f64 * h);
                let got = schedule.at(k);
                assert_eq!(
                    got.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "period {period_s:?} phase {phase_s:?} h {h} k {k}"
                );
                if last != Some(got) {
                    changes += 1;
                    last = Some(got);
                }
            }
            assert!(changes > 2, "the waves switch ({changes} values)");
        }
        // Hover: one value for ever; a jump back re-evaluates.
        let hover = ReferenceSection::default();
        let mut schedule = hover.setpoint_schedule(1e-3);
        assert_eq!(schedule.at(5), hover.setpoint_rad(5e-3));
        assert_eq!(schedule.at(1), hover.setpoint_rad(1e-3));
        assert_eq!(schedule.at(u64::MAX - 1), hover.setpoint_rad(1e-3));
    }

    #[test]
    fn fast_floor_equals_the_library_floor() {
        let values = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999_999_999_999_999_6,
            -3.000_000_000_000_000_4,
            1e15 + 0.5,
            -1e15 - 0.5,
            4.5e15,
            -4.6e15,
            1e300,
            -1e300,
            f64::INFINITY,
        ];
        for x in values {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        for k in -2000..2000 {
            let x = f64::from(k) * 0.37 + 1e-3;
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        assert!(floor(f64::NAN).is_nan());
    }
}
