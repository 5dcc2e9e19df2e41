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
//! | Case 2 "the attitude tracking errors are increased" (vs Case 1) | `increased` | on some axis Case 2's rms error is at least [`INCREASE_FACTOR`] × Case 1's |
//! | Case 3 "ultimately bounded in 2·10⁻⁴°, 5·10⁻⁵°, 2·10⁻⁶°" | `bound.<axis>` | ultimate bound ≤ the paper's bound [`PAPER_BOUNDS_DEG`] |
//! | Case 3 "Δ̂ almost similar to w" (Figs. 15, 18) | `dhat-w` | on every axis rms(Δ̂ − w) ≤ [`ESTIMATE_TOLERANCE`] · rms(w) |
//! | Case 3 "the total disturbance is successfully estimated" | `dhat-delta` | on every axis rms(Δ̂ − Δ) ≤ [`ESTIMATE_TOLERANCE`] · rms(Δ), Δ the true total disturbance of eq. 26 (`dob_estimate_rms`, `delta_rms`) |
//! | Case 3 "can improve the steady-state and dynamic tracking" over Case 2 | `case3-vs-case2` | on every axis Case 2's ultimate bound and rms error are each at least [`IMPROVEMENT_FACTOR`] × Case 3's |
//! | tuned design: rotors inside their limits | `rotors` | 1 − `rotor_limit_fraction` ≥ [`ROTORS_INSIDE_MIN`] |
//! | eq. 13 read literally (w a torque in N·m) keeps the Case 3 hover bounds | `torque-entry` | the run completes and every ultimate bound ≤ [`PAPER_BOUNDS_DEG`] |
//!
//! A run that diverged fails every claim that needs it, with the time and
//! reason of the divergence as the reason.

use hexadob_sim::scenario::ReferenceKind;
use hexadob_sim::{Metrics, Sample, Scenario};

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

/// Which design a run or claim belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Half {
    /// The paper's literal design: Table 1, Table 2.
    Paper,
    /// The tuned design beside it (Bryson weights, Remark 10 observer, rotors).
    Tuned,
}

impl Half {
    /// `paper` or `tuned`: the prefix of preset names and claim ids.
    pub fn id(self) -> &'static str {
        match self {
            Half::Paper => "paper",
            Half::Tuned => "tuned",
        }
    }
}

/// Hovering or aggressive mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mission {
    /// r = 0 (possibly from an initial attitude).
    Hover,
    /// Eq. 47 square waves.
    Aggressive,
}

impl Mission {
    /// Both missions, in the paper's order.
    pub const BOTH: [Mission; 2] = [Mission::Hover, Mission::Aggressive];

    /// `hover` or `aggressive`, as in preset names.
    pub fn id(self) -> &'static str {
        match self {
            Mission::Hover => "hover",
            Mission::Aggressive => "aggressive",
        }
    }

    /// For prose: "hovering" or "aggressive".
    pub fn words(self) -> &'static str {
        match self {
            Mission::Hover => "hovering",
            Mission::Aggressive => "aggressive",
        }
    }
}

/// The preset name of a case: `paper-case3-hover`, `tuned-case2-aggressive`.
pub fn preset_name(half: Half, case: u8, mission: Mission) -> String {
    format!("{}-case{case}-{}", half.id(), mission.id())
}

/// The name of the torque-entry run (paper-case3-hover with `entry = "torque"`).
pub const TORQUE_RUN: &str = "paper-case3-hover-torque-entry";

/// Δ̂ compared with the external disturbance w, from the recorded samples
/// (`timeseries.csv` columns `dhat_*` and `w_*`), per axis, in the units of u.
///
/// The paper's Figs. 15 and 18 compare Δ̂ with w itself. With w entering at
/// the input (the plant sees V·(u + w), V = s·V^N, s = 1.9) the true Δ of
/// eq. 26 is (s − 1)·u + s·w plus the nonlinear terms and −(V^N)⁻¹·r̈; a
/// loop that compensates Δ (u ≈ −Δ̂ ≈ −Δ) then has s·Δ ≈ s·w, i.e. Δ ≈ w:
/// the comparison is unscaled. With w a torque in N·m (`entry = "torque"`)
/// the same argument gives Δ ≈ w/(J·V) with the true J and V, so w is
/// compared in those units: `w_u = w·scale`, scale 1 for `input` and
/// 1/(J_true·V_true) per axis for `torque`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VsW {
    /// The factor that puts w in the units of u, per axis.
    pub scale: [f64; 3],
    /// √(mean (Δ̂ − w·scale)²) over the recorded samples.
    pub rms_dhat_minus_w: [f64; 3],
    /// √(mean (w·scale)²) over the recorded samples.
    pub rms_w: [f64; 3],
    /// As `rms_dhat_minus_w` after a trailing moving average over
    /// [`SMOOTHING_S`] of both signals: how far the low-frequency part of Δ̂
    /// is from w (informative; no verdict uses it).
    pub rms_smoothed_diff: [f64; 3],
}

