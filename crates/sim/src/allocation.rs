//! `controller.allocation`: the flight code's allocation method
//! ([`hexadob_control::allocation`]).
//!
//! ```toml
//! [controller]
//! allocation = "pseudo-inverse"   # | "sequential-desaturation" | "weighted-least-squares"
//! ```
//!
//! The default, `pseudo-inverse`, is the mixer of eqs. 8–10 with torque-first
//! desaturation; `sequential-desaturation` is PX4's (air-mode off);
//! `weighted-least-squares` the active-set WLS with its default settings
//! ([`hexadob_control::WlsSettings::default`]: axis weights 1, 10, 10, 0.1 on
//! thrust, roll, pitch, yaw; γ = 1e-6; at most 100 iterations). With ideal
//! actuation (no rotors) the key changes nothing.

use hexadob_control::{AllocationMethod, Real, WlsSettings};
use serde::{Deserialize, Serialize};

/// `controller.allocation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AllocationName {
    /// Minimum-norm allocation with closed-form desaturation (the default).
    #[default]
    PseudoInverse,
    /// PX4's sequential desaturation.
    SequentialDesaturation,
    /// Active-set weighted least squares, default settings.
    WeightedLeastSquares,
}

impl AllocationName {
    /// Whether it is the default, `"pseudo-inverse"`.
    pub fn is_default(&self) -> bool {
        *self == AllocationName::PseudoInverse
    }

    /// The flight code's method in precision `T`.
    pub fn method<T: Real>(&self) -> AllocationMethod<T> {
        match self {
            AllocationName::PseudoInverse => AllocationMethod::PseudoInverse,
            AllocationName::SequentialDesaturation => AllocationMethod::SequentialDesaturation,
            AllocationName::WeightedLeastSquares => {
                AllocationMethod::WeightedLeastSquares(WlsSettings::default())
            }
        }
    }
}
