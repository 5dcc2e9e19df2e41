//! The failure boundary of a campaign (issue 13, `--find-limit`): the value of
//! a scalar x on one field ([`hexadob_sim::field_scale`]: a multiplier of a
//! float field, the whole value of an integer one) at which the campaign's
//! failure rate crosses a target P.
//!
//! ## The failure rate at x
//!
//! p̂(x) = f(x)/N over runs 0..N of the campaign, each drawn as
//! [`hexadob_sim::monte_carlo`] draws it from (S, k) alone, with x applied to
//! the drawn scenario, failed or not by `[failure]`. Every x uses the same
//! runs with the same seeds, dispersed values and noise (common random
//! numbers): p̂ is a deterministic step function of x, and the difference
//! between two x is the field's effect, not sampling noise. Each p̂ comes with
//! Wilson's 95 % interval ([`hexadob_sim::stats::wilson_interval`]).
//!
//! ## The search
//!
//! A point is *failing* when p̂(x) ≥ P, *safe* otherwise. Failures are taken
//! to rise with x (a larger disturbance, delay or motor lag); for a field
//! whose failures rise as it shrinks, give the bracket.
//!
//! 1. Bracket. With a bracket [a, b] given, its ends are evaluated and must
//!    lie on opposite sides of P (either way round). Without one the search
//!    starts at the nominal x₀ (multiplier 1, or the field's value) and
//!    steps away from it — up while safe, down while failing — doubling the
//!    multiplier (halving it going down), or adding 1, 2, 4 … to a whole
//!    value (down to 0), for at most [`MAX_BRACKET_STEPS`] steps. A value the
//!    scenario refuses ends the range there.
//! 2. Bisection. The midpoint of the bracket (for whole values, the rounded
//!    down midpoint) replaces the end on its side, until the bracket is no
//!    wider than `relative_tolerance` × its larger end (whole values: until
//!    its ends are neighbours), or [`LimitSettings::max_evaluations`] are
//!    spent.
//!
//! The outcome is data ([`LimitOutcome`]): the bracket with p̂ and its
//! interval at both ends; or, when no crossing was found, the range searched
//! and why it stopped. Every evaluation is listed, in order.

use crate::montecarlo::{scenario_sha256, CampaignError, MAX_RUNS};
use hexadob_sim::field_scale::{FieldScale, ScaleKind};
use hexadob_sim::monte_carlo::MonteCarlo;
use hexadob_sim::stats::{FailureCount, Interval};
use hexadob_sim::{Scenario, SimError, TimeSeries};
use rayon::prelude::*;
use std::time::Instant;

/// Most steps away from the nominal x while bracketing (a multiplier of 2²⁰).
pub const MAX_BRACKET_STEPS: u32 = 20;
/// The most evaluations a search may be given.
pub const MAX_EVALUATIONS: u32 = 200;
/// Runs evaluated together (bounds the memory of one evaluation).
const CHUNK_RUNS: usize = 1024;

/// What to search.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSettings {
    /// The field's path.
    pub field: String,
    /// P, the target failure probability, in (0, 1).
    pub target_failure: f64,
    /// N, runs per evaluation, 1 to [`MAX_RUNS`].
    pub runs: u64,
    /// S, the campaign seed.
    pub seed: u64,
    /// The range of x to search, its ends on opposite sides of P; `None`:
    /// bracket from the nominal x.
    pub bracket: Option<(f64, f64)>,
    /// The bisection stops when the bracket is no wider than this share of
    /// its larger end (multipliers only), default 10⁻³.
    pub relative_tolerance: f64,
    /// Most evaluations (bracketing and bisection together), 2 to
    /// [`MAX_EVALUATIONS`], default 60.
    pub max_evaluations: u32,
}

