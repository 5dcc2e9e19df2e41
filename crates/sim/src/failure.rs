//! `[failure]`: when a run of a campaign counts as a failure.
//!
//! A run fails when any of these holds:
//!
//! | criterion | key | default |
//! |---|---|---|
//! | it diverged (non-finite state, pitch at the Euler singularity, a body rate beyond the flight code's envelope, or too many rejected samples: [`crate::run`]) | always | — |
//! | its ultimate bound (max \|η − r\| from the settle time on) exceeds the limit on some axis | `max_ultimate_bound_deg` | 5° |
//! | the mixer limited thrust or torque in more than the given share of its controller steps | `max_saturation_percent` | 5 % |
//!
//! A limit of `inf` (TOML `inf`) switches a criterion off. The verdict lists
//! every criterion a run meets, so that a campaign can say why its runs fail.

use crate::error::SimError;
use hexadob_design::error::Num;
use serde::{Deserialize, Serialize};

/// Default `max_ultimate_bound_deg`.
pub const DEFAULT_MAX_ULTIMATE_BOUND_DEG: f64 = 5.0;
/// Default `max_saturation_percent`.
pub const DEFAULT_MAX_SATURATION_PERCENT: f64 = 5.0;

/// The `[failure]` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureCriteria {
    /// A run whose ultimate bound exceeds this on any axis fails, deg (default 5).
    #[serde(default = "default_bound")]
    pub max_ultimate_bound_deg: f64,
    /// A run whose mixer limited thrust or torque in more than this share of its
    /// controller steps fails, % (default 5).
    #[serde(default = "default_saturation")]
    pub max_saturation_percent: f64,
}

fn default_bound() -> f64 {
    DEFAULT_MAX_ULTIMATE_BOUND_DEG
}

fn default_saturation() -> f64 {
    DEFAULT_MAX_SATURATION_PERCENT
}

impl Default for FailureCriteria {
    fn default() -> Self {
        Self {
            max_ultimate_bound_deg: DEFAULT_MAX_ULTIMATE_BOUND_DEG,
            max_saturation_percent: DEFAULT_MAX_SATURATION_PERCENT,
        }
    }
}

/// The measured outcome of a run the criteria look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunMeasure {
    /// The run completed with these figures.
    Completed {
        /// Ultimate bound per axis (φ, θ, ψ), deg.
        ultimate_bound_deg: [f64; 3],
        /// Share of controller steps with thrust or torque limited, 0–1.
        saturation_fraction: f64,
    },
    /// The run diverged at `t_s`.
    Diverged {
        /// When, s.
        t_s: f64,
    },
}

/// One reason a run failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FailureReason {
    /// It diverged at `t_s`.
    Diverged {
        /// When, s.
        t_s: f64,
    },
    /// The ultimate bound of `axis` (0 φ, 1 θ, 2 ψ) exceeded the limit.
    UltimateBound {
        /// The axis.
        axis: usize,
        /// Its ultimate bound, deg.
        bound_deg: f64,
    },
    /// The mixer saturated in too many steps.
    Saturation {
        /// Share of saturated steps, %.
        percent: f64,
    },
}

impl std::fmt::Display for FailureReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Diverged { t_s } => write!(f, "diverged at t = {} s", Num(*t_s)),
            Self::UltimateBound { axis, bound_deg } => write!(
                f,
                "ultimate bound of {} deg on {}",
                Num(*bound_deg),
                ["phi", "theta", "psi"][(*axis).min(2)]
            ),
            Self::Saturation { percent } => {
                write!(f, "saturated in {} % of the steps", Num(*percent))
            }
        }
    }
}

/// Why a run failed; empty when it did not.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Verdict {
    /// Every criterion the run met, in the order of the table above.
    pub reasons: Vec<FailureReason>,
}

impl Verdict {
    /// Whether the run failed.
    pub fn failed(&self) -> bool {
        !self.reasons.is_empty()
    }
}

impl FailureCriteria {
    /// Checks the limits; errors name `failure.<key>`.
    pub fn validate(&self) -> Result<(), SimError> {
        let b = self.max_ultimate_bound_deg;
        if b.is_nan() || b <= 0.0 {
            return Err(SimError::invalid(
                "failure.max_ultimate_bound_deg",
                format!("must be positive (inf for no limit), got {}", Num(b)),
            ));
        }
        let s = self.max_saturation_percent;
        if s.is_nan() || s < 0.0 {
            return Err(SimError::invalid(
                "failure.max_saturation_percent",
                format!("must be non-negative (inf for no limit), got {}", Num(s)),
            ));
        }
        Ok(())
    }

