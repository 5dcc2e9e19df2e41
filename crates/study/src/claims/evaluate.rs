//! The claims of section 5 as a table: each [`ClaimSpec`] names its id, the
//! statement it checks, the runs it needs and its [`Criterion`]; one
//! function, [`evaluate_spec`], turns a spec into a [`Claim`] and handles
//! the two outcomes every claim shares once: a run that was not made (not
//! evaluated) and a run that diverged (the criterion's verdict for a
//! divergence, with its time and reason).

use super::*;
use crate::campaign::RunId;
use hexadob_sim::Entry;

/// A completed run as a criterion sees it.
#[derive(Debug, Clone, Copy)]
pub struct Completed<'a> {
    /// The run's facts (name, scenario as run).
    pub facts: &'a RunFacts,
    /// Its `metrics.json`.
    pub metrics: &'a Metrics,
    /// Δ̂ against w (None when nothing was recorded).
    pub vs_w: Option<&'a VsW>,
}

/// What a criterion found on completed runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// What this implementation measured.
    pub measured: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why it does not hold (empty when it holds).
    pub reason: String,
    /// The verdict on each axis (roll, pitch, yaw), for a claim the paper
    /// states of every axis or of some axis; None for one that has no axes.
    pub axes: Option<[Verdict; 3]>,
}

/// How the verdicts of the three axes make a claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisRule {
    /// The claim holds when it holds on every axis ("the errors are
    /// increased", "Δ̂ almost similar to w").
    Every,
    /// The claim holds when it holds on some axis ("unable to sufficiently
    /// track": one axis that fails is enough).
    Some,
}

impl AxisRule {
    /// The claim's verdict from its axes' verdicts.
    pub fn combine(self, ok: [bool; 3]) -> bool {
        match self {
            AxisRule::Every => ok.iter().all(|&x| x),
            AxisRule::Some => ok.iter().any(|&x| x),
        }
    }
}

impl Finding {
    /// `ok` decides: holds (no reason), or does not hold for `reason()`.
    fn judged(ok: bool, measured: String, reason: impl FnOnce() -> String) -> Self {
        Finding {
            measured,
            verdict: verdict(ok),
            reason: if ok { String::new() } else { reason() },
            axes: None,
        }
    }

    /// Per axis: `ok[i]` is the verdict on axis i, `rule` makes the claim's
    /// verdict from them, and `also` must hold as well (a condition that is
    /// not per axis, e.g. the rotors inside their limits).
    fn per_axis(
        ok: [bool; 3],
        rule: AxisRule,
        also: bool,
        measured: String,
        reason: impl FnOnce() -> String,
    ) -> Self {
        let mut f = Finding::judged(rule.combine(ok) && also, measured, reason);
        f.axes = Some(ok.map(verdict));
        f
    }
}

