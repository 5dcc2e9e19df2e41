//! # hexadob-sim: the nonlinear hexarotor simulator
//!
//! Work in progress: vehicle, plant, actuators, disturbances and scenarios land here.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod disturbance;
pub mod error;
pub mod plant;
pub mod rotors;
pub mod sensors;
pub mod vehicle;

pub use disturbance::{Disturbance, DisturbanceSettings, Entry, TimeSeries};
pub use error::SimError;
pub use plant::{AttitudeState, Plant};
pub use rotors::{RotorBank, RotorSettings};
pub use sensors::{SensorSettings, Sensors};
pub use vehicle::{VehicleParams, VehicleScales};
