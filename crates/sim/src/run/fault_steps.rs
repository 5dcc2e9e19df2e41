//! The scenario's `[[fault]]` entries stepped with the closed loop of
//! [`crate::run`].
//!
//! At controller step k (t_k = k·h) every fault with `time_s ≤ t_k` not yet
//! applied is applied, in time order (stable for equal times):
//!
//! - to the plant: the rotor bank holds or scales that rotor from then on
//!   ([`RotorBank::fail`]), before it takes the step's command;
//! - to the flight code, with `controller.fault_handling = "known"` only (an
//!   oracle): the controller is told the set of failed rotors before it steps
//!   ([`AttitudeController::set_failed_rotors`]). With `"none"` it is never
//!   told.

use crate::faults::{FaultHandling, FaultSpec};
use crate::rotors::RotorBank;
use hexadob_control::{AttitudeController, Real};

/// Where a run stands in its faults.
#[derive(Debug, Clone)]
pub(super) struct FaultSteps {
    /// The faults in time order (stable for equal times).
    faults: Vec<FaultSpec>,
    /// Whether the controller is told of each fault at its step.
    tell: bool,
    /// The next fault to apply to the rotor bank.
    next_applied: usize,
    /// The next fault to tell the controller of.
    next_told: usize,
    /// Rotors told failed so far (bit i: rotor i + 1).
    told: u16,
}

impl FaultSteps {
    /// `faults` (already in time order) stepped with `handling`.
    pub(super) fn new(faults: &[FaultSpec], handling: FaultHandling) -> Self {
        Self {
            faults: faults.to_vec(),
            tell: handling == FaultHandling::Known,
            next_applied: 0,
            next_told: 0,
            told: 0,
        }
    }

    /// With `"known"` handling, tells `controller` of every fault due by `t_s`
    /// (before it steps at `t_s`).
    #[inline]
    pub(super) fn tell_controller<T: Real, const N: usize>(
        &mut self,
        t_s: f64,
        controller: &mut AttitudeController<T, N>,
    ) {
        if !self.tell {
            return;
        }
        while let Some(f) = self.faults.get(self.next_told).filter(|f| f.time_s <= t_s) {
            self.told |= 1 << (f.rotor - 1);
            controller.set_failed_rotors(self.told);
            self.next_told += 1;
        }
    }

    /// Applies to `bank` every fault due by `t_s` (before it takes the
    /// command of the step at `t_s`).
    #[inline]
    pub(super) fn apply_to_bank<const N: usize>(&mut self, t_s: f64, bank: &mut RotorBank<N>) {
        while let Some(f) = self
            .faults
            .get(self.next_applied)
            .filter(|f| f.time_s <= t_s)
        {
            bank.fail(f.rotor - 1, f.effect());
            self.next_applied += 1;
        }
    }
}