/// Window of the moving average behind [`VsW::rms_smoothed_diff`], s.
pub const SMOOTHING_S: f64 = 0.2;

/// Trailing moving average over `n` samples (fewer at the start).
fn moving_average(v: &[f64], n: usize) -> Vec<f64> {
    let n = n.max(1);
    let mut out = Vec::with_capacity(v.len());
    let mut acc = 0.0;
    for (i, x) in v.iter().enumerate() {
        acc += x;
        if i >= n {
            acc -= v[i - n];
        }
        out.push(acc / (i + 1).min(n) as f64);
    }
    out
}

impl VsW {
    /// The comparison over `samples` with w scaled by `scale` (None when
    /// there are no samples).
    pub fn of(samples: &[Sample], scale: [f64; 3]) -> Option<VsW> {
        if samples.is_empty() {
            return None;
        }
        let n = samples.len() as f64;
        let rms = |value: &dyn Fn(&Sample) -> f64| {
            (samples.iter().map(|s| value(s).powi(2)).sum::<f64>() / n).sqrt()
        };
        let mut out = VsW {
            scale,
            rms_dhat_minus_w: std::array::from_fn(|i| rms(&|s| s.delta_hat[i] - s.w[i] * scale[i])),
            rms_w: std::array::from_fn(|i| rms(&|s| s.w[i] * scale[i])),
            rms_smoothed_diff: [0.0; 3],
        };
        let dt = match samples {
            [a, b, ..] => b.t_s - a.t_s,
            _ => SMOOTHING_S,
        };
        let window = if dt > 0.0 {
            (SMOOTHING_S / dt).round() as usize
        } else {
            1
        };
        for (i, out_i) in out.rms_smoothed_diff.iter_mut().enumerate() {
            let dhat: Vec<f64> = samples.iter().map(|s| s.delta_hat[i]).collect();
            let w: Vec<f64> = samples.iter().map(|s| s.w[i] * scale[i]).collect();
            let (dm, wm) = (moving_average(&dhat, window), moving_average(&w, window));
            *out_i = (dm
                .iter()
                .zip(&wm)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / n)
                .sqrt();
        }
        Some(out)
    }
}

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
    /// Run name (the preset name, or [`TORQUE_RUN`]).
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
            Outcome::Diverged { t_s, reason } => Err(format!(
                "{} diverged at t = {} s: {reason}",
                self.name,
                num(*t_s)
            )),
        }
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
    let s = &facts.scenario;
    let mut fails = Vec::new();
    for (i, a) in m.axes.as_array().into_iter().enumerate() {
        let w = AXIS_WORDS[i];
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
    }
    Ok(fails)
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

/// A claim whose run(s) are missing.
fn not_evaluated(id: String, statement: String, criterion: String, missing: &str) -> Claim {
    Claim {
        id,
        statement,
        criterion,
        measured: "—".into(),
        verdict: Verdict::NotEvaluated,
        reason: format!("run {missing} was not made"),
    }
}

/// A claim that failed because a run diverged.
fn diverged(id: String, statement: String, criterion: String, why: String) -> Claim {
    Claim {
        id,
        statement,
        criterion,
        measured: why.clone(),
        verdict: Verdict::DoesNotHold,
        reason: why,
    }
}

fn verdict(ok: bool) -> Verdict {
    if ok {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    }
}

