//! The claims of the paper's section 5, each with an explicit quantitative
//! criterion evaluated on the metrics of the runs, so that every verdict
//! follows from the numbers and none is typed in.
//!
//! Every criterion reads `metrics.json` of the runs it names (and, for the
//! comparison of Δ̂ with w, the `dhat_*` and `w_*` columns of
//! `timeseries.csv`, see [`VsW`]), plus the scenario as run
//! (`scenario.toml`: reference amplitudes and initial attitude). The
//! thresholds are the constants below; [`criteria_text`] states them for the
//! report.
//!
//! | claim (section 5) | id suffix | criterion |
//! |---|---|---|
//! | Case 1 "excellent attitude tracking"; Case 3 "good steady-state" / "excellent dynamical tracking" | `tracking` | [`tracking_failures`]: on every axis the ultimate bound is below [`TRACK_BOUND_DEG`]; aggressive: rms error below [`TRACK_RMS_FRACTION`] of the square-wave amplitude; hover with an initial error: ultimate bound below [`TRACK_HOVER_FRACTION`] of it |
//! | Case 2 "unable to sufficiently track" | `insufficient` | the tracking criterion fails on at least one axis |
//! | Case 2 "the attitude tracking errors are increased" (vs Case 1) | `increased` | on every axis Case 2's rms error is at least [`INCREASE_FACTOR`] × Case 1's |
//! | Case 3 "ultimately bounded in 2·10⁻⁴°, 5·10⁻⁵°, 2·10⁻⁶°" | `bound.<axis>` | ultimate bound ≤ the paper's bound [`PAPER_BOUNDS_DEG`] |
//! | Case 3 "Δ̂ almost similar to w" (Figs. 15, 18) | `dhat-w` | on every axis rms(⟨Δ̂⟩ − ⟨w⟩) ≤ [`ESTIMATE_TOLERANCE`] · rms(w), ⟨·⟩ a [`SMOOTHING_S`] moving average (w in the units of u, following the run's entry) |
//! | Case 3 "the total disturbance is successfully estimated" | `dhat-delta` | on every axis rms(Δ̂ − Δ) ≤ [`ESTIMATE_TOLERANCE`] · rms(Δ), Δ the true total disturbance of eq. 26 (`dob_estimate_rms`, `delta_rms`) |
//! | Case 3 "can improve the steady-state and dynamic tracking" over Case 2 | `case3-vs-case2` | on every axis Case 2's ultimate bound and rms error are each at least [`IMPROVEMENT_FACTOR`] × Case 3's |
//! | tuned design: rotors inside their limits | `rotors` | 1 − `rotor_limit_fraction` ≥ [`ROTORS_INSIDE_MIN`] |
//! | eq. 13 read literally (w a torque in N·m) keeps the Case 3 hover bounds | `torque-entry` | the run completes and every ultimate bound ≤ [`PAPER_BOUNDS_DEG`] |
//!
//! A claim the paper states of the attitude holds only if it holds on every
//! axis ([`AxisRule::Every`]; Case 2's "unable to track" needs one failing
//! axis, [`AxisRule::Some`]); its [`Claim::axes`] carry the three verdicts.
//!
//! The claims are a table ([`specs`]: one [`ClaimSpec`] per row, its id,
//! statement, runs and [`Criterion`]) evaluated by one function
//! ([`evaluate_spec`]). A run that was not made leaves a claim not
//! evaluated; a run that diverged fails every claim that needs it, with the
//! time and reason of the divergence as the reason (except Case 2's
//! "unable to track", which a divergence proves).

use crate::campaign::{Half, Mission};
pub use crate::vs_w::{VsW, SMOOTHING_S};
use hexadob_sim::scenario::ReferenceKind;
use hexadob_sim::{Metrics, Scenario};