impl LimitSettings {
    /// Defaults for `field`, P, N and S: no bracket, tolerance 10⁻³, 60 evaluations.
    pub fn new(field: impl Into<String>, target_failure: f64, runs: u64, seed: u64) -> Self {
        Self {
            field: field.into(),
            target_failure,
            runs,
            seed,
            bracket: None,
            relative_tolerance: 1e-3,
            max_evaluations: 60,
        }
    }

    /// Checks P, N, the tolerance, the evaluation budget and the bracket's
    /// form (not its sides, which need runs).
    pub fn validate(&self) -> Result<(), LimitError> {
        let bad =
            |setting: &'static str, reason: String| LimitError::BadSetting { setting, reason };
        let p = self.target_failure;
        if !(p > 0.0 && p < 1.0) {
            return Err(bad(
                "target-failure",
                format!("must lie strictly between 0 and 1, got {p}"),
            ));
        }
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(bad(
                "runs",
                format!("{} is outside 1 to {MAX_RUNS}", self.runs),
            ));
        }
        let tol = self.relative_tolerance;
        if !(tol > 0.0 && tol < 1.0) {
            return Err(bad(
                "limit-tolerance",
                format!("must lie strictly between 0 and 1, got {tol}"),
            ));
        }
        if !(2..=MAX_EVALUATIONS).contains(&self.max_evaluations) {
            return Err(bad(
                "limit-evaluations",
                format!(
                    "must be 2 to {MAX_EVALUATIONS}, got {}",
                    self.max_evaluations
                ),
            ));
        }
        if let Some((a, b)) = self.bracket {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0 && a != b) {
                return Err(bad(
                    "limit-range",
                    format!("needs two different finite non-negative ends, got {a} and {b}"),
                ));
            }
        }
        Ok(())
    }

    /// [`LimitSettings::validate`], and the field can be swept on `scenario` (it exists,
    /// is a number, and the scenario's dispersions are valid): all that can be checked
    /// before any run.
    pub fn check_on(&self, scenario: &Scenario) -> Result<(), LimitError> {
        self.validate()?;
        FieldScale::new(scenario, &self.field)?;
        Ok(())
    }
}

/// Why `LOW:HIGH` is not a bracket ([`parse_bracket`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BracketTextError {
    /// Not of the form `LOW:HIGH`.
    #[error("expected LOW:HIGH (e.g. 0.5:4), not {0:?}")]
    Form(String),
    /// An end is not a number.
    #[error("the {end} end {text:?} is not a number")]
    NotANumber {
        /// `low` or `high`.
        end: &'static str,
        /// What was given.
        text: String,
    },
}

/// Parses `LOW:HIGH` (as `--limit-range` takes it), the search's
/// [`LimitSettings::bracket`]; its ends are checked by [`LimitSettings::validate`].
pub fn parse_bracket(text: &str) -> Result<(f64, f64), BracketTextError> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| BracketTextError::Form(text.to_owned()))?;
    let number = |s: &str, end: &'static str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| BracketTextError::NotANumber {
                end,
                text: s.to_owned(),
            })
    };
    Ok((number(a, "low")?, number(b, "high")?))
}

/// Why a search could not run.
#[derive(Debug, thiserror::Error)]
pub enum LimitError {
    /// A setting is out of range; `setting` is its name.
    #[error("{setting}: {reason}")]
    BadSetting {
        /// The setting (as the command's flag names it).
        setting: &'static str,
        /// Why.
        reason: String,
    },
    /// The field cannot be swept, or the scenario or its dispersions are invalid.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The given bracket's end is a value the scenario refuses.
    #[error("limit-range: the end {x} is refused")]
    BracketEndRefused {
        /// The end.
        x: f64,
        /// The scenario's reason.
        #[source]
        source: SimError,
    },
    /// Run `run_index`, with x applied, is a scenario the simulator refuses.
    #[error("run {run_index} at {kind} {x}: its scenario is refused")]
    RunRefused {
        /// k.
        run_index: u64,
        /// x.
        x: f64,
        /// `multiplier` or `value`.
        kind: &'static str,
        /// Why.
        #[source]
        source: SimError,
    },
    /// The campaign's hash could not be computed.
    #[error(transparent)]
    Campaign(#[from] CampaignError),
}

/// p̂ at one x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitPoint {
    /// x.
    pub x: f64,
    /// f, runs failed by `[failure]`.
    pub failures: u64,
    /// N.
    pub runs: u64,
    /// f/N.
    pub failure_probability: f64,
    /// Wilson's 95 % interval of it.
    pub wilson_95: Interval,
}