/// Evaluates every claim of `half` on `runs` (looked up by name), in the
/// order of section 5.
pub fn evaluate(half: Half, runs: &[RunFacts]) -> Vec<Claim> {
    let find = |name: &str| runs.iter().find(|r| r.name == name);
    let h = half.id();
    let mut claims = Vec::new();

    // Case 1: excellent tracking (paper only: the tuned design has no Case 1).
    if half == Half::Paper {
        for mission in Mission::BOTH {
            let name = preset_name(half, 1, mission);
            let id = format!("{h}.case1.{}.tracking", mission.id());
            let statement = format!(
                "5.1, Figs. {}: the optimal LQR achieves excellent attitude tracking ({} mission, nominal vehicle, no w)",
                if mission == Mission::Hover { "5, 6" } else { "7, 8" },
                mission.words()
            );
            claims.push(tracking_claim(find(&name), &name, id, statement, mission));
        }
    }

    // Case 2: unable to sufficiently track; errors increased (vs Case 1).
    for mission in Mission::BOTH {
        let name = preset_name(half, 2, mission);
        let id = format!("{h}.case2.{}.insufficient", mission.id());
        let statement = format!(
            "5.2, Fig. {}: under the total disturbance the optimal LQR is unable to sufficiently track the reference ({} mission)",
            if mission == Mission::Hover { "9" } else { "11" },
            mission.words()
        );
        let criterion = format!(
            "the tracking criterion fails on some axis ({})",
            tracking_criterion(mission)
        );
        claims.push(match find(&name) {
            None => not_evaluated(id, statement, criterion, &name),
            Some(run) => match (tracking_failures(run), run.metrics()) {
                (Ok(fails), Ok((m, _))) => Claim {
                    id,
                    statement,
                    criterion,
                    measured: bounds_and_rms(m),
                    verdict: verdict(!fails.is_empty()),
                    reason: if fails.is_empty() {
                        "the LQR tracks within the criterion on every axis".into()
                    } else {
                        String::new()
                    },
                },
                (Err(why), _) | (_, Err(why)) => Claim {
                    // A diverged Case 2 certainly does not track.
                    id,
                    statement,
                    criterion,
                    measured: why,
                    verdict: Verdict::Holds,
                    reason: String::new(),
                },
            },
        });
    }
    if half == Half::Paper {
        for mission in Mission::BOTH {
            let (n1, n2) = (preset_name(half, 1, mission), preset_name(half, 2, mission));
            let id = format!("{h}.case2.{}.increased", mission.id());
            let statement = format!(
                "5.2: \"the attitude tracking errors are increased\" compared with Case 1 ({} mission)",
                mission.words()
            );
            let criterion = format!(
                "on some axis, rms error of Case 2 ≥ {} × that of Case 1",
                num(INCREASE_FACTOR)
            );
            claims.push(match (find(&n1), find(&n2)) {
                (None, _) => not_evaluated(id, statement, criterion, &n1),
                (_, None) => not_evaluated(id, statement, criterion, &n2),
                (Some(r1), Some(r2)) => match (r1.metrics(), r2.metrics()) {
                    (Ok((m1, _)), Ok((m2, _))) => {
                        let ratios: [f64; 3] = std::array::from_fn(|i| {
                            m2.axes.as_array()[i].rms_err_deg / m1.axes.as_array()[i].rms_err_deg
                        });
                        let ok = (0..3).any(|i| {
                            m2.axes.as_array()[i].rms_err_deg
                                >= INCREASE_FACTOR * m1.axes.as_array()[i].rms_err_deg
                        });
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!(
                                "rms Case 2 / Case 1: {}",
                                per_axis(ratios, "")
                            ),
                            verdict: verdict(ok),
                            reason: if ok {
                                String::new()
                            } else {
                                "Case 2's errors are about Case 1's: the literal design barely reacts within 30 s, with or without the disturbance".into()
                            },
                        }
                    }
                    (Err(why), _) | (_, Err(why)) => diverged(id, statement, criterion, why),
                },
            });
        }
    }

    // Case 3: tracking, bounds, estimate.
    for mission in Mission::BOTH {
        let name = preset_name(half, 3, mission);
        let run = find(&name);
        let (fig_track, fig_dist) = match mission {
            Mission::Hover => ("13, 14", "15"),
            Mission::Aggressive => ("16, 17", "18"),
        };
        let id = format!("{h}.case3.{}.tracking", mission.id());
        let statement = match mission {
            Mission::Hover => format!(
                "5.3, Figs. {fig_track}: LQR + DOB achieves good steady-state tracking under the total disturbance (hovering mission)"
            ),
            Mission::Aggressive => format!(
                "5.3, Figs. {fig_track}: LQR + DOB achieves excellent dynamical tracking under the total disturbance (aggressive mission)"
            ),
        };
        claims.push(tracking_claim(run, &name, id, statement, mission));

        for i in 0..3 {
            let id = format!("{h}.case3.{}.bound.{}", mission.id(), AXIS_IDS[i]);
            let statement = format!(
                "5.3: the {} tracking error is ultimately bounded in {}° ({} mission)",
                AXIS_WORDS[i],
                num(PAPER_BOUNDS_DEG[i]),
                mission.words()
            );
            let criterion = format!(
                "ultimate bound (max abs error, t ≥ settle time) ≤ {}°",
                num(PAPER_BOUNDS_DEG[i])
            );
            claims.push(match run {
                None => not_evaluated(id, statement, criterion, &name),
                Some(r) => match r.metrics() {
                    Err(why) => diverged(id, statement, criterion, why),
                    Ok((m, _)) => {
                        let b = m.axes.as_array()[i].ultimate_bound_deg;
                        let ok = b <= PAPER_BOUNDS_DEG[i];
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!("{}°", num(b)),
                            verdict: verdict(ok),
                            reason: if ok {
                                String::new()
                            } else {
                                format!("{} × the paper's bound", num(b / PAPER_BOUNDS_DEG[i]))
                            },
                        }
                    }
                },
            });
        }

        // Δ̂ against w (the paper's comparison).
        let id = format!("{h}.case3.{}.dhat-w", mission.id());
        let statement = format!(
            "5.3, Fig. {fig_dist}: the estimated total disturbance Δ̂ is almost similar to the external disturbance w ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: rms(Δ̂ − w·scale) ≤ {} % of rms(w·scale), scale 1 for w at the input (from timeseries.csv)",
            num(100.0 * ESTIMATE_TOLERANCE)
        );
        claims.push(match run {
            None => not_evaluated(id, statement, criterion, &name),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((_, None)) => Claim {
                    id,
                    statement,
                    criterion,
                    measured: "—".into(),
                    verdict: Verdict::NotEvaluated,
                    reason: "nothing was recorded".into(),
                },
                Ok((_, Some(v))) => {
                    let rel: [f64; 3] = std::array::from_fn(|i| v.rms_dhat_minus_w[i] / v.rms_w[i]);
                    let ok =
                        (0..3).all(|i| v.rms_dhat_minus_w[i] <= ESTIMATE_TOLERANCE * v.rms_w[i]);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "rms(Δ̂ − w)/rms(w): {}; low-frequency part ({} s moving average of both, informative): {}",
                            per_axis(rel.map(|x| 100.0 * x), " %"),
                            num(SMOOTHING_S),
                            per_axis(
                                std::array::from_fn(|i| 100.0 * v.rms_smoothed_diff[i] / v.rms_w[i]),
                                " %"
                            )
                        ),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            format!(
                                "{}{}",
                                worst_axis_reason(rel, "w"),
                                estimate_note(&r.scenario, mission)
                            )
                        },
                    }
                }
            },
        });

        // Δ̂ against the true Δ (the project's yardstick, PAPER-NOTES).
        let id = format!("{h}.case3.{}.dhat-delta", mission.id());
        let statement = format!(
            "5.3: the total disturbance is successfully estimated by the observer; yardstick: the true Δ of eq. 26 ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: rms(Δ̂ − Δ) ≤ {} % of rms(Δ) (dob_estimate_rms, delta_rms)",
            num(100.0 * ESTIMATE_TOLERANCE)
        );
        claims.push(match run {
            None => not_evaluated(id, statement, criterion, &name),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((m, _)) => {
                    let a = m.axes.as_array();
                    let rel: [f64; 3] =
                        std::array::from_fn(|i| a[i].dob_estimate_rms / a[i].delta_rms);
                    let ok = a
                        .iter()
                        .all(|x| x.dob_estimate_rms <= ESTIMATE_TOLERANCE * x.delta_rms);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "rms(Δ̂ − Δ)/rms(Δ): {}",
                            per_axis(rel.map(|x| 100.0 * x), " %")
                        ),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            format!(
                                "{}{}",
                                worst_axis_reason(rel, "Δ"),
                                estimate_note(&r.scenario, mission)
                            )
                        },
                    }
                }
            },
        });
    }

    // Case 3 against Case 2.
    for mission in Mission::BOTH {
        let (n2, n3) = (preset_name(half, 2, mission), preset_name(half, 3, mission));
        let id = format!("{h}.case3-vs-case2.{}", mission.id());
        let statement = format!(
            "5.3: the observer improves the steady-state and dynamic tracking over the LQR of Case 2 ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: Case 2's ultimate bound ≥ {f} × Case 3's and Case 2's rms error ≥ {f} × Case 3's",
            f = num(IMPROVEMENT_FACTOR)
        );
        claims.push(match (find(&n2), find(&n3)) {
            (None, _) => not_evaluated(id, statement, criterion, &n2),
            (_, None) => not_evaluated(id, statement, criterion, &n3),
            (Some(r2), Some(r3)) => match (r2.metrics(), r3.metrics()) {
                (Ok((m2, _)), Ok((m3, _))) => {
                    let (a2, a3) = (m2.axes.as_array(), m3.axes.as_array());
                    let bound_ratio: [f64; 3] = std::array::from_fn(|i| {
                        a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg
                    });
                    let rms_ratio: [f64; 3] =
                        std::array::from_fn(|i| a2[i].rms_err_deg / a3[i].rms_err_deg);
                    let mut fails = Vec::new();
                    for i in 0..3 {
                        let bound_ok = a2[i].ultimate_bound_deg
                            >= IMPROVEMENT_FACTOR * a3[i].ultimate_bound_deg;
                        let rms_ok = a2[i].rms_err_deg >= IMPROVEMENT_FACTOR * a3[i].rms_err_deg;
                        if !bound_ok {
                            fails.push(format!(
                                "{} bound ratio {}",
                                AXIS_WORDS[i],
                                num(bound_ratio[i])
                            ));
                        }
                        if !rms_ok {
                            fails.push(format!(
                                "{} rms ratio {}",
                                AXIS_WORDS[i],
                                num(rms_ratio[i])
                            ));
                        }
                    }
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "Case 2 / Case 3 bound: {}; rms: {}",
                            per_axis(bound_ratio, ""),
                            per_axis(rms_ratio, "")
                        ),
                        verdict: verdict(fails.is_empty()),
                        reason: if fails.is_empty() {
                            String::new()
                        } else {
                            format!(
                                "improvement below {}×: {}",
                                num(IMPROVEMENT_FACTOR),
                                fails.join(", ")
                            )
                        },
                    }
                }
                (Err(why), _) => diverged(id, statement, criterion, why),
                (_, Err(why)) => diverged(id, statement, criterion, why),
            },
        });
    }

    // Tuned design: the observer pays off for real.
    if half == Half::Tuned {
        for mission in Mission::BOTH {
            let (n2, n3) = (preset_name(half, 2, mission), preset_name(half, 3, mission));
            let id = format!("{h}.case3-pays-off.{}", mission.id());
            let statement = format!(
                "tuned design (the project's bar for a design that would fly): the observer pays off for real ({} mission)",
                mission.words()
            );
            let criterion = format!(
                "every axis: Case 2's ultimate bound ≥ {} × Case 3's, with Case 3's rotors inside their limits ≥ {} % of the steps",
                num(PAYOFF_FACTOR),
                num(100.0 * ROTORS_INSIDE_MIN)
            );
            claims.push(match (find(&n2), find(&n3)) {
                (None, _) => not_evaluated(id, statement, criterion, &n2),
                (_, None) => not_evaluated(id, statement, criterion, &n3),
                (Some(r2), Some(r3)) => match (r2.metrics(), r3.metrics()) {
                    (Ok((m2, _)), Ok((m3, _))) => {
                        let (a2, a3) = (m2.axes.as_array(), m3.axes.as_array());
                        let ratio: [f64; 3] = std::array::from_fn(|i| {
                            a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg
                        });
                        let inside = 1.0 - m3.rotor_limit_fraction;
                        let short: Vec<usize> =
                            (0..3).filter(|&i| ratio[i] < PAYOFF_FACTOR || ratio[i].is_nan()).collect();
                        let ok = short.is_empty() && inside >= ROTORS_INSIDE_MIN;
                        let reason = if ok {
                            String::new()
                        } else {
                            // Why, from the scenario: eq. 33 passes the attitude
                            // noise σ to the input with gain g²/V^N, and the
                            // residual of a disturbance at ω is |1 − G(jω)|.
                            let s = &r3.scenario;
                            let v = s.vehicle.v_diag();
                            let g = s.controller.observer_bandwidth_rad_s;
                            let sigma = s.sensors.attitude_noise_std_rad;
                            let parts: Vec<String> = short
                                .iter()
                                .map(|&i| {
                                    format!(
                                        "{} {}× (g = {} rad/s: attitude noise {} rad reaches u as g²σ/V^N = {} rad²/s² rms)",
                                        AXIS_WORDS[i],
                                        num(ratio[i]),
                                        num(g[i]),
                                        num(sigma[i]),
                                        num(g[i] * g[i] * sigma[i] / v[i])
                                    )
                                })
                                .collect();
                            let mut why = format!(
                                "below {}× on {}; the Remark 10 sweep stopped raising g where sensor noise or rotor saturation took over (crates/sim/src/tuning.rs)",
                                num(PAYOFF_FACTOR),
                                parts.join("; ")
                            );
                            if inside < ROTORS_INSIDE_MIN {
                                why.push_str(&format!(
                                    "; rotors inside their limits only {} % of the steps",
                                    num(100.0 * inside)
                                ));
                            }
                            why
                        };
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!(
                                "Case 2 / Case 3 bound: {}; Case 3 rotors inside {} % of the steps",
                                per_axis(ratio, ""),
                                num(100.0 * inside)
                            ),
                            verdict: verdict(ok),
                            reason,
                        }
                    }
                    (Err(why), _) => diverged(id, statement, criterion, why),
                    (_, Err(why)) => diverged(id, statement, criterion, why),
                },
            });
        }
    }

    // Tuned design: rotors inside their limits.
    if half == Half::Tuned {
        for case in [2, 3] {
            for mission in Mission::BOTH {
                let name = preset_name(half, case, mission);
                let id = format!("{h}.rotors.case{case}.{}", mission.id());
                let statement = format!(
                    "tuned design (not in the paper): the commanded rotor speeds stay inside their limits, Case {case} {} mission",
                    mission.words()
                );
                let criterion = format!(
                    "1 − rotor_limit_fraction ≥ {} % of the controller steps",
                    num(100.0 * ROTORS_INSIDE_MIN)
                );
                claims.push(match find(&name) {
                    None => not_evaluated(id, statement, criterion, &name),
                    Some(r) => match r.metrics() {
                        Err(why) => diverged(id, statement, criterion, why),
                        Ok((m, _)) => {
                            let inside = 1.0 - m.rotor_limit_fraction;
                            let ok = inside >= ROTORS_INSIDE_MIN;
                            Claim {
                                id,
                                statement,
                                criterion,
                                measured: format!("inside {} % of the steps", num(100.0 * inside)),
                                verdict: verdict(ok),
                                reason: if ok {
                                    String::new()
                                } else {
                                    format!(
                                        "rotors at their limits in {} % of the steps",
                                        num(100.0 * m.rotor_limit_fraction)
                                    )
                                },
                            }
                        }
                    },
                });
            }
        }
    }

    // Eq. 13 read literally.
    if half == Half::Paper {
        let id = format!("{h}.torque-entry.case3.hover");
        let statement = "eq. 13 read literally (J⁻¹w, w of eq. 48 a torque in N·m): Case 3 hover keeps the bounds of 5.3".to_owned();
        let criterion = format!(
            "the run completes and its ultimate bounds are ≤ {}°, {}°, {}°",
            num(PAPER_BOUNDS_DEG[0]),
            num(PAPER_BOUNDS_DEG[1]),
            num(PAPER_BOUNDS_DEG[2])
        );
        claims.push(match find(TORQUE_RUN) {
            None => not_evaluated(id, statement, criterion, TORQUE_RUN),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((m, _)) => {
                    let b = m.axes.as_array().map(|a| a.ultimate_bound_deg);
                    let ok = (0..3).all(|i| b[i] <= PAPER_BOUNDS_DEG[i]);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!("bound {}", per_axis(b, "°")),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            "bounds above the paper's with w as a torque".into()
                        },
                    }
                }
            },
        });
    }
    claims
}

