//! Run metrics, accumulated sample by sample so that a run can be measured
//! without being recorded.
//!
//! Per axis (roll φ, pitch θ, yaw ψ), with e = η − r the true tracking error:
//!
//! - `max_abs_err_deg`: max |e| over the run;
//! - `rms_err_deg`: √(mean e²) over the run;
//! - `ultimate_bound_deg`: max |e| for t ≥ `settle_time_s` (section 5's
//!   "ultimately bounded in ...", Theorem 9's ε);
//! - `dob_estimate_rms`: √(mean (Δ̂ − Δ)²) over the run, Δ the true total
//!   disturbance of eq. 26, in the units of u (rad²/s²).
//!
//! At the top level: `settle_time_s`, `saturation_fraction` (share of
//! controller steps in which the mixer limited thrust or torque),
//! `rejected_steps` (samples the controller rejected and held its last command
//! for: a run fails once more than [`MAX_REJECTED_FRACTION`] of them are),
//! `steps` (controller steps) and `wall_time_s`.
//!
//! A run with `[[fault]]` entries, or in which the flight code's fault
//! detector isolated a rotor, also has `fault` ([`FaultMetrics`]): when the
//! first fault happened and to which rotor, when the flight code learned of it
//! and which rotor it isolated, and the attitude, thrust and yaw-rate figures
//! after it. Other runs have no `fault` key.

use serde::{Deserialize, Serialize};

/// Largest share of its samples the controller may reject in a run (1 %):
/// beyond, the run fails ([`crate::SimError::InputRejected`]), since its
/// numbers would describe a controller that held stale commands. Below, the
/// count is in [`Metrics::rejected_steps`] and the CLI says so.
pub const MAX_REJECTED_FRACTION: f64 = 0.01;

/// Metrics of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisMetrics {
    /// max |η − r| over the run, deg.
    pub max_abs_err_deg: f64,
    /// rms of η − r over the run, deg.
    pub rms_err_deg: f64,
    /// max |η − r| for t ≥ settle_time_s, deg.
    pub ultimate_bound_deg: f64,
    /// rms of Δ̂ − Δ over the run, rad²/s² (units of u).
    pub dob_estimate_rms: f64,
    /// rms of the true total disturbance Δ over the run, rad²/s² (the scale
    /// against which `dob_estimate_rms` reads).
    pub delta_rms: f64,
    /// max |u| (eq. 18) over the run, rad²/s².
    pub max_abs_u: f64,
}

/// The three axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// Roll.
    pub phi: AxisMetrics,
    /// Pitch.
    pub theta: AxisMetrics,
    /// Yaw.
    pub psi: AxisMetrics,
}

impl Axes {
    /// The axes in order φ, θ, ψ.
    pub fn as_array(&self) -> [&AxisMetrics; 3] {
        [&self.phi, &self.theta, &self.psi]
    }
}

/// Metrics of a run, as written to `metrics.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// Per-axis metrics.
    pub axes: Axes,
    /// Start of the ultimate-bound window, s.
    pub settle_time_s: f64,
    /// Share of controller steps in which the mixer limited thrust or torque.
    pub saturation_fraction: f64,
    /// Share of controller steps with some rotor commanded outside its limits.
    pub rotor_limit_fraction: f64,
    /// Controller steps in which |θ| exceeded the controller's pitch guard.
    pub near_singularity_steps: u64,
    /// Samples the controller rejected (a non-finite measurement or reference,
    /// or a bad step size): it held its last command instead.
    #[serde(default)]
    pub rejected_steps: u64,
    /// Controller steps run.
    pub steps: u64,
    /// The first fault and its handling (absent without faults or detections).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault: Option<FaultMetrics>,
    /// Wall-clock time of the closed loop, s (with recording, including the sample sink's
    /// time: `simulate` and `reproduce` write the time series as the loop runs).
    pub wall_time_s: f64,
}

/// How long after a fault the attitude must have settled for
/// [`FaultMetrics::attitude_bound_after_deg`], s (the rotor-failure bar:
/// within 1° from 2 s after the fault).
pub const FAULT_SETTLE_S: f64 = 2.0;

/// The first fault of a run and what the flight code made of it; `None`
/// (JSON `null`) where a figure does not apply.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultMetrics {
    /// When the first `[[fault]]` happened, s (`None`: the run has none).
    pub time_s: Option<f64>,
    /// Its rotor, 1-based (`None`: no fault).
    pub rotor: Option<usize>,
    /// When the flight code learned of a failed rotor: the step the oracle
    /// told it (`"known"`) or its detector isolated one (`"observer"`), s;
    /// `None` if never (always with `"none"`). A detection before `time_s`,
    /// or without any fault, is a false alarm.
    pub detected_at_s: Option<f64>,
    /// The rotor it learned of first, 1-based.
    pub isolated_rotor: Option<usize>,
    /// max |e| over roll and pitch from `time_s` on, deg.
    pub attitude_peak_after_deg: Option<f64>,
    /// max |e| over roll and pitch from `time_s` + [`FAULT_SETTLE_S`] on, deg.
    pub attitude_bound_after_deg: Option<f64>,
    /// Least and greatest collective thrust of the rotors from `time_s` on,
    /// as a share of the true m·g (`None` without modelled rotors).
    pub thrust_range_after_mg: Option<[f64; 2]>,
    /// max |Ω_z| (true body yaw rate) from `time_s` + [`FAULT_SETTLE_S`] on, deg/s.
    pub max_yaw_rate_after_deg_s: Option<f64>,
    /// |Ω_z| at the end of the run, deg/s.
    pub yaw_rate_end_deg_s: Option<f64>,
}

