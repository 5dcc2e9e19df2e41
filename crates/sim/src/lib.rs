//! # hexadob-sim: the nonlinear hexarotor simulator
//!
//! The paper's evidence is simulation (section 5). This crate runs the flight
//! code of `hexadob-control` against a nonlinear rigid-body attitude plant on a
//! spherical joint (section 2, eqs. 1–13), with the actuators, uncertainty,
//! disturbances, references and sensors a scenario file describes, and
//! measures the run: tracking errors, ultimate bounds, and how well the
//! observer's Δ̂ follows the true total disturbance Δ of eq. 26.
//!
//! | module | holds |
//! |---|---|
//! | [`airframe`] | rotor geometry (named layouts or a rotor list) → the 6×N effectiveness matrix, PX4's convention |
//! | [`px4_params`] | PX4 geometry (`CA_ROTOR*`) from an airframe script or a QGroundControl `.params` export |
//! | [`vehicle`] | Table 1 parameters, V of eq. 11, rotor torques of eq. 9 |
//! | [`plant`] | quaternion attitude (eq. 2), Euler's equation (eq. 4), RK4, Euler angles (eq. 1) |
//! | [`euler_tracking`] | eq. 1 read backwards sample after sample, mostly without atan2 |
//! | [`rotors`] | rotor speed limits and first-order motor lag |
//! | [`disturbance`] | w(t): eq. 48 sines, constants, steps, gusts, series (CSV in `series`); the memory budget of their tables |
//! | [`sensors`] | gyro noise and bias, attitude noise, delay |
//! | [`scenario`] | the TOML scenario format (checked in `validation`) |
//! | [`toml_input`] | exact-length arrays and bounded error messages of scenario files |
//! | [`controllers`] | the scenario's controller design and flight code (f64/f32) |
//! | [`run`] | the closed loop and the true Δ (eq. 26); samples streamed to a [`SampleSink`] |
//! | [`metrics`] | errors, ultimate bounds, estimate quality |
//! | [`field_path`] | paths to scenario fields (`disturbance.sine[0].phase_rad`) on the scenario's serde value |
//! | [`distributions`] | uniform, normal, truncated-normal, log-uniform, choice; Φ, Φ⁻¹ |
//! | [`dispersion`] | `[[dispersion]]`: fields drawn per run of a campaign, checked before any run |
//! | [`field_scale`] | one numeric field swept by a scalar (a multiplier, or an integer's value) for a failure-boundary search |
//! | [`failure`] | `[failure]`: when a run counts as a failure |
//! | [`monte_carlo`] | run k of a campaign: its seed from (S, k) alone, its draw, its row of results |
//! | [`stats`] | Wilson intervals, quantiles with distribution-free intervals, streaming accumulators |
//!
//! ```
//! use hexadob_sim::{Scenario, Simulation};
//! let scenario = Scenario::from_toml_str(r#"
//!     name = "short case 3 hover"
//!     [uncertainty]
//!     input_gain_scale = [1.9, 1.9, 1.9]
//!     [[disturbance.sine]]
//!     amplitude = [70.0, 60.0, 5000.0]
//!     frequency_rad_s = [1.2, 1.2, 0.5]
//!     [controller]
//!     kind = "lqr+dob"
//!     [simulation]
//!     duration_s = 0.5
//! "#)?;
//! let mut sim = Simulation::new(&scenario, &[])?;
//! let out = sim.run(true, |_| {})?;
//! assert_eq!(out.metrics.steps, 500);
//! assert!(out.metrics.axes.phi.max_abs_err_deg < 1e-3);
//! # Ok::<(), hexadob_sim::SimError>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod airframe;
pub mod allocation;
pub mod controllers;
pub mod dispersion;
pub mod distributions;
pub mod disturbance;
pub mod error;
pub mod euler_tracking;
pub mod failure;
pub mod faults;
pub mod field_path;
pub mod field_scale;
pub mod metrics;
pub mod monte_carlo;
pub mod plant;
pub mod px4_params;
pub mod rank_select;
pub mod rotors;
pub mod run;
pub mod scenario;
pub mod sensors;
mod series;
pub mod stats;
pub mod survivability;
pub mod toml_input;
mod validation;
pub mod vehicle;

pub use controllers::ControllerDesign;
pub use disturbance::{Disturbance, DisturbanceSettings, Entry, TimeSeries};
pub use error::SimError;
pub use metrics::{AxisMetrics, Metrics};
pub use plant::{AttitudeState, Plant};
pub use rotors::{RotorBank, RotorSettings};
pub use run::{NoRecording, RunOutput, RunSummary, Sample, SampleSink, Simulation, SinkError};
pub use scenario::Scenario;
pub use sensors::{SensorSettings, Sensors};
pub use vehicle::{VehicleParams, VehicleScales};