/// How a criterion judges completed runs.
type Judge = Box<dyn Fn(&[Completed<'_>]) -> Finding + Send + Sync>;

/// How a criterion states itself for the runs it reads (made or diverged).
type Describe = Box<dyn Fn(&[&RunFacts]) -> String + Send + Sync>;

/// A claim's criterion: its text, its verdict when a run it needs diverged,
/// and how it judges the runs when they all completed (in the order of
/// [`ClaimSpec::runs`]).
pub struct Criterion {
    /// The criterion, with its numbers, as the report states it when its
    /// runs are not at hand.
    pub text: String,
    /// The criterion as stated for the runs it reads, when that depends on
    /// them (e.g. the units of w follow the run's `disturbance.entry`).
    describe: Option<Describe>,
    /// The verdict when a run diverged: [`Verdict::DoesNotHold`], except
    /// for claims a divergence proves (a diverged Case 2 certainly does not
    /// track).
    pub if_diverged: Verdict,
    judge: Judge,
}

impl Criterion {
    fn new(
        text: String,
        judge: impl Fn(&[Completed<'_>]) -> Finding + Send + Sync + 'static,
    ) -> Self {
        Criterion {
            text,
            describe: None,
            if_diverged: Verdict::DoesNotHold,
            judge: Box::new(judge),
        }
    }

    /// The criterion stated for its runs by `describe`.
    fn described(
        mut self,
        describe: impl Fn(&[&RunFacts]) -> String + Send + Sync + 'static,
    ) -> Self {
        self.describe = Some(Box::new(describe));
        self
    }

    /// The criterion's text for `runs` (all the runs it reads).
    pub fn text_for(&self, runs: &[&RunFacts]) -> String {
        match &self.describe {
            Some(d) => d(runs),
            None => self.text.clone(),
        }
    }

    fn holding_if_diverged(mut self) -> Self {
        self.if_diverged = Verdict::Holds;
        self
    }
}

/// One row of the claims table.
pub struct ClaimSpec {
    /// Stable id, e.g. `paper.case3.hover.bound.phi`.
    pub id: String,
    /// What the paper says, and where.
    pub statement: String,
    /// The runs the criterion reads, in the order it reads them.
    pub runs: Vec<RunId>,
    /// How the verdict follows from them.
    pub criterion: Criterion,
}

/// Evaluates one claim on `runs` (looked up by name): not evaluated when a
/// run it needs was not made (the first missing one is named); the
/// criterion's divergence verdict when one diverged (the first in the
/// spec's order); else what the criterion finds.
pub fn evaluate_spec(spec: &ClaimSpec, runs: &[RunFacts]) -> Claim {
    let claim = |criterion: String, measured: String, verdict: Verdict, reason: String| Claim {
        id: spec.id.clone(),
        statement: spec.statement.clone(),
        criterion,
        measured,
        verdict,
        reason,
        axes: None,
    };
    let mut needed = Vec::with_capacity(spec.runs.len());
    for id in &spec.runs {
        let name = id.to_string();
        match runs.iter().find(|r| r.name == name) {
            Some(run) => needed.push(run),
            None => {
                return claim(
                    spec.criterion.text.clone(),
                    "—".into(),
                    Verdict::NotEvaluated,
                    format!("run {name} was not made"),
                )
            }
        }
    }
    let criterion = spec.criterion.text_for(&needed);
    let mut completed = Vec::with_capacity(needed.len());
    for run in needed {
        match run.metrics() {
            Ok((metrics, vs_w)) => completed.push(Completed {
                facts: run,
                metrics,
                vs_w,
            }),
            Err(why) => {
                let verdict = spec.criterion.if_diverged;
                let reason = if verdict == Verdict::Holds {
                    String::new()
                } else {
                    why.clone()
                };
                return claim(criterion, why, verdict, reason);
            }
        }
    }
    let f = (spec.criterion.judge)(&completed);
    Claim {
        axes: f.axes,
        ..claim(criterion, f.measured, f.verdict, f.reason)
    }
}

/// Evaluates every claim of `half` on `runs` (looked up by name), in the
/// order of section 5.
pub fn evaluate(half: Half, runs: &[RunFacts]) -> Vec<Claim> {
    specs(half)
        .iter()
        .map(|spec| evaluate_spec(spec, runs))
        .collect()
}

/// The run of `half`, `case`, `mission`.
fn run(half: Half, case: u8, mission: Mission) -> RunId {
    RunId::Preset {
        half,
        case,
        mission,
    }
}

/// The tracking criterion of `mission` on one run.
fn tracking(mission: Mission) -> Criterion {
    Criterion::new(tracking_criterion(mission), |r| {
        let fails = tracking_failures_by_axis(&r[0].facts.scenario, r[0].metrics);
        Finding::per_axis(
            fails.each_ref().map(Vec::is_empty),
            AxisRule::Every,
            true,
            bounds_and_rms(r[0].metrics),
            || fails.concat().join("; "),
        )
    })
}

/// The claims table of `half`, in the order of section 5.
pub fn specs(half: Half) -> Vec<ClaimSpec> {
    let h = half.id();
    let mut specs = Vec::new();

    // Case 1: excellent tracking (paper only: the tuned design has no Case 1).
    if half == Half::Paper {
        for mission in Mission::BOTH {
            specs.push(ClaimSpec {
                id: format!("{h}.case1.{}.tracking", mission.id()),
                statement: format!(
                    "5.1, Figs. {}: the optimal LQR achieves excellent attitude tracking ({} mission, nominal vehicle, no w)",
                    if mission == Mission::Hover { "5, 6" } else { "7, 8" },
                    mission.words()
                ),
                runs: vec![run(half, 1, mission)],
                criterion: tracking(mission),
            });
        }
    }

    // Case 2: unable to sufficiently track; errors increased (vs Case 1).
    for mission in Mission::BOTH {
        specs.push(ClaimSpec {
            id: format!("{h}.case2.{}.insufficient", mission.id()),
            statement: format!(
                "5.2, Fig. {}: under the total disturbance the optimal LQR is unable to sufficiently track the reference ({} mission)",
                if mission == Mission::Hover { "9" } else { "11" },
                mission.words()
            ),
            runs: vec![run(half, 2, mission)],
            criterion: Criterion::new(
                format!(
                    "the tracking criterion fails on some axis ({})",
                    tracking_criterion(mission)
                ),
                |r| {
                    let fails = tracking_failures_by_axis(&r[0].facts.scenario, r[0].metrics);
                    Finding::per_axis(
                        fails.each_ref().map(|f| !f.is_empty()),
                        AxisRule::Some,
                        true,
                        bounds_and_rms(r[0].metrics),
                        || "the LQR tracks within the criterion on every axis".into(),
                    )
                },
            )
            .holding_if_diverged(),
        });
    }
    if half == Half::Paper {
        for mission in Mission::BOTH {
            specs.push(ClaimSpec {
                id: format!("{h}.case2.{}.increased", mission.id()),
                statement: format!(
                    "5.2: \"the attitude tracking errors are increased\" compared with Case 1 ({} mission)",
                    mission.words()
                ),
                runs: vec![run(half, 1, mission), run(half, 2, mission)],
                criterion: Criterion::new(
                    format!(
                        "every axis (the paper states it of the attitude, not of one axis): rms error of Case 2 ≥ {} × that of Case 1",
                        num(INCREASE_FACTOR)
                    ),
                    |r| {
                        let (a1, a2) = (r[0].metrics.axes.as_array(), r[1].metrics.axes.as_array());
                        let ratios: [f64; 3] =
                            std::array::from_fn(|i| a2[i].rms_err_deg / a1[i].rms_err_deg);
                        let ok: [bool; 3] = std::array::from_fn(|i| {
                            a2[i].rms_err_deg >= INCREASE_FACTOR * a1[i].rms_err_deg
                        });
                        Finding::per_axis(
                            ok,
                            AxisRule::Every,
                            true,
                            format!("rms Case 2 / Case 1: {}", per_axis(ratios, "")),
                            || {
                                let short: Vec<String> = (0..3)
                                    .filter(|&i| !ok[i])
                                    .map(|i| format!("{} {}×", AXIS_WORDS[i], num(ratios[i])))
                                    .collect();
                                format!(
                                    "Case 2's rms error is below {}× Case 1's on {}",
                                    num(INCREASE_FACTOR),
                                    short.join(", ")
                                )
                            },
                        )
                    },
                ),
            });
        }
    }

    // Case 3: tracking, bounds, estimate.
    for mission in Mission::BOTH {
        let case3 = run(half, 3, mission);
        let (fig_track, fig_dist) = match mission {
            Mission::Hover => ("13, 14", "15"),
            Mission::Aggressive => ("16, 17", "18"),
        };
        specs.push(ClaimSpec {
            id: format!("{h}.case3.{}.tracking", mission.id()),
            statement: match mission {
                Mission::Hover => format!(
                    "5.3, Figs. {fig_track}: LQR + DOB achieves good steady-state tracking under the total disturbance (hovering mission)"
                ),
                Mission::Aggressive => format!(
                    "5.3, Figs. {fig_track}: LQR + DOB achieves excellent dynamical tracking under the total disturbance (aggressive mission)"
                ),
            },
            runs: vec![case3],
            criterion: tracking(mission),
        });

        for i in 0..3 {
            specs.push(ClaimSpec {
                id: format!("{h}.case3.{}.bound.{}", mission.id(), AXIS_IDS[i]),
                statement: format!(
                    "5.3: the {} tracking error is ultimately bounded in {}° ({} mission)",
                    AXIS_WORDS[i],
                    num(PAPER_BOUNDS_DEG[i]),
                    mission.words()
                ),
                runs: vec![case3],
                criterion: Criterion::new(
                    format!(
                        "ultimate bound (max abs error, t ≥ settle time) ≤ {}°",
                        num(PAPER_BOUNDS_DEG[i])
                    ),
                    move |r| {
                        let b = r[0].metrics.axes.as_array()[i].ultimate_bound_deg;
                        Finding::judged(b <= PAPER_BOUNDS_DEG[i], format!("{}°", num(b)), || {
                            format!("{} × the paper's bound", num(b / PAPER_BOUNDS_DEG[i]))
                        })
                    },
                ),
            });
        }

        // Δ̂ against w (the paper's comparison).
        specs.push(ClaimSpec {
            id: format!("{h}.case3.{}.dhat-w", mission.id()),
            statement: format!(
                "5.3, Fig. {fig_dist}: the estimated total disturbance Δ̂ is almost similar to the external disturbance w ({} mission)",
                mission.words()
            ),
            runs: vec![case3],
            criterion: Criterion::new(dhat_w_text(None), move |r| {
                let Some(v) = r[0].vs_w else {
                    return Finding {
                        measured: "—".into(),
                        verdict: Verdict::NotEvaluated,
                        reason: "nothing was recorded".into(),
                        axes: None,
                    };
                };
                let smoothed: [f64; 3] = std::array::from_fn(|i| v.rms_smoothed_diff[i] / v.rms_w[i]);
                let raw: [f64; 3] = std::array::from_fn(|i| v.rms_dhat_minus_w[i] / v.rms_w[i]);
                // Written so that a NaN fails.
                let ok: [bool; 3] = std::array::from_fn(|i| {
                    v.rms_smoothed_diff[i] <= ESTIMATE_TOLERANCE * v.rms_w[i]
                });
                Finding::per_axis(
                    ok,
                    AxisRule::Every,
                    true,
                    format!(
                        "{} s averages, rms(⟨Δ̂⟩ − ⟨w_u⟩)/rms(w_u): {}; raw samples, rms(Δ̂ − w_u)/rms(w_u) (informative, sensor noise included): {}",
                        num(SMOOTHING_S),
                        per_axis(smoothed.map(|x| 100.0 * x), " %"),
                        per_axis(raw.map(|x| 100.0 * x), " %")
                    ),
                    || {
                        format!(
                            "{}{}",
                            worst_axis_reason(smoothed, "averaged estimation error", "w_u"),
                            estimate_note(&r[0].facts.scenario, mission)
                        )
                    },
                )
            })
            .described(|runs| dhat_w_text(Some(&runs[0].scenario))),
        });

        // Δ̂ against the true Δ (the project's yardstick, PAPER-NOTES).
        specs.push(ClaimSpec {
            id: format!("{h}.case3.{}.dhat-delta", mission.id()),
            statement: format!(
                "5.3: the total disturbance is successfully estimated by the observer; yardstick: the true Δ of eq. 26 ({} mission)",
                mission.words()
            ),
            runs: vec![case3],
            criterion: Criterion::new(
                format!(
                    "every axis: rms(Δ̂ − Δ) ≤ {} % of rms(Δ) (dob_estimate_rms, delta_rms)",
                    num(100.0 * ESTIMATE_TOLERANCE)
                ),
                move |r| {
                    let a = r[0].metrics.axes.as_array();
                    let rel: [f64; 3] =
                        std::array::from_fn(|i| a[i].dob_estimate_rms / a[i].delta_rms);
                    let ok: [bool; 3] = std::array::from_fn(|i| {
                        a[i].dob_estimate_rms <= ESTIMATE_TOLERANCE * a[i].delta_rms
                    });
                    Finding::per_axis(
                        ok,
                        AxisRule::Every,
                        true,
                        format!(
                            "rms(Δ̂ − Δ)/rms(Δ): {}",
                            per_axis(rel.map(|x| 100.0 * x), " %")
                        ),
                        || {
                            format!(
                                "{}{}",
                                worst_axis_reason(rel, "rms estimation error", "Δ"),
                                estimate_note(&r[0].facts.scenario, mission)
                            )
                        },
                    )
                },
            ),
        });
    }

    // Case 3 against Case 2.
    for mission in Mission::BOTH {
        specs.push(ClaimSpec {
            id: format!("{h}.case3-vs-case2.{}", mission.id()),
            statement: format!(
                "5.3: the observer improves the steady-state and dynamic tracking over the LQR of Case 2 ({} mission)",
                mission.words()
            ),
            runs: vec![run(half, 2, mission), run(half, 3, mission)],
            criterion: Criterion::new(
                format!(
                    "every axis: Case 2's ultimate bound ≥ {f} × Case 3's and Case 2's rms error ≥ {f} × Case 3's",
                    f = num(IMPROVEMENT_FACTOR)
                ),
                |r| {
                    let (a2, a3) = (r[0].metrics.axes.as_array(), r[1].metrics.axes.as_array());
                    let bound_ratio: [f64; 3] = std::array::from_fn(|i| {
                        a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg
                    });
                    let rms_ratio: [f64; 3] =
                        std::array::from_fn(|i| a2[i].rms_err_deg / a3[i].rms_err_deg);
                    let mut fails = Vec::new();
                    let mut ok = [true; 3];
                    for i in 0..3 {
                        let bound_ok = a2[i].ultimate_bound_deg
                            >= IMPROVEMENT_FACTOR * a3[i].ultimate_bound_deg;
                        let rms_ok = a2[i].rms_err_deg >= IMPROVEMENT_FACTOR * a3[i].rms_err_deg;
                        ok[i] = bound_ok && rms_ok;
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
                    Finding::per_axis(
                        ok,
                        AxisRule::Every,
                        true,
                        format!(
                            "Case 2 / Case 3 bound: {}; rms: {}",
                            per_axis(bound_ratio, ""),
                            per_axis(rms_ratio, "")
                        ),
                        || {
                            format!(
                                "improvement below {}×: {}",
                                num(IMPROVEMENT_FACTOR),
                                fails.join(", ")
                            )
                        },
                    )
                },
            ),
        });
    }

    if half == Half::Tuned {
        // Tuned design: the observer pays off for real.
        for mission in Mission::BOTH {
            specs.push(ClaimSpec {
                id: format!("{h}.case3-pays-off.{}", mission.id()),
                statement: format!(
                    "tuned design (the project's bar for a design that would fly): the observer pays off for real ({} mission)",
                    mission.words()
                ),
                runs: vec![run(half, 2, mission), run(half, 3, mission)],
                criterion: Criterion::new(
                    format!(
                        "every axis: Case 2's ultimate bound ≥ {} × Case 3's, with Case 3's rotors inside their limits ≥ {} % of the steps",
                        num(PAYOFF_FACTOR),
                        num(100.0 * ROTORS_INSIDE_MIN)
                    ),
                    pays_off,
                ),
            });
        }

        // Tuned design: rotors inside their limits.
        for case in [2, 3] {
            for mission in Mission::BOTH {
                specs.push(ClaimSpec {
                    id: format!("{h}.rotors.case{case}.{}", mission.id()),
                    statement: format!(
                        "tuned design (not in the paper): the commanded rotor speeds stay inside their limits, Case {case} {} mission",
                        mission.words()
                    ),
                    runs: vec![run(half, case, mission)],
                    criterion: Criterion::new(
                        format!(
                            "1 − rotor_limit_fraction ≥ {} % of the controller steps",
                            num(100.0 * ROTORS_INSIDE_MIN)
                        ),
                        |r| {
                            let fraction = r[0].metrics.rotor_limit_fraction;
                            let inside = 1.0 - fraction;
                            Finding::judged(
                                inside >= ROTORS_INSIDE_MIN,
                                format!("inside {} % of the steps", num(100.0 * inside)),
                                || {
                                    format!(
                                        "rotors at their limits in {} % of the steps",
                                        num(100.0 * fraction)
                                    )
                                },
                            )
                        },
                    ),
                });
            }
        }
    }

    // Eq. 13 read literally.
    if half == Half::Paper {
        specs.push(ClaimSpec {
            id: format!("{h}.torque-entry.case3.hover"),
            statement: "eq. 13 read literally (J⁻¹w, w of eq. 48 a torque in N·m): Case 3 hover keeps the bounds of 5.3".to_owned(),
            runs: vec![RunId::TorqueEntry],
            criterion: Criterion::new(
                format!(
                    "the run completes and its ultimate bounds are ≤ {}°, {}°, {}°",
                    num(PAPER_BOUNDS_DEG[0]),
                    num(PAPER_BOUNDS_DEG[1]),
                    num(PAPER_BOUNDS_DEG[2])
                ),
                |r| {
                    let b = r[0].metrics.axes.as_array().map(|a| a.ultimate_bound_deg);
                    Finding::per_axis(
                        std::array::from_fn(|i| b[i] <= PAPER_BOUNDS_DEG[i]),
                        AxisRule::Every,
                        true,
                        format!("bound {}", per_axis(b, "°")),
                        || "bounds above the paper's with w as a torque".into(),
                    )
                },
            ),
        });
    }
    specs
}

/// The tuned design's payoff: Case 2's bound at least [`PAYOFF_FACTOR`] ×
/// Case 3's on every axis, with Case 3's rotors inside their limits.
fn pays_off(r: &[Completed<'_>]) -> Finding {
    let (a2, a3) = (r[0].metrics.axes.as_array(), r[1].metrics.axes.as_array());
    let ratio: [f64; 3] =
        std::array::from_fn(|i| a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg);
    let inside = 1.0 - r[1].metrics.rotor_limit_fraction;
    // Written so that a NaN fails.
    let axis_ok: [bool; 3] = std::array::from_fn(|i| ratio[i] >= PAYOFF_FACTOR);
    let short: Vec<usize> = (0..3).filter(|&i| !axis_ok[i]).collect();
    Finding::per_axis(
        axis_ok,
        AxisRule::Every,
        inside >= ROTORS_INSIDE_MIN,
        format!(
            "Case 2 / Case 3 bound: {}; Case 3 rotors inside {} % of the steps",
            per_axis(ratio, ""),
            num(100.0 * inside)
        ),
        || {
            // Why, from the scenario: eq. 33 passes the attitude noise σ to
            // the input with gain g²/V^N, and the residual of a disturbance
            // at ω is |1 − G(jω)|.
            let s = &r[1].facts.scenario;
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
                "below {}× on {}; the Remark 10 sweep stopped raising g where sensor noise or rotor saturation took over (crates/study/src/tuning.rs)",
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
        },
    )
}

/// The Δ̂-against-w criterion as stated for `scenario` (None: for any run):
/// w's units follow the run's `disturbance.entry`, and the moving average's
/// gain at the frequencies of its sine disturbances is given.
fn dhat_w_text(scenario: Option<&Scenario>) -> String {
    let units = match scenario.map(|s| s.disturbance.entry) {
        Some(Entry::Input) => "w enters at the input (`entry = \"input\"`), so w_u = w".to_owned(),
        Some(Entry::Torque) => {
            "w is a torque in N·m (`entry = \"torque\"`), so w_u = w/(J·V) with the true J and V"
                .to_owned()
        }
        None => "w_u = w for w at the input, w/(J·V) of the true vehicle for w a torque in N·m"
            .to_owned(),
    };
    let pass = scenario
        .and_then(|s| {
            s.disturbance
                .sine
                .iter()
                .flat_map(|sine| {
                    (0..3)
                        .filter(|&i| sine.amplitude[i] != 0.0)
                        .map(|i| sine.frequency_rad_s[i].abs())
                })
                .reduce(f64::max)
        })
        .map(|omega| {
            let noisy = scenario.is_some_and(|s| {
                let n = &s.sensors;
                n.attitude_noise_std_rad
                    .iter()
                    .chain(&n.gyro_noise_std_rad_s)
                    .any(|&x| x > 0.0)
            });
            format!(
                " (it passes w's sines, up to {} rad/s, with gain ≥ {}{})",
                num(omega),
                num(moving_average_gain(omega, SMOOTHING_S)),
                if noisy {
                    ", and averages out the sensor noise"
                } else {
                    ""
                }
            )
        })
        .unwrap_or_default();
    format!(
        "every axis: rms(⟨Δ̂⟩ − ⟨w_u⟩) ≤ {} % of rms(w_u), ⟨·⟩ the {} s moving average{pass}; {units} (from timeseries.csv)",
        num(100.0 * ESTIMATE_TOLERANCE),
        num(SMOOTHING_S)
    )
}

/// The gain of a moving average over `window_s` at `omega_rad_s`:
/// |sin(ωT/2)/(ωT/2)|.
pub fn moving_average_gain(omega_rad_s: f64, window_s: f64) -> f64 {
    let x = 0.5 * omega_rad_s * window_s;
    if x == 0.0 {
        1.0
    } else {
        (x.sin() / x).abs()
    }
}
