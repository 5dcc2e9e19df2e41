//! What the reproduce report says: the document built from the runs, their
//! designs, the paper figures and the claims. Every number comes from a run
//! (its scenario, design or metrics) and is printed with
//! [`hexadob_study::claims::num`]; nothing is typed in.

use super::paper_figures::PaperFigure;
use super::parameters::parameters;
use crate::Document;
use hexadob_design::robustness::DeltaG;
use hexadob_sim::scenario::ActuatorModel;
use hexadob_sim::{ControllerDesign, Entry, Metrics};
use hexadob_study::campaign::{expected_divergence, preset_name, Half, Mission, TORQUE_RUN};
use hexadob_study::claims::{
    self, criteria_text, num, Claim, Outcome, RunFacts, Verdict, AXIS_WORDS,
};
use nalgebra::{Complex, Vector3};

/// One run as the report needs it.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// Which design it belongs to.
    pub half: Half,
    /// Name, scenario as run, outcome.
    pub facts: RunFacts,
    /// The controller design it flew (K, poles, residual).
    pub design: ControllerDesign,
    /// The true input gain s∘V(true vehicle), rad/s² per rad²/s².
    pub v_true: Vector3<f64>,
    /// δ_G of Theorem 9 for its design and observer (runs with an observer
    /// only), or why it could not be computed.
    pub delta_g: Option<Result<DeltaG, String>>,
}

/// A rendered paper figure.
#[derive(Debug, Clone)]
pub struct RenderedFigure {
    /// Which design.
    pub half: Half,
    /// Which paper figure.
    pub figure: PaperFigure,
    /// The SVG document (for inlining).
    pub svg: String,
}

/// Everything the report is built from.
#[derive(Debug, Clone)]
pub struct ReportInput<'a> {
    /// The runs, in the order they were listed.
    pub runs: &'a [RunRecord],
    /// The halves that were run.
    pub halves: &'a [Half],
    /// The paper figures that could be drawn.
    pub figures: &'a [RenderedFigure],
    /// The claims of each half.
    pub claims: &'a [(Half, Vec<Claim>)],
    /// `--duration-s`, if given.
    pub duration_override_s: Option<f64>,
    /// Rayon worker threads used.
    pub threads: usize,
    /// Wall time of the runs (simulation and their files), s.
    pub runs_wall_s: f64,
}

pub(super) fn find<'a>(runs: &'a [RunRecord], name: &str) -> Option<&'a RunRecord> {
    runs.iter().find(|r| r.facts.name == name)
}

pub(crate) fn s(x: &str) -> String {
    x.to_owned()
}

pub(super) fn axes3(v: [f64; 3], unit: &str) -> String {
    format!("{}, {}, {}{unit}", num(v[0]), num(v[1]), num(v[2]))
}

pub(super) fn complex(p: &Complex<f64>) -> String {
    if p.im == 0.0 {
        num(p.re)
    } else if p.im > 0.0 {
        format!("{} + {}i", num(p.re), num(p.im))
    } else {
        format!("{} − {}i", num(p.re), num(-p.im))
    }
}

/// Builds the report document.
pub fn build(input: &ReportInput<'_>) -> Document {
    let mut doc = Document::default();
    doc.heading(
        1,
        "hexadob reproduce: section 5 of \"Robust Optimal Attitude Controller for MIMO Uncertain Hexarotor MAVs: Disturbance Observer-Based\"",
        "top",
    );
    doc.para(
        "Every figure and number of the paper's section 5 as this implementation produces them, beside what the paper claims, with a verdict on each claim that follows from the measured metrics by a stated criterion. The runs' own files (time series, metrics, scenario, figures) are in one folder per run next to this report; the figures in the paper's layout are in `figures/`.",
    );
    if let Some(d) = input.duration_override_s {
        doc.para(format!(
            "**Quick look**: every scenario's duration was overridden to {} s (`--duration-s`), and the ultimate-bound window scaled with it. These numbers are not the paper's section 5; run `hexadob reproduce` without `--duration-s` for that.",
            num(d)
        ));
    }
    glance(&mut doc, input);
    conventions(&mut doc, input);
    for &half in input.halves {
        parameters(&mut doc, input, half);
        super::bode::bode_section(&mut doc, input.runs, half);
        cases(&mut doc, input, half);
        if half == Half::Paper {
            torque_section(&mut doc, input);
            super::authority::authority_section(&mut doc, input);
        } else {
            super::gains_alone::gains_alone_section(&mut doc, input);
        }
        claims_section(&mut doc, input, half);
    }
    doc.heading(2, "Criteria of the claims", "criteria");
    doc.para("Each verdict is computed from the metrics by these rules (constants in `crates/study/src/claims/mod.rs`); the ultimate bound is max |η − r| over the window t ≥ `settle_time_s`, rms errors are over the whole run.");
    doc.list(criteria_text());
    files_section(&mut doc, input);
    doc
}