/// Online accumulator for [`Metrics`].
#[derive(Debug, Clone, Default)]
pub struct MetricsAccumulator {
    settle_time_s: f64,
    n: u64,
    max_abs_err: [f64; 3],
    sum_sq_err: [f64; 3],
    ultimate: [f64; 3],
    sum_sq_est: [f64; 3],
    sum_sq_delta: [f64; 3],
    max_abs_u: [f64; 3],
    saturated: u64,
    rotor_limited: u64,
    near_singularity: u64,
    rejected: u64,
}

/// One controller sample's worth of metric inputs.
#[derive(Debug, Clone, Copy)]
pub struct MetricSample {
    /// Time, s.
    pub t_s: f64,
    /// True tracking error η − r, deg.
    pub err_deg: [f64; 3],
    /// Δ̂ (eq. 30).
    pub delta_hat: [f64; 3],
    /// True Δ (eq. 26).
    pub delta: [f64; 3],
    /// u (eq. 18).
    pub u: [f64; 3],
    /// The mixer limited thrust or torque.
    pub saturated: bool,
    /// Some rotor demand lay outside its limits.
    pub rotor_limited: bool,
    /// The controller's singularity flag.
    pub near_singularity: bool,
    /// The controller rejected the sample (held its last command).
    pub rejected: bool,
}

impl MetricsAccumulator {
    /// A new accumulator measuring the ultimate bound from `settle_time_s`.
    pub fn new(settle_time_s: f64) -> Self {
        Self {
            settle_time_s,
            ..Self::default()
        }
    }

    /// Adds one controller sample.
    pub fn add(&mut self, s: &MetricSample) {
        // Running maxima as comparisons: like f64::max, a NaN sample leaves
        // the maximum unchanged (and the maxima start at 0, never NaN).
        let raise = |max: &mut f64, x: f64| {
            if x > *max {
                *max = x;
            }
        };
        self.n += 1;
        let settled = s.t_s >= self.settle_time_s;
        for i in 0..3 {
            let e = s.err_deg[i].abs();
            raise(&mut self.max_abs_err[i], e);
            self.sum_sq_err[i] += e * e;
            if settled {
                raise(&mut self.ultimate[i], e);
            }
            let d = s.delta_hat[i] - s.delta[i];
            self.sum_sq_est[i] += d * d;
            self.sum_sq_delta[i] += s.delta[i] * s.delta[i];
            raise(&mut self.max_abs_u[i], s.u[i].abs());
        }
        self.saturated += u64::from(s.saturated);
        self.rotor_limited += u64::from(s.rotor_limited);
        self.near_singularity += u64::from(s.near_singularity);
        self.rejected += u64::from(s.rejected);
    }

    /// The metrics so far.
    pub fn finish(&self, scenario: &str, wall_time_s: f64) -> Metrics {
        let n = self.n.max(1) as f64;
        let axis = |i: usize| AxisMetrics {
            max_abs_err_deg: self.max_abs_err[i],
            rms_err_deg: (self.sum_sq_err[i] / n).sqrt(),
            ultimate_bound_deg: self.ultimate[i],
            dob_estimate_rms: (self.sum_sq_est[i] / n).sqrt(),
            delta_rms: (self.sum_sq_delta[i] / n).sqrt(),
            max_abs_u: self.max_abs_u[i],
        };
        Metrics {
            scenario: scenario.to_string(),
            axes: Axes {
                phi: axis(0),
                theta: axis(1),
                psi: axis(2),
            },
            settle_time_s: self.settle_time_s,
            saturation_fraction: self.saturated as f64 / n,
            rotor_limit_fraction: self.rotor_limited as f64 / n,
            near_singularity_steps: self.near_singularity,
            rejected_steps: self.rejected,
            steps: self.n,
            fault: None,
            wall_time_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t_s: f64, e: f64, est_err: f64) -> MetricSample {
        MetricSample {
            t_s,
            err_deg: [e, -2.0 * e, 0.0],
            delta_hat: [est_err, 0.0, 0.0],
            delta: [0.0, 1.0, 0.0],
            u: [1.0, -3.0, 0.0],
            saturated: t_s > 1.5,
            rotor_limited: false,
            near_singularity: false,
            rejected: t_s == 1.0,
        }
    }

    #[test]
    fn metrics_follow_their_definitions() {
        let mut acc = MetricsAccumulator::new(1.0);
        // t = 0, 0.5, 1.0, 1.5, 2.0 with errors 4, 3, 2, 1, 0.5.
        for (k, e) in [4.0, 3.0, 2.0, 1.0, 0.5].iter().enumerate() {
            acc.add(&sample(k as f64 * 0.5, *e, 0.1 * k as f64));
        }
        let m = acc.finish("x", 0.0);
        assert_eq!(m.steps, 5);
        assert_eq!(m.axes.phi.max_abs_err_deg, 4.0);
        assert_eq!(m.axes.theta.max_abs_err_deg, 8.0);
        // Ultimate bound: t >= 1.0 -> errors 2, 1, 0.5.
        assert_eq!(m.axes.phi.ultimate_bound_deg, 2.0);
        let rms = ((16.0 + 9.0 + 4.0 + 1.0 + 0.25) / 5.0f64).sqrt();
        assert!((m.axes.phi.rms_err_deg - rms).abs() < 1e-15);
        let est = ((0.0 + 0.01 + 0.04 + 0.09 + 0.16) / 5.0f64).sqrt();
        assert!((m.axes.phi.dob_estimate_rms - est).abs() < 1e-15);
        assert!((m.axes.theta.dob_estimate_rms - 1.0).abs() < 1e-15);
        assert_eq!(m.axes.theta.max_abs_u, 3.0);
        assert!((m.saturation_fraction - 0.2).abs() < 1e-15);
        assert_eq!(m.rejected_steps, 1);
    }
}