    /// The verdict on a run.
    pub fn classify(&self, measure: &RunMeasure) -> Verdict {
        let mut reasons = Vec::new();
        match *measure {
            RunMeasure::Diverged { t_s } => reasons.push(FailureReason::Diverged { t_s }),
            RunMeasure::Completed {
                ultimate_bound_deg,
                saturation_fraction,
            } => {
                for (axis, &bound_deg) in ultimate_bound_deg.iter().enumerate() {
                    // A NaN bound is no evidence of success.
                    if bound_deg > self.max_ultimate_bound_deg || bound_deg.is_nan() {
                        reasons.push(FailureReason::UltimateBound { axis, bound_deg });
                    }
                }
                let percent = 100.0 * saturation_fraction;
                if percent > self.max_saturation_percent || percent.is_nan() {
                    reasons.push(FailureReason::Saturation { percent });
                }
            }
        }
        Verdict { reasons }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn completed(bound: [f64; 3], sat: f64) -> RunMeasure {
        RunMeasure::Completed {
            ultimate_bound_deg: bound,
            saturation_fraction: sat,
        }
    }

    #[test]
    fn each_criterion_fails_a_run_at_its_limit() {
        let c = FailureCriteria::default();
        assert_eq!(c.max_ultimate_bound_deg, 5.0);
        assert_eq!(c.max_saturation_percent, 5.0);
        assert!(!c.classify(&completed([5.0, 0.1, 4.9], 0.05)).failed());
        assert_eq!(
            c.classify(&completed([0.0, 5.000_001, 0.0], 0.0)).reasons,
            [FailureReason::UltimateBound {
                axis: 1,
                bound_deg: 5.000_001
            }]
        );
        assert_eq!(
            c.classify(&completed([0.0, 0.0, 0.0], 0.050_001))
                .reasons
                .len(),
            1
        );
        let v = c.classify(&completed([6.0, 0.0, 7.0], 0.5));
        assert_eq!(
            v.reasons,
            [
                FailureReason::UltimateBound {
                    axis: 0,
                    bound_deg: 6.0
                },
                FailureReason::UltimateBound {
                    axis: 2,
                    bound_deg: 7.0
                },
                FailureReason::Saturation { percent: 50.0 },
            ]
        );
        assert_eq!(
            c.classify(&RunMeasure::Diverged { t_s: 1.5 }).reasons,
            [FailureReason::Diverged { t_s: 1.5 }]
        );
        assert!(c.classify(&completed([f64::NAN, 0.0, 0.0], 0.0)).failed());
        assert_eq!(
            c.classify(&completed([0.0; 3], f64::NAN)).reasons.len(),
            1,
            "a NaN saturation share fails"
        );
        let off = FailureCriteria {
            max_ultimate_bound_deg: f64::INFINITY,
            max_saturation_percent: f64::INFINITY,
        };
        assert!(!off.classify(&completed([1e9, 1e9, 1e9], 1.0)).failed());
        assert!(off.classify(&RunMeasure::Diverged { t_s: 0.0 }).failed());
    }

    #[test]
    fn reasons_read_as_sentences() {
        assert_eq!(
            FailureReason::Diverged { t_s: 2.5 }.to_string(),
            "diverged at t = 2.5 s"
        );
        assert_eq!(
            FailureReason::UltimateBound {
                axis: 2,
                bound_deg: 7.0
            }
            .to_string(),
            "ultimate bound of 7 deg on psi"
        );
        assert_eq!(
            FailureReason::Saturation { percent: 12.5 }.to_string(),
            "saturated in 12.5 % of the steps"
        );
    }

    #[test]
    fn limits_are_checked() {
        assert!(FailureCriteria::default().validate().is_ok());
        let bad_bound = FailureCriteria {
            max_ultimate_bound_deg: 0.0,
            ..FailureCriteria::default()
        };
        let e = bad_bound.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("failure.max_ultimate_bound_deg must be positive"),
            "{e}"
        );
        let nan = FailureCriteria {
            max_ultimate_bound_deg: f64::NAN,
            ..FailureCriteria::default()
        };
        assert!(nan.validate().is_err());
        let bad_sat = FailureCriteria {
            max_saturation_percent: -1.0,
            ..FailureCriteria::default()
        };
        let e = bad_sat.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("failure.max_saturation_percent must be non-negative"),
            "{e}"
        );
        let zero = FailureCriteria {
            max_saturation_percent: 0.0,
            ..FailureCriteria::default()
        };
        assert!(zero.validate().is_ok());
        assert!(zero.classify(&completed([0.0; 3], 0.001)).failed());
        assert!(!zero.classify(&completed([0.0; 3], 0.0)).failed());
    }
}
