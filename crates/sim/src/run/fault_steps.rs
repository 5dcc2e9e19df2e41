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
//!   told; with `"observer"` its own detector may isolate a rotor.
//!
//! It also keeps the figures of [`FaultMetrics`]: the first fault, when the
//! flight code's mask of failed rotors first became non-zero (told or
//! detected) and which rotor, and the attitude, thrust and yaw rate from the
//! fault on. They are kept only in runs with faults or a detector, so that
//! other runs do exactly what they did before.

use crate::faults::{FaultHandling, FaultSpec};
use crate::metrics::{FaultMetrics, FAULT_SETTLE_S};
use crate::rotors::RotorBank;
use hexadob_control::{AttitudeController, Real};
use nalgebra::Vector3;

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
    /// Whether [`FaultSteps::note`] keeps figures (faults, or a detector).
    watched: bool,
    /// When the flight code first had a failed rotor, and the lowest one (0-based).
    learned: Option<(f64, usize)>,
    /// Figures from the first fault on.
    peak_deg: f64,
    bound_deg: f64,
    thrust_mg: Option<[f64; 2]>,
    yaw_rate_max_rad_s: f64,
    yaw_rate_end_rad_s: f64,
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
            watched: !faults.is_empty() || handling == FaultHandling::Observer,
            learned: None,
            peak_deg: 0.0,
            bound_deg: 0.0,
            thrust_mg: None,
            yaw_rate_max_rad_s: 0.0,
            yaw_rate_end_rad_s: 0.0,
        }
    }

    /// Whether the loop should call [`FaultSteps::note`] (the run has faults
    /// or a detector).
    #[inline(always)]
    pub(super) fn watched(&self) -> bool {
        self.watched
    }

    /// Notes step `t_s`: the flight code's mask of failed rotors after its
    /// step, the true error η − r (deg), the true yaw rate Ω_z and the
    /// rotors' collective thrust over the true m·g (`None` without rotors).
    pub(super) fn note(
        &mut self,
        t_s: f64,
        failed_rotors: u16,
        err_deg: &Vector3<f64>,
        yaw_rate_rad_s: f64,
        thrust_mg: Option<f64>,
    ) {
        if self.learned.is_none() && failed_rotors != 0 {
            self.learned = Some((t_s, failed_rotors.trailing_zeros() as usize));
        }
        let Some(t_fault) = self.faults.first().map(|f| f.time_s) else {
            return;
        };
        if t_s < t_fault {
            return;
        }
        let rp = err_deg[0].abs().max(err_deg[1].abs());
        self.peak_deg = self.peak_deg.max(rp);
        if let Some(x) = thrust_mg {
            let r = self.thrust_mg.get_or_insert([x, x]);
            r[0] = r[0].min(x);
            r[1] = r[1].max(x);
        }
        self.yaw_rate_end_rad_s = yaw_rate_rad_s.abs();
        if t_s >= t_fault + FAULT_SETTLE_S {
            self.bound_deg = self.bound_deg.max(rp);
            self.yaw_rate_max_rad_s = self.yaw_rate_max_rad_s.max(yaw_rate_rad_s.abs());
        }
    }

    /// The figures of the run, `None` if it had neither faults nor a detection.
    pub(super) fn metrics(&self, end_s: f64) -> Option<FaultMetrics> {
        let first = self.faults.first();
        if first.is_none() && self.learned.is_none() {
            return None;
        }
        let after = |from_s: f64, x: f64| first.filter(|_| end_s >= from_s).map(|_| x);
        let t_fault = first.map_or(f64::INFINITY, |f| f.time_s);
        Some(FaultMetrics {
            time_s: first.map(|f| f.time_s),
            rotor: first.map(|f| f.rotor),
            detected_at_s: self.learned.map(|(t, _)| t),
            isolated_rotor: self.learned.map(|(_, j)| j + 1),
            attitude_peak_after_deg: after(t_fault, self.peak_deg),
            attitude_bound_after_deg: after(t_fault + FAULT_SETTLE_S, self.bound_deg),
            thrust_range_after_mg: self.thrust_mg,
            max_yaw_rate_after_deg_s: after(
                t_fault + FAULT_SETTLE_S,
                self.yaw_rate_max_rad_s.to_degrees(),
            ),
            yaw_rate_end_deg_s: after(t_fault, self.yaw_rate_end_rad_s.to_degrees()),
        })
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