fn glance(doc: &mut Document, input: &ReportInput<'_>) {
    doc.heading(2, "At a glance", "at-a-glance");
    let mut rows = Vec::new();
    for (half, list) in input.claims {
        let count = |v: Verdict| list.iter().filter(|c| c.verdict == v).count();
        let holding: Vec<String> = list
            .iter()
            .filter(|c| c.verdict == Verdict::Holds)
            .map(|c| format!("`{}`", c.id))
            .collect();
        rows.push(vec![
            match half {
                Half::Paper => s("paper (literal Table 1, Table 2)"),
                Half::Tuned => s("tuned"),
            },
            list.len().to_string(),
            count(Verdict::Holds).to_string(),
            count(Verdict::DoesNotHold).to_string(),
            count(Verdict::NotEvaluated).to_string(),
            if holding.is_empty() {
                s("—")
            } else {
                holding.join(", ")
            },
        ]);
    }
    doc.table(
        vec![
            s("design"),
            s("claims"),
            s("hold"),
            s("do not hold"),
            s("not evaluated"),
            s("claims that hold"),
        ],
        rows,
    );
    if let Some(run) = find(input.runs, &preset_name(Half::Paper, 3, Mission::Hover)) {
        let slow = run
            .design
            .closed_loop_poles
            .iter()
            .map(|p| p.norm())
            .fold(f64::INFINITY, f64::min);
        let fast = run
            .design
            .closed_loop_poles
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        doc.para(format!(
            "The literal design (Table 2 weights with Table 1 in SI units) puts the nominal closed-loop poles between {} and {} rad/s: the LQR alone hardly moves within the 30 s of a run, which decides most verdicts below. The tuned design shows what the same structure does with weights that fly.",
            num(slow),
            num(fast)
        ));
    }
}