impl LimitPoint {
    fn new(x: f64, count: FailureCount) -> Self {
        Self {
            x,
            failures: count.failures,
            runs: count.runs,
            failure_probability: count.probability().unwrap_or(0.0),
            wilson_95: count.wilson_95().unwrap_or(Interval {
                low: 0.0,
                high: 1.0,
            }),
        }
    }
}

/// Why a search found no crossing.
#[derive(Debug, Clone, PartialEq)]
pub enum RangeEnd {
    /// It took [`MAX_BRACKET_STEPS`] steps, or spent its evaluations.
    StepsSpent,
    /// x reached 0 (going down).
    Zero,
    /// The next x is a value the scenario refuses (its message).
    Refused(String),
}

/// What a search found.
#[derive(Debug, Clone, PartialEq)]
pub enum LimitOutcome {
    /// p̂ crosses P between `safe` (p̂ < P) and `failing` (p̂ ≥ P).
    Bracketed {
        /// The safe end.
        safe: LimitPoint,
        /// The failing end.
        failing: LimitPoint,
        /// Whether the bracket reached the tolerance (false: evaluations spent).
        converged: bool,
    },
    /// p̂ < P at every x tried, up to `last`.
    NeverFails {
        /// The furthest point tried.
        last: LimitPoint,
        /// Why the search stopped there.
        end: RangeEnd,
    },
    /// p̂ ≥ P at every x tried, down to `last`.
    AlwaysFails {
        /// The furthest point tried.
        last: LimitPoint,
        /// Why the search stopped there.
        end: RangeEnd,
    },
}

/// A search's result.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSearch {
    /// What was searched.
    pub settings: LimitSettings,
    /// How x acts on the field.
    pub kind: ScaleKind,
    /// The field's nominal value(s).
    pub nominal: Vec<f64>,
    /// x of the nominal scenario.
    pub nominal_x: f64,
    /// What was found.
    pub outcome: LimitOutcome,
    /// Every evaluation, in order.
    pub evaluations: Vec<LimitPoint>,
    /// Runs simulated in all evaluations.
    pub total_runs: u64,
    /// SHA-256 of the scenario's canonical TOML.
    pub scenario_sha256: String,
    /// hexadob's version.
    pub version: &'static str,
    /// Elapsed time, s.
    pub wall_time_s: f64,
}

/// The campaign, the field and the runs' failures at any x.
struct Evaluator<'a> {
    mc: MonteCarlo,
    scale: FieldScale,
    series: &'a [TimeSeries],
    runs: u64,
    target: f64,
}

impl Evaluator<'_> {
    /// Whether the nominal scenario takes x (its refusal's message if not).
    fn check(&self, x: f64) -> Result<(), SimError> {
        self.scale.apply(self.mc.base(), x).map(|_| ())
    }

    /// p̂(x) over runs 0..N, in parallel; the count does not depend on order.
    fn evaluate(&self, x: f64) -> Result<LimitPoint, LimitError> {
        let mut count = FailureCount::default();
        let mut start = 0u64;
        while start < self.runs {
            let end = (start + CHUNK_RUNS as u64).min(self.runs);
            let failed: Vec<Result<bool, LimitError>> = (start..end)
                .into_par_iter()
                .map(|k| self.run_fails(k, x))
                .collect();
            for f in failed {
                count.add(f?);
            }
            start = end;
        }
        Ok(LimitPoint::new(x, count))
    }

    fn run_fails(&self, k: u64, x: f64) -> Result<bool, LimitError> {
        let refused = |source| LimitError::RunRefused {
            run_index: k,
            x,
            kind: self.scale.kind().name(),
            source,
        };
        let mut draw = self.mc.draw(k).map_err(refused)?;
        draw.scenario = self.scale.apply(&draw.scenario, x).map_err(refused)?;
        let row = self.mc.simulate_draw(draw, self.series).map_err(refused)?;
        Ok(row.verdict.failed())
    }

    fn fails(&self, p: &LimitPoint) -> bool {
        p.failure_probability >= self.target
    }
}