/// "Excellent tracking": the ultimate bound on every axis is below this, deg.
pub const TRACK_BOUND_DEG: f64 = 0.1;
/// "Excellent tracking", aggressive mission: rms error below this share of
/// the axis' square-wave amplitude.
pub const TRACK_RMS_FRACTION: f64 = 0.01;
/// "Excellent tracking", hover with an initial error e₀ on an axis: ultimate
/// bound below this share of |e₀| (the error must really have converged).
pub const TRACK_HOVER_FRACTION: f64 = 0.01;
/// Case 2 "errors are increased": some axis' rms error is at least this
/// multiple of Case 1's.
pub const INCREASE_FACTOR: f64 = 1.1;
/// The ultimate bounds section 5.3 states for Case 3 (hover and
/// aggressive), roll, pitch, yaw, deg.
pub const PAPER_BOUNDS_DEG: [f64; 3] = [2e-4, 5e-5, 2e-6];
/// "Δ̂ almost similar to w" / "successfully estimated": the rms of the
/// estimation error at most this share of the rms of the yardstick.
pub const ESTIMATE_TOLERANCE: f64 = 0.2;
/// "Case 3 improves on Case 2": Case 2's ultimate bound and rms error are
/// each at least this multiple of Case 3's on every axis.
pub const IMPROVEMENT_FACTOR: f64 = 2.0;
/// Tuned design: the rotors stay inside their limits in at least this share
/// of the controller steps.
pub const ROTORS_INSIDE_MIN: f64 = 0.99;

/// Tuned design: how much smaller Case 3's ultimate bound must be than Case
/// 2's, on every axis, for the observer to "pay off for real" (the project's
/// requirement for a design that would fly, with the rotors inside their
/// limits at least [`ROTORS_INSIDE_MIN`] of the run).
pub const PAYOFF_FACTOR: f64 = 10.0;

/// Axis names, in the order φ, θ, ψ, as used in claim ids.
pub const AXIS_IDS: [&str; 3] = ["phi", "theta", "psi"];
/// Axis names for prose.
pub const AXIS_WORDS: [&str; 3] = ["roll", "pitch", "yaw"];

/// How a run ended, as far as the claims are concerned.
// A dozen of these per report: boxing the metrics would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The run completed.
    Completed {
        /// Its `metrics.json`.
        metrics: Metrics,
        /// Δ̂ against w (None when nothing was recorded).
        vs_w: Option<VsW>,
    },
    /// The run diverged (`SimError::Diverged`).
    Diverged {
        /// Simulated time, s.
        t_s: f64,
        /// The simulator's reason.
        reason: String,
    },
}

/// What the claims need to know about one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFacts {
    /// Run name (the preset name, or [`crate::TORQUE_RUN`]).
    pub name: String,
    /// The scenario as run.
    pub scenario: Scenario,
    /// How it ended.
    pub outcome: Outcome,
}

impl RunFacts {
    /// The metrics, or a reason naming the divergence.
    fn metrics(&self) -> Result<(&Metrics, Option<&VsW>), String> {
        match &self.outcome {
            Outcome::Completed { metrics, vs_w } => Ok((metrics, vs_w.as_ref())),
            Outcome::Diverged { t_s, reason } => Err(diverged_text(&self.name, *t_s, reason)),
        }
    }
}

/// "NAME diverged at t = T s: REASON", labelled ", as expected (WHY)" after the time for a
/// campaign run that is expected to diverge ([`crate::campaign::expected_divergence`]): the
/// one wording of a divergence in the report, `claims.json` and the terminal.
pub fn diverged_text(name: &str, t_s: f64, reason: &str) -> String {
    match crate::campaign::expected_divergence(name) {
        Some(why) => format!(
            "{name} diverged at t = {} s, as expected ({why}): {reason}",
            num(t_s)
        ),
        None => format!("{name} diverged at t = {} s: {reason}", num(t_s)),
    }
}

/// A claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The criterion is met.
    Holds,
    /// The criterion is not met.
    DoesNotHold,
    /// A run the criterion needs was not made.
    NotEvaluated,
}

impl Verdict {
    /// The words used in the claims table: `holds`, `does not hold`, `not evaluated`.
    pub fn words(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does not hold",
            Verdict::NotEvaluated => "not evaluated",
        }
    }
}