/// A tracking claim on `run`: holds when the tracking criterion holds.
fn tracking_claim(
    run: Option<&RunFacts>,
    name: &str,
    id: String,
    statement: String,
    mission: Mission,
) -> Claim {
    let criterion = tracking_criterion(mission);
    let Some(run) = run else {
        return not_evaluated(id, statement, criterion, name);
    };
    match (tracking_failures(run), run.metrics()) {
        (Ok(fails), Ok((m, _))) => {
            let tracks = fails.is_empty();
            Claim {
                id,
                statement,
                criterion,
                measured: bounds_and_rms(m),
                verdict: verdict(tracks),
                reason: if tracks {
                    String::new()
                } else {
                    fails.join("; ")
                },
            }
        }
        (Err(why), _) | (_, Err(why)) => diverged(id, statement, criterion, why),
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

/// "worst: yaw at 512 % of rms(w)".
fn worst_axis_reason(rel: [f64; 3], yardstick: &str) -> String {
    let mut worst = 0;
    for i in 1..3 {
        if rel[i] > rel[worst] || rel[worst].is_nan() {
            worst = i;
        }
    }
    format!(
        "worst axis {}: rms estimation error {} % of rms({yardstick})",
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
            "**Δ̂ almost similar to w** (Figs. 15, 18, the paper's comparison): on every axis rms(Δ̂ − w_u) ≤ {} % of rms(w_u), over the recorded samples (`timeseries.csv`), w_u = w·scale the disturbance in the units of u. With w entering at the input the scale is 1: the plant sees 1.9·V^N·(u + w), so Δ = 0.9·u + 1.9·w + (nonlinear terms and −(V^N)⁻¹·r̈), and a loop that compensates Δ (u ≈ −Δ) has Δ ≈ w. For w a torque in N·m the scale is 1/(J·V) of the true vehicle (the input that produces that torque, divided alike). The measured column adds, for information only, the same ratio after a {} s moving average of both signals: with sensor noise, Δ (and so Δ̂) holds (V/V^N − 1)·u of the noise-driven input, which no w has.",
            num(100.0 * ESTIMATE_TOLERANCE),
            num(SMOOTHING_S)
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

#[cfg(test)]
mod verdict_tests;

#[cfg(test)]
mod tests {
    use super::*;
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
                    rms_smoothed_diff: [0.5; 3],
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
    fn vs_w_compares_dhat_with_scaled_w_raw_and_smoothed() {
        // Δ̂ = 2·w plus an alternating ±1 (noise a moving average removes).
        let samples: Vec<Sample> = (0..1000)
            .map(|k| {
                let t = f64::from(k) * 1e-3;
                let w = (2.0 * t).sin();
                let noise = if k % 2 == 0 { 1.0 } else { -1.0 };
                Sample {
                    t_s: t,
                    eta_deg: [0.0; 3],
                    ref_deg: [0.0; 3],
                    err_deg: [0.0; 3],
                    u: [0.0; 3],
                    delta_hat: [2.0 * w + noise, 2.0 * w, 0.0],
                    delta: [0.0; 3],
                    w: [w; 3],
                    rotor_speed_rad_s: [0.0; 6],
                }
            })
            .collect();
        let v = VsW::of(&samples, [2.0, 2.0, 1.0]).unwrap();
        assert!(v.rms_dhat_minus_w[1] < 1e-12);
        assert!((v.rms_dhat_minus_w[0] - 1.0).abs() < 1e-12);
        assert!(v.rms_smoothed_diff[0] < 0.05, "{:?}", v.rms_smoothed_diff);
        assert!((v.rms_dhat_minus_w[2] - v.rms_w[2]).abs() < 1e-12);
        assert!(VsW::of(&[], [1.0; 3]).is_none());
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
            t.reason.contains("diverged at t = 0.5960 s"),
            "{}",
            t.reason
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