/// Searches the failure boundary of `scenario`'s campaign (its
/// `[[dispersion]]` and `[failure]`, `series` for its
/// `[[disturbance.series]]`) on `settings.field` (see the module doc), on
/// rayon's current pool. `on_point` sees each evaluation as it completes.
///
/// Errors: bad settings or field before any run; a bracket end the scenario
/// refuses; a run whose scenario is refused.
pub fn find_limit(
    scenario: &Scenario,
    series: &[TimeSeries],
    settings: &LimitSettings,
    mut on_point: impl FnMut(&LimitPoint),
) -> Result<LimitSearch, LimitError> {
    settings.validate()?;
    let scale = FieldScale::new(scenario, &settings.field)?;
    let mc = MonteCarlo::new(scenario, settings.seed)?;
    let scenario_sha256 = scenario_sha256(scenario)?;
    let start = Instant::now();
    let whole = scale.kind() == ScaleKind::WholeValue;
    if let Some((a, b)) = settings.bracket {
        for x in [a, b] {
            scale
                .apply(mc.base(), x)
                .map_err(|source| LimitError::BracketEndRefused { x, source })?;
        }
    }
    let ev = Evaluator {
        mc,
        scale,
        series,
        runs: settings.runs,
        target: settings.target_failure,
    };
    let mut evaluations: Vec<LimitPoint> = Vec::new();
    let mut evaluate = |x: f64, evaluations: &mut Vec<LimitPoint>| {
        let p = ev.evaluate(x)?;
        on_point(&p);
        evaluations.push(p);
        Ok::<LimitPoint, LimitError>(p)
    };
    let budget = settings.max_evaluations as usize;

    // 1. The bracket: (safe, failing), or the outcome without a crossing.
    let bracket = match settings.bracket {
        Some((a, b)) => {
            let pa = evaluate(a, &mut evaluations)?;
            let pb = evaluate(b, &mut evaluations)?;
            match (ev.fails(&pa), ev.fails(&pb)) {
                (false, true) => Ok((pa, pb)),
                (true, false) => Ok((pb, pa)),
                (false, false) => Err(LimitOutcome::NeverFails {
                    last: if a > b { pa } else { pb },
                    end: RangeEnd::StepsSpent,
                }),
                (true, true) => Err(LimitOutcome::AlwaysFails {
                    last: if a < b { pa } else { pb },
                    end: RangeEnd::StepsSpent,
                }),
            }
        }
        None => {
            let first = evaluate(ev.scale.nominal_x(), &mut evaluations)?;
            let going_up = !ev.fails(&first);
            let mut last = first;
            let mut found = None;
            let mut end = RangeEnd::StepsSpent;
            for step in 0..MAX_BRACKET_STEPS {
                if evaluations.len() >= budget {
                    break;
                }
                let x0 = last.x;
                let next = match (whole, going_up) {
                    (false, true) => x0 * 2.0,
                    (false, false) => x0 / 2.0,
                    (true, true) => x0 + f64::from(1u32 << step.min(30)),
                    (true, false) if x0 <= 0.0 => {
                        end = RangeEnd::Zero;
                        break;
                    }
                    (true, false) => (x0 - f64::from(1u32 << step.min(30))).max(0.0),
                };
                if let Err(e) = ev.check(next) {
                    end = RangeEnd::Refused(e.to_string());
                    break;
                }
                let p = evaluate(next, &mut evaluations)?;
                if ev.fails(&p) == going_up {
                    found = Some(if going_up { (last, p) } else { (p, last) });
                    break;
                }
                last = p;
            }
            match found {
                Some(pair) => Ok(pair),
                None if going_up => Err(LimitOutcome::NeverFails { last, end }),
                None => Err(LimitOutcome::AlwaysFails { last, end }),
            }
        }
    };

    // 2. Bisection.
    let outcome = match bracket {
        Err(outcome) => outcome,
        Ok((mut safe, mut failing)) => {
            let narrow = |s: &LimitPoint, f: &LimitPoint| {
                let width = (f.x - s.x).abs();
                if whole {
                    width <= 1.0
                } else {
                    width <= settings.relative_tolerance * s.x.abs().max(f.x.abs())
                }
            };
            while !narrow(&safe, &failing) && evaluations.len() < budget {
                let mid = if whole {
                    ((safe.x + failing.x) / 2.0).floor()
                } else {
                    0.5 * (safe.x + failing.x)
                };
                let p = evaluate(mid, &mut evaluations)?;
                if ev.fails(&p) {
                    failing = p;
                } else {
                    safe = p;
                }
            }
            LimitOutcome::Bracketed {
                converged: narrow(&safe, &failing),
                safe,
                failing,
            }
        }
    };
    let total_runs = evaluations.iter().map(|p| p.runs).sum();
    Ok(LimitSearch {
        kind: ev.scale.kind(),
        nominal: ev.scale.nominal().to_vec(),
        nominal_x: ev.scale.nominal_x(),
        settings: settings.clone(),
        outcome,
        evaluations,
        total_runs,
        scenario_sha256,
        version: env!("CARGO_PKG_VERSION"),
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_parse_and_bad_ones_say_why() {
        assert_eq!(parse_bracket("0.5:4"), Ok((0.5, 4.0)));
        assert_eq!(parse_bracket(" 1 : 2 "), Ok((1.0, 2.0)));
        for (text, says) in [
            ("2", "expected LOW:HIGH (e.g. 0.5:4), not \"2\""),
            ("a:2", "the low end \"a\" is not a number"),
            ("1:b", "the high end \"b\" is not a number"),
        ] {
            assert_eq!(parse_bracket(text).unwrap_err().to_string(), says, "{text}");
        }
    }

    #[test]
    fn bad_settings_name_their_flag() {
        let base = LimitSettings::new("disturbance.sine[0].amplitude", 0.05, 10, 0);
        assert!(base.validate().is_ok());
        let cases: [(LimitSettings, &str); 7] = [
            (
                LimitSettings {
                    target_failure: 0.0,
                    ..base.clone()
                },
                "target-failure",
            ),
            (
                LimitSettings {
                    target_failure: 1.0,
                    ..base.clone()
                },
                "target-failure",
            ),
            (
                LimitSettings {
                    target_failure: f64::NAN,
                    ..base.clone()
                },
                "target-failure",
            ),
            (
                LimitSettings {
                    runs: 0,
                    ..base.clone()
                },
                "runs",
            ),
            (
                LimitSettings {
                    relative_tolerance: 0.0,
                    ..base.clone()
                },
                "limit-tolerance",
            ),
            (
                LimitSettings {
                    max_evaluations: 1,
                    ..base.clone()
                },
                "limit-evaluations",
            ),
            (
                LimitSettings {
                    bracket: Some((1.0, 1.0)),
                    ..base.clone()
                },
                "limit-range",
            ),
        ];
        for (s, flag) in cases {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.starts_with(&format!("{flag}: ")), "{e}");
        }
    }
}