/// One row of a claims table.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable id, e.g. `paper.case3.hover.bound.phi` (module documentation).
    pub id: String,
    /// What the paper says, and where.
    pub statement: String,
    /// The criterion, with its numbers.
    pub criterion: String,
    /// What this implementation measured.
    pub measured: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why it does not hold (empty when it holds).
    pub reason: String,
    /// The verdict on each axis (roll, pitch, yaw) of a claim stated of
    /// every axis or of some axis (see [`AxisRule`]); None for a claim
    /// without axes, or one that was not evaluated or whose run diverged.
    pub axes: Option<[Verdict; 3]>,
}

/// `x` with four significant digits: fixed notation for 10⁻³ ≤ |x| < 10⁵,
/// scientific (`2.000e-4`) otherwise; `0` for zero. Every number of the
/// reports goes through this, so a number in the report equals the value in
/// `metrics.json` to within half a unit of its fourth significant digit.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let exponent = a.log10().floor() as i32;
        let decimals = (3 - exponent).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// The three axes' values as `roll 1.000°, pitch …` (`unit` appended to each).
fn per_axis(values: [f64; 3], unit: &str) -> String {
    (0..3)
        .map(|i| format!("{} {}{unit}", AXIS_WORDS[i], num(values[i])))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What fails the tracking criterion on run `facts`, one phrase per failing
/// condition (empty when the run tracks), or the divergence.
pub fn tracking_failures(facts: &RunFacts) -> Result<Vec<String>, String> {
    let (m, _) = facts.metrics()?;
    Ok(tracking_failures_of(&facts.scenario, m))
}

/// What fails the tracking criterion for metrics `m` of scenario `s`, one
/// phrase per failing condition (empty when the run tracks).
pub fn tracking_failures_of(s: &Scenario, m: &Metrics) -> Vec<String> {
    tracking_failures_by_axis(s, m).concat()
}

/// What fails the tracking criterion on each axis (roll, pitch, yaw) for
/// metrics `m` of scenario `s`: one phrase per failing condition, empty on
/// an axis that tracks.
pub fn tracking_failures_by_axis(s: &Scenario, m: &Metrics) -> [Vec<String>; 3] {
    let axes = m.axes.as_array();
    std::array::from_fn(|i| {
        let a = axes[i];
        let w = AXIS_WORDS[i];
        let mut fails = Vec::new();
        // Written so that a NaN fails.
        let bound_ok = a.ultimate_bound_deg < TRACK_BOUND_DEG;
        if !bound_ok {
            fails.push(format!(
                "{w} bound {}° ≥ {}°",
                num(a.ultimate_bound_deg),
                num(TRACK_BOUND_DEG)
            ));
        }
        match s.reference.kind {
            ReferenceKind::Square => {
                let amp = s.reference.amplitude_deg[i].abs();
                let limit = TRACK_RMS_FRACTION * amp;
                let rms_ok = a.rms_err_deg < limit;
                if amp > 0.0 && !rms_ok {
                    fails.push(format!(
                        "{w} rms {}° ≥ {} % of {}°",
                        num(a.rms_err_deg),
                        num(100.0 * TRACK_RMS_FRACTION),
                        num(amp)
                    ));
                }
            }
            ReferenceKind::Hover => {
                let e0 = (s.simulation.initial_attitude_deg[i] - s.reference.attitude_deg[i]).abs();
                let limit = TRACK_HOVER_FRACTION * e0;
                let converged = a.ultimate_bound_deg < limit;
                if e0 > 0.0 && !converged {
                    fails.push(format!(
                        "{w} bound {}° ≥ {} % of the initial error {}°",
                        num(a.ultimate_bound_deg),
                        num(100.0 * TRACK_HOVER_FRACTION),
                        num(e0)
                    ));
                }
            }
        }
        fails
    })
}

/// The tracking criterion in words, for `mission`.
fn tracking_criterion(mission: Mission) -> String {
    match mission {
        Mission::Hover => format!(
            "every axis: ultimate bound < {}°, and < {} % of the initial error where there is one",
            num(TRACK_BOUND_DEG),
            num(100.0 * TRACK_HOVER_FRACTION)
        ),
        Mission::Aggressive => format!(
            "every axis: ultimate bound < {}° and rms error < {} % of the square-wave amplitude",
            num(TRACK_BOUND_DEG),
            num(100.0 * TRACK_RMS_FRACTION)
        ),
    }
}

/// Bounds and rms errors of a run, for the measured column.
fn bounds_and_rms(m: &Metrics) -> String {
    let a = m.axes.as_array();
    format!(
        "bound {}; rms {}",
        per_axis(a.map(|x| x.ultimate_bound_deg), "°"),
        per_axis(a.map(|x| x.rms_err_deg), "°")
    )
}

fn verdict(ok: bool) -> Verdict {
    if ok {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    }
}

/// Why an estimate misses, in terms the scenario states: the aggressive
/// mission's reference acceleration, or observer bandwidths g below the
/// frequencies of the sine disturbances.
fn estimate_note(s: &Scenario, mission: Mission) -> String {
    if mission == Mission::Aggressive {
        return "; in the aggressive mission Δ also holds −(V^N)⁻¹·r̈ (eq. 15), which the observer estimates and which dwarfs w".into();
    }
    let g = s.controller.observer_bandwidth_rad_s;
    let slow: Vec<String> = s
        .disturbance
        .sine
        .iter()
        .flat_map(|sine| {
            (0..3)
                .filter(move |&i| sine.amplitude[i] != 0.0 && g[i] <= sine.frequency_rad_s[i])
                .map(move |i| {
                    format!(
                        "g_{} = {} rad/s ≤ the {} rad/s of w",
                        ["φ", "θ", "ψ"][i],
                        num(g[i]),
                        num(sine.frequency_rad_s[i])
                    )
                })
        })
        .collect();
    if slow.is_empty() {
        String::new()
    } else {
        format!(
            "; G(s) of eq. 29 lags w where {} (its gain there is at most 1/2 and its phase lag at least 90°)",
            slow.join(", ")
        )
    }
}

/// "worst axis yaw: rms estimation error 512 % of rms(w)".
fn worst_axis_reason(rel: [f64; 3], what: &str, yardstick: &str) -> String {
    let mut worst = 0;
    for i in 1..3 {
        if rel[i] > rel[worst] || rel[worst].is_nan() {
            worst = i;
        }
    }
    format!(
        "worst axis {}: {what} {} % of rms({yardstick})",
        AXIS_WORDS[worst],
        num(100.0 * rel[worst])
    )
}

/// The criteria as a list of sentences, for the report.
pub fn criteria_text() -> Vec<String> {
    vec![
        format!(
            "**Tracking** (\"excellent\" / \"good\" tracking, Cases 1 and 3): on every axis the ultimate bound is below {}°; in the aggressive mission the rms error over the run is also below {} % of the axis' square-wave amplitude; in hover, on an axis that starts with an error e₀, the ultimate bound is also below {} % of |e₀| (the error must have converged, not merely stayed small). An rms over the whole run is no measure of hover tracking from an initial error: it is set by the first second.",
            num(TRACK_BOUND_DEG),
            num(100.0 * TRACK_RMS_FRACTION),
            num(100.0 * TRACK_HOVER_FRACTION)
        ),
        "**Unable to sufficiently track** (Case 2): the tracking criterion fails on at least one axis.".to_owned(),
        format!(
            "**Errors increased** (Case 2 against Case 1, same mission): on at least one axis Case 2's rms error is at least {} × Case 1's.",
            num(INCREASE_FACTOR)
        ),
        format!(
            "**Ultimate bounds** (Case 3): the measured ultimate bound is at most the paper's {}°, {}°, {}° (roll, pitch, yaw), in both missions.",
            num(PAPER_BOUNDS_DEG[0]),
            num(PAPER_BOUNDS_DEG[1]),
            num(PAPER_BOUNDS_DEG[2])
        ),
        format!(
            "**Δ̂ almost similar to w** (Figs. 15, 18, the paper's comparison): on every axis rms(⟨Δ̂⟩ − ⟨w_u⟩) ≤ {tol} % of rms(w_u), over the recorded samples (`timeseries.csv`), ⟨·⟩ a trailing {t} s moving average and w_u = w·scale the disturbance in the units of u. The paper's figures compare the two curves at the time scale of w (periods of seconds); a {t} s average keeps that (its gain at ω is |sin(ωT/2)/(ωT/2)|; each claim's criterion gives it at the frequencies of its run's w) and removes what no reader would call a miss: with sensor noise, Δ (and so Δ̂) holds (V/V^N − 1)·u of the noise-driven input, which no w has, and on the raw samples that noise alone can dominate the ratio. The ratio on the raw samples is in the measured column, for information. Units: with w entering at the input the scale is 1: the plant sees 1.9·V^N·(u + w), so Δ = 0.9·u + 1.9·w + (nonlinear terms and −(V^N)⁻¹·r̈), and a loop that compensates Δ (u ≈ −Δ) has Δ ≈ w. For w a torque in N·m (`entry = \"torque\"`, the tuned runs) the scale is 1/(J·V) of the true vehicle (the input that produces that torque, divided alike); each claim's criterion names the entry of its run.",
            tol = num(100.0 * ESTIMATE_TOLERANCE),
            t = num(SMOOTHING_S)
        ),
        format!(
            "**Total disturbance successfully estimated** (the project's yardstick, PAPER-NOTES): on every axis rms(Δ̂ − Δ) ≤ {} % of rms(Δ), Δ the true total disturbance of eq. 26 (`dob_estimate_rms` / `delta_rms`).",
            num(100.0 * ESTIMATE_TOLERANCE)
        ),
        format!(
            "**Case 3 improves on Case 2** (same design and mission): on every axis Case 2's ultimate bound and Case 2's rms error are each at least {} × Case 3's (the error at least halves).",
            num(IMPROVEMENT_FACTOR)
        ),
        format!(
            "**Rotors inside their limits** (tuned design): the commanded rotor speeds are inside [ω_min, ω_max] in at least {} % of the controller steps (1 − `rotor_limit_fraction`).",
            num(100.0 * ROTORS_INSIDE_MIN)
        ),
        "**Eq. 13 read literally**: Case 3 hover with `entry = \"torque\"` (w in N·m) completes and meets the bounds above.".to_owned(),
        "A run that diverged fails every claim that needs it (a diverged Case 2 run does count as \"unable to track\").".to_owned(),
    ]
}

mod evaluate;
pub use evaluate::{
    evaluate, evaluate_spec, moving_average_gain, specs, AxisRule, ClaimSpec, Completed, Criterion,
    Finding,
};

#[cfg(test)]
mod verdict_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::TORQUE_RUN;
    use hexadob_sim::AxisMetrics;

    pub(super) fn facts(name: &str, bound: [f64; 3], rms: [f64; 3]) -> RunFacts {
        let mut metrics = Metrics::default();
        for (i, a) in [
            &mut metrics.axes.phi,
            &mut metrics.axes.theta,
            &mut metrics.axes.psi,
        ]
        .into_iter()
        .enumerate()
        {
            *a = AxisMetrics {
                ultimate_bound_deg: bound[i],
                rms_err_deg: rms[i],
                dob_estimate_rms: 1.0,
                delta_rms: 10.0,
                ..AxisMetrics::default()
            };
        }
        let mut scenario = Scenario::default();
        if name.contains("aggressive") {
            scenario.reference.kind = ReferenceKind::Square;
        }
        if name.contains("case1-hover") {
            scenario.simulation.initial_attitude_deg = [-1.0, 1.0, 0.0];
        }
        RunFacts {
            name: name.into(),
            scenario,
            outcome: Outcome::Completed {
                metrics,
                vs_w: Some(VsW {
                    scale: [1.0; 3],
                    rms_dhat_minus_w: [1.0, 1.0, 30.0],
                    rms_w: [10.0, 10.0, 100.0],
                    rms_smoothed_diff: [0.5, 0.5, 30.0],
                }),
            },
        }
    }

    fn claim<'a>(claims: &'a [Claim], id: &str) -> &'a Claim {
        claims.iter().find(|c| c.id == id).unwrap()
    }

    #[test]
    fn num_has_four_significant_digits() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.0), "1.000");
        assert_eq!(num(0.5), "0.5000");
        assert_eq!(num(0.00123456), "0.001235");
        assert_eq!(num(0.012345), "0.01235");
        assert_eq!(num(-12.3456), "-12.35");
        assert_eq!(num(12345.0), "12345");
        assert_eq!(num(2e-4), "2.000e-4");
        assert_eq!(num(3.0e6), "3.000e6");
        for x in [1.234567e-9, 0.00999999, 0.123456, 98765.4, 7.77e12] {
            let back: f64 = num(x).parse().unwrap();
            assert!((back - x).abs() <= 5e-4 * x.abs(), "{x} -> {}", num(x));
        }
    }

    #[test]
    fn tracking_criterion_by_mission() {
        // Aggressive: bound and rms relative to the amplitude (20, 20, 30 deg).
        let ok = facts("paper-case1-aggressive", [0.05; 3], [0.19, 0.19, 0.29]);
        assert!(tracking_failures(&ok).unwrap().is_empty());
        let bad = facts("paper-case1-aggressive", [0.05; 3], [0.21, 0.19, 0.29]);
        assert_eq!(tracking_failures(&bad).unwrap().len(), 1);
        // Hover from (-1, 1, 0) deg: the bound must fall below 0.01 deg on roll and pitch.
        let slow = facts("paper-case1-hover", [0.05, 0.005, 0.05], [0.0; 3]);
        let f = tracking_failures(&slow).unwrap();
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(f[0].starts_with("roll"), "{f:?}");
    }

    #[test]
    fn verdicts_follow_the_criteria() {
        let runs = vec![
            facts("paper-case1-hover", [1e-4; 3], [0.1; 3]),
            facts("paper-case1-aggressive", [1e-3; 3], [0.1; 3]),
            facts("paper-case2-hover", [0.4; 3], [0.2; 3]),
            facts("paper-case2-aggressive", [0.05; 3], [0.1; 3]),
            facts("paper-case3-hover", [1e-4, 1e-4, 1e-6], [0.01; 3]),
            facts("paper-case3-aggressive", [0.01; 3], [0.06; 3]),
        ];
        let c = evaluate(Half::Paper, &runs);
        assert_eq!(
            claim(&c, "paper.case1.hover.tracking").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case2.hover.insufficient").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case2.aggressive.insufficient").verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            claim(&c, "paper.case2.hover.increased").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case2.aggressive.increased").verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            claim(&c, "paper.case3.hover.bound.phi").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case3.hover.bound.theta").verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            claim(&c, "paper.case3.hover.bound.psi").verdict,
            Verdict::Holds
        );
        // Yaw: rms(dhat - w) = 30 % of rms(w).
        let dw = claim(&c, "paper.case3.hover.dhat-w");
        assert_eq!(dw.verdict, Verdict::DoesNotHold);
        assert!(dw.reason.contains("yaw"), "{}", dw.reason);
        assert_eq!(
            claim(&c, "paper.case3.hover.dhat-delta").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case3-vs-case2.hover").verdict,
            Verdict::Holds
        );
        assert_eq!(
            claim(&c, "paper.case3-vs-case2.aggressive").verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            claim(&c, "paper.torque-entry.case3.hover").verdict,
            Verdict::NotEvaluated
        );
        assert!(c.iter().all(|c| c.id.starts_with("paper.")));
        let ids: std::collections::HashSet<_> = c.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids.len(), c.len(), "ids are unique");
    }

    #[test]
    fn the_table_handles_missing_and_diverged_runs_once() {
        let diverged = |name: &str| {
            let mut run = facts(name, [0.0; 3], [0.0; 3]);
            run.outcome = Outcome::Diverged {
                t_s: 1.5,
                reason: "attitude beyond 90°".into(),
            };
            run
        };
        // Case 1 made, Case 2 missing: a two-run claim names the missing one.
        let c1 = facts("paper-case1-hover", [1e-3; 3], [1e-3; 3]);
        let claims = evaluate(Half::Paper, std::slice::from_ref(&c1));
        let inc = claim(&claims, "paper.case2.hover.increased");
        assert_eq!(inc.verdict, Verdict::NotEvaluated);
        assert_eq!(inc.reason, "run paper-case2-hover was not made");
        assert_eq!(inc.measured, "—");
        // Case 2 diverged: "insufficient" holds (a divergence proves it),
        // with the divergence as the measurement and no reason; "increased"
        // does not hold, for that reason.
        let claims = evaluate(Half::Paper, &[c1, diverged("paper-case2-hover")]);
        let ins = claim(&claims, "paper.case2.hover.insufficient");
        assert_eq!(ins.verdict, Verdict::Holds);
        assert!(
            ins.measured.contains("diverged at t = 1.500 s"),
            "{}",
            ins.measured
        );
        assert!(ins.reason.is_empty());
        let inc = claim(&claims, "paper.case2.hover.increased");
        assert_eq!(inc.verdict, Verdict::DoesNotHold);
        assert_eq!(inc.reason, inc.measured);
        assert!(
            inc.reason.starts_with("paper-case2-hover diverged"),
            "{}",
            inc.reason
        );
        // Every spec of the table becomes one claim, in order, with its id.
        for half in [Half::Paper, Half::Tuned] {
            let ids: Vec<String> = specs(half).into_iter().map(|s| s.id).collect();
            let claims: Vec<String> = evaluate(half, &[]).into_iter().map(|c| c.id).collect();
            assert_eq!(ids, claims);
            assert!(evaluate(half, &[])
                .iter()
                .all(|c| c.verdict == Verdict::NotEvaluated));
        }
    }

    #[test]
    fn an_estimate_without_recorded_samples_is_not_evaluated() {
        let mut run = facts("tuned-case3-hover", [1e-6; 3], [1e-6; 3]);
        if let Outcome::Completed { vs_w, .. } = &mut run.outcome {
            *vs_w = None;
        }
        let claims = evaluate(Half::Tuned, &[run]);
        let c = claim(&claims, "tuned.case3.hover.dhat-w");
        assert_eq!(c.verdict, Verdict::NotEvaluated);
        assert_eq!(c.reason, "nothing was recorded");
        assert_eq!(
            claim(&claims, "tuned.case3.hover.dhat-delta").verdict,
            Verdict::Holds
        );
    }

    #[test]
    fn a_diverged_run_fails_with_its_reason() {
        let mut torque = facts(TORQUE_RUN, [0.0; 3], [0.0; 3]);
        torque.outcome = Outcome::Diverged {
            t_s: 0.596,
            reason: "body rate reached 1e4 rad/s".into(),
        };
        let c = evaluate(Half::Paper, &[torque]);
        let t = claim(&c, "paper.torque-entry.case3.hover");
        assert_eq!(t.verdict, Verdict::DoesNotHold);
        assert!(
            t.reason
                .contains("diverged at t = 0.5960 s, as expected (eq. 13 read literally"),
            "{}",
            t.reason
        );
        assert_eq!(
            diverged_text("my-run", 0.5, "why"),
            "my-run diverged at t = 0.5000 s: why"
        );
    }

    #[test]
    fn tuned_claims_include_rotor_limits_and_no_case1() {
        let mut r = facts("tuned-case3-hover", [1e-4; 3], [0.01; 3]);
        if let Outcome::Completed { metrics, .. } = &mut r.outcome {
            metrics.rotor_limit_fraction = 0.02;
        }
        let c = evaluate(Half::Tuned, &[r]);
        assert!(c.iter().all(|c| !c.id.contains("case1")));
        assert_eq!(
            claim(&c, "tuned.rotors.case3.hover").verdict,
            Verdict::DoesNotHold
        );
        assert_eq!(
            claim(&c, "tuned.rotors.case2.hover").verdict,
            Verdict::NotEvaluated
        );
    }
}