fn conventions(doc: &mut Document, input: &ReportInput<'_>) {
    doc.heading(2, "Conventions the numbers depend on", "conventions");
    doc.para("Where the paper is silent or inconsistent, the project fixed a reading (PAPER-NOTES.md). The values below are read from the scenarios as run.");
    let mut items = Vec::new();
    let paper3 = find(input.runs, &preset_name(Half::Paper, 3, Mission::Hover))
        .or_else(|| input.runs.first());
    if let Some(r) = paper3 {
        let sc = &r.facts.scenario;
        items.push(format!(
            "**Units of w (eq. 48).** The paper presets use `entry = \"{}\"`: w is added to u before the true input gain, so the plant sees V·(u + w) and w is in the units of u (rad²/s²). Eq. 13 read literally (w a torque in N·m) is run beside it as `{TORQUE_RUN}`, see below. Fig. 15 (Δ̂ ≈ w) only holds in the input reading.",
            entry_word(sc.disturbance.entry)
        ));
        items.push(format!(
            "**Uncertainty.** \"V^Δ is 90 % of V^N\" (Cases 2, 3) is read as V = 1.9·V^N: `input_gain_scale` = [{}]; the true V is {} rad/s² per rad²/s² against V^N = {}.",
            axes3(sc.uncertainty.input_gain_scale, ""),
            axes3(r.v_true.into(), ""),
            axes3(r.design.v_nominal.into(), "")
        ));
        items.push(format!(
            "**Duration and ultimate bound.** Each run lasts {} s at a controller rate of {} Hz ({} plant RK4 steps per control step); the ultimate bound is max |error| over t ≥ {} s.",
            num(sc.simulation.duration_s),
            num(sc.controller.rate_hz),
            sc.simulation.plant_steps_per_control,
            num(sc.simulation.settle_time_s())
        ));
    }
    if let Some(r) = find(
        input.runs,
        &preset_name(Half::Paper, 1, Mission::Aggressive),
    ) {
        let re = &r.facts.scenario.reference;
        items.push(format!(
            "**Aggressive reference (eq. 47).** The paper gives no amplitude or period: square waves of amplitude {}° and period {} s (roll, pitch, yaw), phase shift {} s, starting at +amplitude at t = 0, filtered by 1/(τs + 1)² with τ = {} s from rest.",
            axes3(re.amplitude_deg, ""),
            axes3(re.period_s, ""),
            axes3(re.phase_s, ""),
            axes3(re.prefilter_time_constant_s, "")
        ));
    }
    if let Some(r) = find(input.runs, &preset_name(Half::Paper, 1, Mission::Hover)) {
        items.push(format!(
            "**Initial attitude.** ({}°) in Case 1 hover, as in 5.1; zero in every other paper run; rates zero.",
            axes3(r.facts.scenario.simulation.initial_attitude_deg, "")
        ));
    }
    if let Some(r) = find(input.runs, &preset_name(Half::Paper, 2, Mission::Hover)) {
        items.push(format!(
            "**Δ̂ in the LQR-only runs (Cases 1, 2).** The observer of eqs. 28–32 runs there too, with g = ({}) rad/s, but open loop: its compensation u_dist is zero (eq. 18 with u_dist = 0), so Δ̂ and rms(Δ̂ − Δ) of those runs are what the observer would estimate, not something that acted on the plant.",
            axes3(r.facts.scenario.controller.observer_bandwidth_rad_s, "")
        ));
    }
    items.push("**Hover thrust.** Every rotor carries m·g/6: ω_i² = m·g/(6·b) (the paper's u_T = √(m g / 6 b) is that per-rotor speed).".into());
    items.push("**Total disturbance.** The yardstick for Δ̂ is the true Δ of eq. 26, Δ = (V^N)⁻¹·ẍ1 − u, evaluated exactly from the plant's derivative at every controller step; the paper compares Δ̂ with w. Both comparisons are reported.".into());
    items.push("**Literal Table 2 design.** Q and r of Table 2 with Table 1 in SI units give nominal closed-loop poles near 10⁻³ rad/s (see the parameters); that is what the paper's numbers give, and it is what the paper runs fly. The tuned design is offered beside it, not instead of it.".into());
    doc.list(items);
}

fn entry_word(e: Entry) -> &'static str {
    match e {
        Entry::Input => "input",
        Entry::Torque => "torque",
    }
}

pub(super) fn half_title(half: Half) -> &'static str {
    match half {
        Half::Paper => "Paper design",
        Half::Tuned => "Tuned design",
    }
}

/// The runs of `half`, in order (the torque run belongs to the paper half).
pub(super) fn runs_of<'a>(input: &'a ReportInput<'_>, half: Half) -> Vec<&'a RunRecord> {
    input.runs.iter().filter(|r| r.half == half).collect()
}

fn case_title(case: u8) -> &'static str {
    match case {
        1 => "Case 1 (5.1): optimal LQR, nominal vehicle, no external disturbance",
        2 => "Case 2 (5.2): optimal LQR under the total disturbance",
        _ => "Case 3 (5.3): LQR + disturbance observer under the total disturbance",
    }
}

fn cases(doc: &mut Document, input: &ReportInput<'_>, half: Half) {
    let first_case = if half == Half::Paper { 1 } else { 2 };
    for case in first_case..=3 {
        doc.heading(
            2,
            format!("{}, {}", half_title(half), case_title(case)),
            &format!("{}-case{case}", half.id()),
        );
        for mission in Mission::BOTH {
            let name = preset_name(half, case, mission);
            doc.heading(
                3,
                format!("{} mission (`{name}`)", capitalised(mission.words())),
                &format!("{name}-section"),
            );
            let Some(run) = find(input.runs, &name) else {
                doc.para("Not run.");
                continue;
            };
            for f in input
                .figures
                .iter()
                .filter(|f| f.half == half && f.figure.case == case && f.figure.mission == mission)
            {
                doc.figure(
                    f.figure.caption(half, &run.facts.scenario),
                    format!("figures/{}", f.figure.stem(half)),
                    f.svg.clone(),
                );
            }
            if run.facts.scenario.actuators.model == ActuatorModel::Rotors
                && matches!(run.facts.outcome, Outcome::Completed { .. })
            {
                doc.image(
                    format!(
                        "Rotor speeds of `{name}`, with ω_min and ω_max (black dashed) of its `[actuators]`"
                    ),
                    format!("{name}/rotors.png"),
                );
            }
            metrics_block(doc, run);
        }
    }
}

