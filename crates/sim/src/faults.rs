//! Rotor faults injected into the plant: `[[fault]]` entries of a scenario.
//!
//! ```toml
//! [[fault]]
//! rotor = 1            # 1..=N, the airframe's numbering
//! time_s = 10.0        # when it happens
//! kind = "off"         # "off" | "stuck" | "efficiency"
//! # efficiency = 0.6        (kind = "efficiency": thrust and reaction torque × η, η ∈ [0, 1])
//! # stuck_speed_rad_s = 2500.0  (kind = "stuck": the rotor keeps this speed, within the limits)
//! ```
//!
//! From `time_s` on, the rotor bank ([`crate::rotors::RotorBank`]) ignores the
//! flight code's command for that rotor: `off` stops it at once (speed 0, no
//! spin-down), `stuck` holds it at `stuck_speed_rad_s`, and `efficiency`
//! follows the command but scales what it produces, ω_i² → η·ω_i², in both
//! thrust and reaction torque (a damaged propeller).
//!
//! `controller.fault_handling` says whether the flight code learns of it:
//! with `"none"` (the default) it is not told and keeps allocating to all
//! rotors; with `"known"` (an oracle, for comparison with a detector) the
//! simulator tells the controller, at the step of each fault's `time_s`, which
//! rotor failed ([`hexadob_control::AttitudeController::set_failed_rotors`]),
//! and its mixer allocates on the reduced matrix from then on; with
//! `"observer"` it is not told, but detects and isolates the lost rotor from
//! its disturbance observer's Δ̂ ([`hexadob_control::fault_detection`]) and
//! then reallocates in the same way.

use crate::error::SimError;
use hexadob_design::error::Num;
use serde::{Deserialize, Serialize};

/// `controller.fault_handling`: whether the flight code is told of faults.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultHandling {
    /// Not told: the controller allocates to every rotor.
    #[default]
    None,
    /// Told at each fault's time which rotor failed (an oracle).
    Known,
    /// Not told: the flight code detects and isolates a lost rotor from its
    /// observer's Δ̂ ([`hexadob_control::fault_detection`]) and then
    /// reallocates as with `Known`. Needs modelled rotors (with ideal
    /// actuation there is no mixer and nothing to isolate).
    Observer,
}

impl FaultHandling {
    /// Whether it is the default, `"none"`.
    pub fn is_none(&self) -> bool {
        *self == FaultHandling::None
    }
}

/// What fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKind {
    /// The rotor stops.
    Off,
    /// The rotor keeps one speed whatever it is told.
    Stuck,
    /// The rotor produces a fraction of its thrust and reaction torque.
    Efficiency,
}

/// One `[[fault]]` entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// The rotor, 1-based in the airframe's numbering.
    pub rotor: usize,
    /// When the fault happens, s.
    pub time_s: f64,
    /// What fails.
    pub kind: FaultKind,
    /// η ∈ [0, 1] for `kind = "efficiency"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub efficiency: Option<f64>,
    /// The speed the rotor keeps for `kind = "stuck"`, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stuck_speed_rad_s: Option<f64>,
}

/// What a fault does to its rotor in the bank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RotorFault {
    /// Held at this speed, rad/s (0 for `off`).
    Held(f64),
    /// Follows its command; produces η·ω².
    Efficiency(f64),
}

impl FaultSpec {
    /// The fault as the bank applies it.
    pub fn effect(&self) -> RotorFault {
        match self.kind {
            FaultKind::Off => RotorFault::Held(0.0),
            FaultKind::Stuck => RotorFault::Held(self.stuck_speed_rad_s.unwrap_or(0.0)),
            FaultKind::Efficiency => RotorFault::Efficiency(self.efficiency.unwrap_or(1.0)),
        }
    }

    /// Checks entry `index` against an airframe of `rotors` rotors and the
    /// rotor speed limits; errors name the field.
    pub fn validate(
        &self,
        index: usize,
        rotors: usize,
        speed_min_rad_s: f64,
        speed_max_rad_s: f64,
    ) -> Result<(), SimError> {
        let field = |name: &str| format!("fault[{index}].{name}");
        if !(1..=rotors).contains(&self.rotor) {
            return Err(SimError::invalid(
                field("rotor"),
                format!("is {}: the airframe has rotors 1 to {rotors}", self.rotor),
            ));
        }
        if !(self.time_s.is_finite() && self.time_s >= 0.0) {
            return Err(SimError::invalid(
                field("time_s"),
                format!("must be finite and non-negative, got {}", Num(self.time_s)),
            ));
        }
        match (self.kind, self.efficiency, self.stuck_speed_rad_s) {
            (FaultKind::Efficiency, Some(e), None) => {
                if !(0.0..=1.0).contains(&e) {
                    return Err(SimError::invalid(
                        field("efficiency"),
                        format!("must lie in [0, 1], got {}", Num(e)),
                    ));
                }
            }
            (FaultKind::Efficiency, None, _) => {
                return Err(SimError::invalid(
                    field("efficiency"),
                    "is needed with kind = \"efficiency\" (the fraction of thrust kept, in [0, 1])",
                ));
            }
            (FaultKind::Stuck, None, Some(w)) => {
                if !(speed_min_rad_s..=speed_max_rad_s).contains(&w) {
                    return Err(SimError::invalid(
                        field("stuck_speed_rad_s"),
                        format!(
                            "must lie within the rotor limits [{}, {}] rad/s, got {}",
                            Num(speed_min_rad_s),
                            Num(speed_max_rad_s),
                            Num(w)
                        ),
                    ));
                }
            }
            (FaultKind::Stuck, _, None) => {
                return Err(SimError::invalid(
                    field("stuck_speed_rad_s"),
                    "is needed with kind = \"stuck\" (the speed the rotor keeps, rad/s)",
                ));
            }
            (FaultKind::Off, None, None) => {}
            (_, Some(_), _) => {
                return Err(SimError::invalid(
                    field("efficiency"),
                    "belongs to kind = \"efficiency\" only",
                ));
            }
            (_, _, Some(_)) => {
                return Err(SimError::invalid(
                    field("stuck_speed_rad_s"),
                    "belongs to kind = \"stuck\" only",
                ));
            }
        }
        Ok(())
    }
}