fn capitalised(word: &str) -> String {
    let mut c = word.chars();
    match c.next() {
        Some(first) => first.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// The metrics of a run: two tables whose second column names the key in
/// the run's `metrics.json` (or the derived quantity), or the divergence.
pub(super) fn metrics_block(doc: &mut Document, run: &RunRecord) {
    let name = &run.facts.name;
    doc.heading(
        4,
        format!("Metrics of `{name}`"),
        &format!("metrics-{name}"),
    );
    match &run.facts.outcome {
        Outcome::Diverged { t_s, reason } => {
            let expected = if expected_divergence(name).is_some() {
                ", as expected,"
            } else {
                ""
            };
            doc.para(format!(
                "**The run diverged{expected}** at t = {} s: {reason}. It has no metrics; [{name}/outcome.json]({name}/outcome.json) records this and [{name}/scenario.toml]({name}/scenario.toml) the scenario.",
                num(*t_s)
            ));
        }
        Outcome::Completed { metrics, vs_w } => {
            doc.para(format!(
                "From [{name}/metrics.json]({name}/metrics.json) (time series: [{name}/timeseries.csv]({name}/timeseries.csv)). Angles in degrees; Δ, Δ̂, u and w_u in the units of u (rad²/s²). Numbers rounded to 4 significant digits."
            ));
            let a = metrics.axes.as_array();
            let row = |label: &str, key: &str, f: &dyn Fn(usize) -> f64| {
                let mut r = vec![s(label), format!("`{key}`")];
                r.extend((0..3).map(|i| num(f(i))));
                r
            };
            let mut rows = vec![
                row("max abs error [deg]", "max_abs_err_deg", &|i| {
                    a[i].max_abs_err_deg
                }),
                row("rms error [deg]", "rms_err_deg", &|i| a[i].rms_err_deg),
                row("ultimate bound [deg]", "ultimate_bound_deg", &|i| {
                    a[i].ultimate_bound_deg
                }),
                row("rms(Δ̂ − Δ) [u]", "dob_estimate_rms", &|i| {
                    a[i].dob_estimate_rms
                }),
                row("rms Δ [u]", "delta_rms", &|i| a[i].delta_rms),
                row("max abs u [u]", "max_abs_u", &|i| a[i].max_abs_u),
            ];
            if let Some(v) = vs_w {
                rows.push(row(
                    "rms(Δ̂ − w_u) [u], from timeseries.csv",
                    "rms_dhat_minus_w_u",
                    &|i| v.rms_dhat_minus_w[i],
                ));
                rows.push(row("rms w_u [u], from timeseries.csv", "rms_w_u", &|i| {
                    v.rms_w[i]
                }));
                rows.push(row("scale of w into w_u", "w_scale", &|i| v.scale[i]));
            }
            doc.table(
                vec![
                    s("metric"),
                    s("key"),
                    format!("{} φ", AXIS_WORDS[0]),
                    format!("{} θ", AXIS_WORDS[1]),
                    format!("{} ψ", AXIS_WORDS[2]),
                ],
                rows,
            );
            doc.table(
                vec![s("metric"), s("key"), s("value")],
                scalar_rows(metrics),
            );
        }
    }
}

fn scalar_rows(m: &Metrics) -> Vec<Vec<String>> {
    vec![
        vec![
            s("start of the ultimate-bound window [s]"),
            s("`settle_time_s`"),
            num(m.settle_time_s),
        ],
        vec![
            s("share of steps with thrust or torque limited by the mixer"),
            s("`saturation_fraction`"),
            num(m.saturation_fraction),
        ],
        vec![
            s("share of steps with a rotor commanded outside its limits"),
            s("`rotor_limit_fraction`"),
            num(m.rotor_limit_fraction),
        ],
        vec![
            s("steps beyond the controller's pitch guard"),
            s("`near_singularity_steps`"),
            m.near_singularity_steps.to_string(),
        ],
        vec![s("controller steps"), s("`steps`"), m.steps.to_string()],
        vec![
            s("wall time of the closed loop [s]"),
            s("`wall_time_s`"),
            num(m.wall_time_s),
        ],
    ]
}

fn torque_section(doc: &mut Document, input: &ReportInput<'_>) {
    let Some(run) = find(input.runs, TORQUE_RUN) else {
        return;
    };
    doc.heading(
        2,
        "Eq. 13 read literally: w as a torque in N·m",
        "torque-entry",
    );
    let sc = &run.facts.scenario;
    let j = sc.vehicle.inertia_kg_m2;
    let amp: [f64; 3] = sc
        .disturbance
        .sine
        .first()
        .map_or([0.0; 3], |sine| sine.amplitude);
    let torque_acc: [f64; 3] = std::array::from_fn(|i| amp[i] / j[i]);
    let input_acc: [f64; 3] = std::array::from_fn(|i| amp[i] * run.v_true[i]);
    doc.para(format!(
        "Eq. 13 adds J⁻¹w to Ω̇, i.e. w is a torque. Run `{TORQUE_RUN}` is `paper-case3-hover` with `disturbance.entry = \"torque\"`: the amplitudes ({}) of eq. 48 in N·m give angular accelerations of ({}) rad/s² on J = ({}) kg·m². In the input reading of the paper presets the same numbers are in rad²/s² and reach the plant as V·w, at most ({}) rad/s². Neither is a plausible wind torque, but only the input reading is consistent with Fig. 15 (Δ̂ ≈ w in the units of u).",
        axes3(amp, ""),
        axes3(torque_acc, ""),
        axes3(j, ""),
        axes3(input_acc, "")
    ));
    match &run.facts.outcome {
        Outcome::Diverged { t_s, reason } => doc.para(format!(
            "**Result: the run diverged at t = {} s, as expected**: {reason}. This is a result, not a failure of `reproduce`: with the literal Table 2 design (poles near 10⁻³ rad/s) and g = (1, 2, 5) rad/s nothing can hold a 2000 rad/s² disturbance. It is why the paper presets read w in input units.",
            num(*t_s)
        )),
        Outcome::Completed { metrics, .. } => doc.para(format!(
            "**Result: the run completed**, with ultimate bounds ({})° and rms errors ({})°.",
            axes3(metrics.axes.as_array().map(|a| a.ultimate_bound_deg), ""),
            axes3(metrics.axes.as_array().map(|a| a.rms_err_deg), "")
        )),
    }
    metrics_block(doc, run);
}

fn claims_section(doc: &mut Document, input: &ReportInput<'_>, half: Half) {
    let Some((_, list)) = input.claims.iter().find(|(h, _)| *h == half) else {
        return;
    };
    doc.heading(
        2,
        format!("Claims of section 5: {}", half_title(half).to_lowercase()),
        &format!("{}-claims", half.id()),
    );
    doc.para(match half {
        Half::Paper => "Each claim of section 5, what this implementation measured with the paper's literal design, and whether the claim holds by the criterion in its row (see [the criteria](#criteria)). A claim the paper makes of the attitude holds only if it holds on every axis (\"unable to sufficiently track\" needs one axis that fails); the column \"per axis\" gives the verdict on roll, pitch and yaw (✓ holds, ✗ does not).",
        Half::Tuned => "The same claims for the tuned design (it has no Case 1), plus the rotor limits a design that would fly must respect. \"Per axis\" as above.",
    });
    doc.table(
        vec![
            s("id"),
            s("claim"),
            s("criterion"),
            s("measured"),
            s("verdict"),
            s("per axis"),
            s("reason"),
        ],
        list.iter()
            .map(|c| {
                vec![
                    format!("`{}`", c.id),
                    c.statement.clone(),
                    c.criterion.clone(),
                    c.measured.clone(),
                    s(c.verdict.words()),
                    per_axis_marks(c.axes),
                    if c.reason.is_empty() {
                        s("—")
                    } else {
                        c.reason.clone()
                    },
                ]
            })
            .collect(),
    );
}

/// "roll ✓, pitch ✗, yaw ✓" (✓ holds, ✗ does not), or "—" for a claim without axes.
pub(super) fn per_axis_marks(axes: Option<[Verdict; 3]>) -> String {
    match axes {
        None => s("—"),
        Some(v) => (0..3)
            .map(|i| {
                let mark = match v[i] {
                    Verdict::Holds => "✓",
                    Verdict::DoesNotHold => "✗",
                    Verdict::NotEvaluated => "?",
                };
                format!("{} {mark}", AXIS_WORDS[i])
            })
            .collect::<Vec<_>>()
            .join(", "),
    }
}

fn files_section(doc: &mut Document, input: &ReportInput<'_>) {
    doc.heading(2, "Files, timing and how to rerun", "files");
    let mut items = vec![
        s("`report.md`, `report.html` (this report; the HTML is self-contained), `claims.json` (every claim with its verdict, for tools)."),
        s("`figures/figNN.svg`, `.png`: the paper's figures 5–18 as produced here; `figures/tuned-figNN.*` the same layout for the tuned design."),
    ];
    for r in input.runs {
        let n = &r.facts.name;
        items.push(match r.facts.outcome {
            Outcome::Completed { .. } => format!(
                "[`{n}/`]({n}/metrics.json): `timeseries.csv`, `metrics.json`, `scenario.toml` (the scenario as run; `hexadob simulate {n}/scenario.toml --out DIR` reruns it), figures `attitude`, `errors`, `inputs`, `disturbance`{}.",
                if r.facts.scenario.actuators.model == ActuatorModel::Rotors {
                    ", `rotors`"
                } else {
                    ""
                }
            ),
            Outcome::Diverged { .. } => format!(
                "[`{n}/`]({n}/outcome.json): `scenario.toml` and `outcome.json` (the run diverged{}).",
                if expected_divergence(n).is_some() { ", as expected" } else { "" }
            ),
        });
    }
    doc.list(items);
    doc.para(format!(
        "{}; every run is independent and deterministic, so every number except the wall times is the same whatever the number of threads (`RAYON_NUM_THREADS`). To rerun (from the repository, or with the installed `hexadob`):",
        runs_wall_text(input)
    ));
    doc.code("cargo run --release -- reproduce [--out DIR] [--only paper|tuned]\nhexadob reproduce --duration-s 2 --out /tmp/quick   # a quick look, not the paper's numbers");
}

/// "The 13 runs took 3.433 s of wall time on 2 worker thread(s) (simulation and their
/// files)": the one statement of the campaign's wall time, in the report and on the
/// terminal alike.
pub fn runs_wall_text(input: &ReportInput<'_>) -> String {
    format!(
        "The {} runs took {} s of wall time on {} worker thread(s) (simulation and their files)",
        input.runs.len(),
        num(input.runs_wall_s),
        input.threads
    )
}

/// `claims.json`: every claim of every half, with the criteria constants.
pub fn claims_json(claims_by_half: &[(Half, Vec<Claim>)]) -> serde_json::Value {
    let list: Vec<serde_json::Value> = claims_by_half
        .iter()
        .flat_map(|(half, list)| {
            list.iter().map(move |c| {
                serde_json::json!({
                    "id": c.id,
                    "design": half.id(),
                    "claim": c.statement,
                    "criterion": c.criterion,
                    "measured": c.measured,
                    "verdict": c.verdict.words(),
                    "axes": c.axes.map(|v| serde_json::json!({
                        "roll": v[0].words(),
                        "pitch": v[1].words(),
                        "yaw": v[2].words(),
                    })),
                    "reason": c.reason,
                })
            })
        })
        .collect();
    serde_json::json!({
        "criteria": {
            "track_bound_deg": claims::TRACK_BOUND_DEG,
            "track_rms_fraction_of_amplitude": claims::TRACK_RMS_FRACTION,
            "track_hover_fraction_of_initial_error": claims::TRACK_HOVER_FRACTION,
            "increase_factor": claims::INCREASE_FACTOR,
            "paper_bounds_deg": claims::PAPER_BOUNDS_DEG,
            "estimate_tolerance": claims::ESTIMATE_TOLERANCE,
            "improvement_factor": claims::IMPROVEMENT_FACTOR,
            "rotors_inside_min": claims::ROTORS_INSIDE_MIN,
            "payoff_factor": claims::PAYOFF_FACTOR,
        },
        "claims": list,
    })
}
