//! `hexadob reproduce` on shortened runs (`--duration-s`): every file is
//! there, the figures are valid SVG and PNG, every metric in `report.md`
//! equals the run's `metrics.json` (or, for Δ̂ against w, what
//! `timeseries.csv` gives), and every verdict of the claims tables follows
//! from the metrics by the documented criterion, recomputed here
//! independently of the command's code.

use hexadob_sim::scenario::{ActuatorModel, ReferenceKind};
use hexadob_sim::{Entry, Metrics, Scenario, Simulation};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod common;

use common::{assert_code, hexadob_env};

// The documented criteria (report "Criteria of the claims"; claims.json
// "criteria"), from the crate that owns them; the verdicts are recomputed
// here from the metrics.
use hexadob_study::claims::{
    ESTIMATE_TOLERANCE, IMPROVEMENT_FACTOR, INCREASE_FACTOR, PAPER_BOUNDS_DEG, PAYOFF_FACTOR,
    ROTORS_INSIDE_MIN, SMOOTHING_S, TRACK_BOUND_DEG, TRACK_HOVER_FRACTION, TRACK_RMS_FRACTION,
};
use hexadob_study::{Half, RunId};

/// The names of the runs of `half`, in report order.
fn runs(half: Half) -> Vec<String> {
    RunId::of(half).iter().map(RunId::to_string).collect()
}

const AXIS_KEYS: [&str; 6] = [
    "max_abs_err_deg",
    "rms_err_deg",
    "ultimate_bound_deg",
    "dob_estimate_rms",
    "delta_rms",
    "max_abs_u",
];

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// One run's files, read back.
struct Run {
    scenario: Scenario,
    /// None when the run diverged.
    metrics: Option<Metrics>,
    metrics_json: Option<serde_json::Value>,
    /// CSV header and rows.
    csv: Option<(Vec<String>, Vec<Vec<f64>>)>,
}

fn read_run(dir: &Path) -> Run {
    let scenario =
        Scenario::from_toml_str(&std::fs::read_to_string(dir.join("scenario.toml")).unwrap())
            .unwrap();
    if dir.join("outcome.json").is_file() {
        let outcome: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("outcome.json")).unwrap())
                .unwrap();
        assert_eq!(outcome["diverged"], serde_json::Value::Bool(true));
        assert!(outcome["t_s"].as_f64().is_some());
        // Only a run the campaign expects to diverge says so, with the reason.
        let name = dir.file_name().unwrap().to_string_lossy();
        let expected = hexadob_study::campaign::expected_divergence(&name);
        assert_eq!(
            outcome["expected"],
            serde_json::Value::Bool(expected.is_some())
        );
        assert_eq!(outcome["expected_because"].as_str(), expected);
        assert!(!dir.join("metrics.json").exists());
        return Run {
            scenario,
            metrics: None,
            metrics_json: None,
            csv: None,
        };
    }
    let json_text = std::fs::read_to_string(dir.join("metrics.json")).unwrap();
    let mut reader = csv::Reader::from_path(dir.join("timeseries.csv")).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|f| f.parse().unwrap()).collect())
        .collect();
    Run {
        scenario,
        metrics: Some(serde_json::from_str(&json_text).unwrap()),
        metrics_json: Some(serde_json::from_str(&json_text).unwrap()),
        csv: Some((header, rows)),
    }
}

fn assert_svg(path: &Path) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.trim_start().starts_with("<svg"), "{}", path.display());
    assert!(svg.trim_end().ends_with("</svg>"), "{}", path.display());
    assert_eq!(svg.matches("<svg").count(), 1, "{}", path.display());
    assert!(svg.contains("<polyline"), "{} has no lines", path.display());
    assert!(!svg.contains("NaN"), "{}", path.display());
}

fn assert_png(path: &Path) {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(
        info.width >= 400 && info.height >= 300,
        "{}",
        path.display()
    );
}

/// The cells of a Markdown table row (unescaping `\|`), or None.
fn cells(line: &str) -> Option<Vec<String>> {
    let line = line.trim();
    let inner = line.strip_prefix('|')?.strip_suffix('|')?;
    let mut out = vec![String::new()];
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                out.last_mut().unwrap().push('|');
                chars.next();
            }
            '|' => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    Some(out.into_iter().map(|c| c.trim().to_owned()).collect())
}

/// Lines of the section of `report` that starts with the heading line `heading`.
fn section<'a>(report: &'a str, heading: &str) -> Vec<&'a str> {
    let mut lines = report.lines().skip_while(|l| *l != heading);
    assert!(
        lines.next().is_some(),
        "no section {heading:?} in report.md"
    );
    lines.take_while(|l| !l.starts_with('#')).collect()
}

/// `key` → the numbers of its row, for the rows whose second cell is `` `key` ``.
fn metric_rows(lines: &[&str]) -> BTreeMap<String, Vec<f64>> {
    let mut out = BTreeMap::new();
    for line in lines {
        let Some(c) = cells(line) else { continue };
        if c.len() < 3 {
            continue;
        }
        if let Some(key) = c[1].strip_prefix('`').and_then(|k| k.strip_suffix('`')) {
            let values: Vec<f64> = c[2..]
                .iter()
                .map(|v| v.parse().unwrap_or_else(|_| panic!("{key}: {v:?}")))
                .collect();
            out.insert(key.to_owned(), values);
        }
    }
    out
}

/// Equal to within the report's rounding (4 significant digits).
fn same(report: f64, exact: f64) -> bool {
    (report - exact).abs() <= 5e-4 * exact.abs() + 1e-300
}

fn axis(m: &Metrics, i: usize) -> &hexadob_sim::AxisMetrics {
    m.axes.as_array()[i]
}

/// rms(Δ̂ − w·scale), rms(w·scale) and scale per axis, from the CSV.
fn vs_w(run: &Run) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let s = &run.scenario;
    let scale: [f64; 3] = match s.disturbance.entry {
        Entry::Input => [1.0; 3],
        Entry::Torque => {
            let v = Simulation::new(s, &[]).unwrap().v_true();
            let j = s
                .vehicle
                .scaled(&s.uncertainty.vehicle)
                .inertia_diag_kg_m2();
            std::array::from_fn(|i| 1.0 / (j[i] * v[i]))
        }
    };
    let (header, rows) = run.csv.as_ref().unwrap();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let n = rows.len() as f64;
    let mut diff = [0.0; 3];
    let mut w = [0.0; 3];
    for (i, ax) in ["phi", "theta", "psi"].iter().enumerate() {
        let (cd, cw) = (col(&format!("dhat_{ax}")), col(&format!("w_{ax}")));
        let (mut d2, mut w2) = (0.0, 0.0);
        for r in rows {
            let wu = r[cw] * scale[i];
            d2 += (r[cd] - wu).powi(2);
            w2 += wu * wu;
        }
        diff[i] = (d2 / n).sqrt();
        w[i] = (w2 / n).sqrt();
    }
    (diff, w, scale)
}

/// rms(⟨Δ̂⟩ − ⟨w·scale⟩) per axis from the CSV, ⟨·⟩ the trailing moving
/// average over SMOOTHING_S (fewer samples at the start).
fn smoothed_diff(run: &Run, scale: [f64; 3]) -> [f64; 3] {
    let (header, rows) = run.csv.as_ref().unwrap();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let dt = rows[1][col("t_s")] - rows[0][col("t_s")];
    let n = ((SMOOTHING_S / dt).round() as usize).max(1);
    std::array::from_fn(|i| {
        let ax = ["phi", "theta", "psi"][i];
        let (cd, cw) = (col(&format!("dhat_{ax}")), col(&format!("w_{ax}")));
        let average = |c: usize, k: usize, f: f64| {
            let from = (k + 1).saturating_sub(n);
            rows[from..=k].iter().map(|r| r[c] * f).sum::<f64>() / (k + 1 - from) as f64
        };
        let sum: f64 = (0..rows.len())
            .map(|k| (average(cd, k, 1.0) - average(cw, k, scale[i])).powi(2))
            .sum();
        (sum / rows.len() as f64).sqrt()
    })
}

fn tracks(run: &Run) -> bool {
    let m = run.metrics.as_ref().unwrap();
    let s = &run.scenario;
    (0..3).all(|i| {
        let a = axis(m, i);
        let mut ok = a.ultimate_bound_deg < TRACK_BOUND_DEG;
        match s.reference.kind {
            ReferenceKind::Square => {
                let amp = s.reference.amplitude_deg[i].abs();
                if amp > 0.0 {
                    ok &= a.rms_err_deg < TRACK_RMS_FRACTION * amp;
                }
            }
            ReferenceKind::Hover => {
                let e0 = (s.simulation.initial_attitude_deg[i] - s.reference.attitude_deg[i]).abs();
                if e0 > 0.0 {
                    ok &= a.ultimate_bound_deg < TRACK_HOVER_FRACTION * e0;
                }
            }
        }
        ok
    })
}

/// The verdict of claim `id`, recomputed from the runs' files.
fn expected_verdict(id: &str, runs: &BTreeMap<String, Run>) -> &'static str {
    let holds = |b: bool| if b { "holds" } else { "does not hold" };
    let parts: Vec<&str> = id.split('.').collect();
    let half = parts[0];
    let run = |case: &str, mission: &str| &runs[&format!("{half}-{case}-{mission}")];
    match parts[1..] {
        [case, mission, "tracking"] => {
            let r = run(case, mission);
            holds(r.metrics.is_some() && tracks(r))
        }
        [case, mission, "insufficient"] => {
            let r = run(case, mission);
            holds(r.metrics.is_none() || !tracks(r))
        }
        ["case2", mission, "increased"] => {
            let (r1, r2) = (run("case1", mission), run("case2", mission));
            match (&r1.metrics, &r2.metrics) {
                (Some(m1), Some(m2)) => {
                    holds((0..3).all(|i| {
                        axis(m2, i).rms_err_deg >= INCREASE_FACTOR * axis(m1, i).rms_err_deg
                    }))
                }
                _ => "does not hold",
            }
        }
        [case, mission, "bound", ax] => {
            let i = ["phi", "theta", "psi"]
                .iter()
                .position(|a| *a == ax)
                .unwrap();
            match &run(case, mission).metrics {
                Some(m) => holds(axis(m, i).ultimate_bound_deg <= PAPER_BOUNDS_DEG[i]),
                None => "does not hold",
            }
        }
        [case, mission, "dhat-w"] => {
            let r = run(case, mission);
            if r.metrics.is_none() {
                return "does not hold";
            }
            let (_, w, scale) = vs_w(r);
            let smoothed = smoothed_diff(r, scale);
            holds((0..3).all(|i| smoothed[i] <= ESTIMATE_TOLERANCE * w[i]))
        }
        [case, mission, "dhat-delta"] => {
            match &run(case, mission).metrics {
                Some(m) => holds((0..3).all(|i| {
                    axis(m, i).dob_estimate_rms <= ESTIMATE_TOLERANCE * axis(m, i).delta_rms
                })),
                None => "does not hold",
            }
        }
        ["case3-vs-case2", mission] => {
            match (
                &run("case2", mission).metrics,
                &run("case3", mission).metrics,
            ) {
                (Some(m2), Some(m3)) => holds((0..3).all(|i| {
                    axis(m2, i).ultimate_bound_deg
                        >= IMPROVEMENT_FACTOR * axis(m3, i).ultimate_bound_deg
                        && axis(m2, i).rms_err_deg >= IMPROVEMENT_FACTOR * axis(m3, i).rms_err_deg
                })),
                _ => "does not hold",
            }
        }
        ["case3-pays-off", mission] => {
            match (
                &run("case2", mission).metrics,
                &run("case3", mission).metrics,
            ) {
                (Some(m2), Some(m3)) => holds(
                    (0..3).all(|i| {
                        axis(m2, i).ultimate_bound_deg
                            >= PAYOFF_FACTOR * axis(m3, i).ultimate_bound_deg
                    }) && 1.0 - m3.rotor_limit_fraction >= ROTORS_INSIDE_MIN,
                ),
                _ => "does not hold",
            }
        }
        ["rotors", case, mission] => match &run(case, mission).metrics {
            Some(m) => holds(1.0 - m.rotor_limit_fraction >= ROTORS_INSIDE_MIN),
            None => "does not hold",
        },
        ["torque-entry", "case3", "hover"] => {
            match &runs["paper-case3-hover-torque-entry"].metrics {
                Some(m) => {
                    holds((0..3).all(|i| axis(m, i).ultimate_bound_deg <= PAPER_BOUNDS_DEG[i]))
                }
                None => "does not hold",
            }
        }
        _ => panic!("claim {id} has no criterion in this test"),
    }
}

fn check_report(out: &Path, names: &[String], quick: bool) {
    // Run folders.
    let mut runs = BTreeMap::new();
    for name in names {
        let dir = out.join(name);
        assert!(dir.join("scenario.toml").is_file(), "{name}/scenario.toml");
        let run = read_run(&dir);
        if run.metrics.is_some() {
            for f in ["timeseries.csv", "metrics.json"] {
                assert!(dir.join(f).is_file(), "{name}/{f}");
            }
            let mut stems = vec!["attitude", "errors", "inputs", "disturbance"];
            if run.scenario.actuators.model == ActuatorModel::Rotors {
                stems.push("rotors");
            }
            for stem in stems {
                assert_svg(&dir.join(format!("{stem}.svg")));
                assert_png(&dir.join(format!("{stem}.png")));
            }
        }
        runs.insert((*name).to_owned(), run);
    }

    // Paper figures: 5-18, and 9-18 for the tuned design.
    let mut figures = 0;
    let paper = names.iter().any(|n| n == "paper-case1-hover");
    let tuned = names.iter().any(|n| n == "tuned-case2-hover");
    for n in 5..=18 {
        let mut stems = Vec::new();
        if paper {
            stems.push(format!("fig{n:02}"));
        }
        if tuned && n >= 9 {
            stems.push(format!("tuned-fig{n:02}"));
        }
        for stem in stems {
            assert_svg(&out.join("figures").join(format!("{stem}.svg")));
            assert_png(&out.join("figures").join(format!("{stem}.png")));
            figures += 1;
        }
    }
    // Bode plots of each design's Case 3 hover run.
    for (made, half) in [(paper, "paper"), (tuned, "tuned")] {
        let stem = out.join("figures").join(format!("bode-{half}"));
        assert_eq!(stem.with_extension("svg").is_file(), made, "bode-{half}");
        if made {
            assert_svg(&stem.with_extension("svg"));
            assert_png(&stem.with_extension("png"));
            figures += 1;
        }
    }

    // The HTML report is self-contained, with every figure inlined.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for bad in [
        "<script",
        "<link",
        "src=\"http",
        "href=\"http",
        "url(http",
        "@import",
    ] {
        assert!(!html.contains(bad), "report.html contains {bad}");
    }
    assert_eq!(html.matches("<svg").count(), figures, "inlined figures");

    // Every metric in report.md equals the run's metrics.json (or the CSV).
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_eq!(report.contains("**Quick look**"), quick);
    for (name, run) in &runs {
        let lines = section(&report, &format!("#### Metrics of `{name}`"));
        let rows = metric_rows(&lines);
        let (Some(m), Some(json)) = (&run.metrics, &run.metrics_json) else {
            assert!(rows.is_empty(), "{name} diverged but has metrics");
            let label = if hexadob_study::campaign::expected_divergence(name).is_some() {
                "**The run diverged, as expected,**"
            } else {
                "**The run diverged**"
            };
            assert!(lines.iter().any(|l| l.contains(label)), "{name}");
            continue;
        };
        for key in AXIS_KEYS {
            let values = &rows[key];
            assert_eq!(values.len(), 3, "{name} {key}");
            for (i, ax) in ["phi", "theta", "psi"].iter().enumerate() {
                let exact = json["axes"][ax][key].as_f64().unwrap();
                assert!(
                    same(values[i], exact),
                    "{name} {key} {ax}: report {} json {exact}",
                    values[i]
                );
            }
        }
        for key in [
            "settle_time_s",
            "saturation_fraction",
            "rotor_limit_fraction",
            "wall_time_s",
        ] {
            let exact = json[key].as_f64().unwrap();
            assert!(
                same(rows[key][0], exact),
                "{name} {key}: {} vs {exact}",
                rows[key][0]
            );
        }
        for key in ["steps", "near_singularity_steps"] {
            assert_eq!(
                rows[key][0],
                json[key].as_u64().unwrap() as f64,
                "{name} {key}"
            );
        }
        assert_eq!(m.steps, run.csv.as_ref().unwrap().1.len() as u64);
        let has_w =
            !run.scenario.disturbance.sine.is_empty() || !run.scenario.disturbance.gust.is_empty();
        assert_eq!(rows.contains_key("rms_w_u"), has_w, "{name}");
        if has_w {
            let (diff, w, scale) = vs_w(run);
            for i in 0..3 {
                assert!(
                    same(rows["rms_dhat_minus_w_u"][i], diff[i]),
                    "{name} rms_dhat_minus_w_u"
                );
                assert!(same(rows["rms_w_u"][i], w[i]), "{name} rms_w_u");
                assert!(same(rows["w_scale"][i], scale[i]), "{name} w_scale");
            }
        }
    }

    // The claims tables: every verdict follows from the metrics.
    let claims_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let c = &claims_json["criteria"];
    assert_eq!(c["track_bound_deg"].as_f64(), Some(TRACK_BOUND_DEG));
    assert_eq!(
        c["track_rms_fraction_of_amplitude"].as_f64(),
        Some(TRACK_RMS_FRACTION)
    );
    assert_eq!(
        c["track_hover_fraction_of_initial_error"].as_f64(),
        Some(TRACK_HOVER_FRACTION)
    );
    assert_eq!(c["increase_factor"].as_f64(), Some(INCREASE_FACTOR));
    assert_eq!(c["estimate_tolerance"].as_f64(), Some(ESTIMATE_TOLERANCE));
    assert_eq!(c["improvement_factor"].as_f64(), Some(IMPROVEMENT_FACTOR));
    assert_eq!(c["rotors_inside_min"].as_f64(), Some(ROTORS_INSIDE_MIN));
    assert_eq!(c["payoff_factor"].as_f64(), Some(PAYOFF_FACTOR));
    for (i, b) in PAPER_BOUNDS_DEG.iter().enumerate() {
        assert_eq!(c["paper_bounds_deg"][i].as_f64(), Some(*b));
    }
    let json_verdicts: BTreeMap<String, String> = claims_json["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["id"].as_str().unwrap().to_owned(),
                c["verdict"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let mut checked = 0;
    for line in report.lines() {
        let Some(c) = cells(line) else { continue };
        let Some(id) = c[0].strip_prefix('`').and_then(|s| s.strip_suffix('`')) else {
            continue;
        };
        if !(id.starts_with("paper.") || id.starts_with("tuned.")) || c.len() != 7 {
            continue;
        }
        let verdict = c[4].as_str();
        assert_eq!(verdict, expected_verdict(id, &runs), "claim {id}: {line}");
        assert_eq!(json_verdicts[id], verdict, "claims.json {id}");
        if verdict == "does not hold" {
            assert!(c[6] != "—" && !c[6].is_empty(), "claim {id} has no reason");
        }
        checked += 1;
    }
    let expected_claims = if paper { 21 } else { 0 } + if tuned { 22 } else { 0 };
    assert_eq!(checked, expected_claims, "claims in report.md");
    assert_eq!(
        json_verdicts.len(),
        expected_claims,
        "claims in claims.json"
    );
}

/// What a reader of `report.html` sees (issue 12): the contents after the
/// title, the rotor plots as images, superscripts, no literal backticks in
/// link texts, captions that say what is drawn.
fn check_html_reads_well(out: &Path) {
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let (h1, nav) = (html.find("<h1").unwrap(), html.find("<nav>").unwrap());
    assert!(h1 < nav, "contents after the title");
    for run in runs(Half::Tuned) {
        let img = format!("<img src=\"{run}/rotors.png\"");
        let rotors = read_run(&out.join(&run)).scenario.actuators.model == ActuatorModel::Rotors;
        assert_eq!(html.contains(&img), rotors, "{img}");
        assert_eq!(out.join(format!("{run}/rotors.png")).is_file(), rotors);
    }
    // The tuned gains on the paper's scenario, and every field the tuned runs change.
    assert!(html.contains("Tuned design: the gains alone, and every other change"));
    for field in [
        "actuators.model",
        "controller.q_diag",
        "sensors.attitude_noise_std_rad",
    ] {
        assert!(html.contains(&format!("<code>{field}</code>")), "{field}");
    }
    assert!(html.contains("m<sup>N</sup>") && !html.contains("m^N"));
    assert!(!html.contains(">`"), "literal backticks in a link text");
    assert!(html.contains("open loop: its compensation u_dist is zero"));
    assert!(html.contains("shaded: t ≥ 1 s, the window of the ultimate bound"));
    assert!(html.contains("a torque in N·m, on its own axis"));
    assert!(html.contains("Paper design: inputs beyond what six real rotors give"));
    assert!(html.contains("0.2 s moving average (dark) over the raw samples (faint)"));
}

fn out_dir(tmp: &tempfile::TempDir, name: &str) -> PathBuf {
    tmp.path().join(name)
}

#[test]
fn reproduce_writes_a_consistent_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = out_dir(&tmp, "nested/out");
    let run = hexadob_env(
        tmp.path(),
        &[
            "reproduce",
            "--duration-s",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_code(&run, 0);
    let stdout = text(&run.stdout);
    // One wall time, the same on the terminal and in the report.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let wall = stdout
        .lines()
        .find(|l| l.starts_with("The ") && l.contains(" s of wall time on "))
        .unwrap_or_else(|| panic!("{stdout}"));
    let sentence = wall.strip_suffix(", as report.md states.").unwrap();
    assert!(
        report.contains(&format!("{sentence}; every run")),
        "{sentence}"
    );
    assert_eq!(stdout.matches("wall time").count(), 1, "{stdout}");
    let torque = stdout
        .lines()
        .find(|l| l.starts_with("  paper-case3-hover-torque-entry diverged at t = "))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(
        torque.contains(&format!(
            " s, as expected ({}): ",
            hexadob_study::campaign::TORQUE_DIVERGENCE
        )),
        "{torque}"
    );
    let names: Vec<String> = runs(Half::Paper)
        .into_iter()
        .chain(runs(Half::Tuned))
        .collect();
    check_report(&out, &names, true);
    check_html_reads_well(&out);
    // Nothing but the output directory was left next to it.
    let siblings: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(siblings, vec![std::ffi::OsString::from("out")]);

    // A second run replaces the report in place.
    let again = hexadob_env(
        tmp.path(),
        &[
            "reproduce",
            "--duration-s",
            "1",
            "--only",
            "tuned",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_code(&again, 0);
    check_report(&out, &runs(Half::Tuned), true);
    assert!(!out.join("paper-case1-hover").exists());
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for threads in ["1", "3"] {
        let out = out_dir(&tmp, &format!("t{threads}"));
        let run = hexadob_env(
            tmp.path(),
            &[
                "reproduce",
                "--only",
                "paper",
                "--duration-s",
                "1",
                "--out",
                out.to_str().unwrap(),
            ],
            &[("RAYON_NUM_THREADS", threads)],
        );
        assert_code(&run, 0);
        assert!(text(&run.stdout).contains(&format!("on {threads} worker thread(s)")));
        outs.push(out);
    }
    check_report(&outs[0], &runs(Half::Paper), true);
    for name in runs(Half::Paper) {
        let (a, b) = (outs[0].join(&name), outs[1].join(&name));
        if a.join("outcome.json").exists() {
            assert_eq!(
                std::fs::read(a.join("outcome.json")).unwrap(),
                std::fs::read(b.join("outcome.json")).unwrap()
            );
            continue;
        }
        assert_eq!(
            std::fs::read(a.join("timeseries.csv")).unwrap(),
            std::fs::read(b.join("timeseries.csv")).unwrap(),
            "{name}"
        );
        let mut ma = read_run(&a).metrics.unwrap();
        let mut mb = read_run(&b).metrics.unwrap();
        ma.wall_time_s = 0.0;
        mb.wall_time_s = 0.0;
        assert_eq!(ma, mb, "{name}");
    }
    assert_eq!(
        std::fs::read(outs[0].join("claims.json")).unwrap(),
        std::fs::read(outs[1].join("claims.json")).unwrap()
    );
    assert_eq!(
        std::fs::read(outs[0].join("figures/fig13.svg")).unwrap(),
        std::fs::read(outs[1].join("figures/fig13.svg")).unwrap()
    );
}

#[test]
fn bad_input_is_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = out_dir(&tmp, "out");
    for bad in [
        vec!["reproduce", "--duration-s", "-1"],
        vec!["reproduce", "--duration-s", "NaN"],
        vec!["reproduce", "--duration-s", "inf"],
        vec!["reproduce", "--only", "everything"],
    ] {
        let mut args = bad.clone();
        args.extend(["--out", out.to_str().unwrap()]);
        let run = hexadob_env(tmp.path(), &args, &[]);
        assert_code(&run, 2);
        assert!(!text(&run.stderr).contains("panicked"), "{args:?}");
        assert!(!out.exists(), "{args:?} wrote output");
    }
    // A directory that is not an earlier report is never replaced.
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("notes.txt"), b"mine").unwrap();
    let run = hexadob_env(
        tmp.path(),
        &[
            "reproduce",
            "--duration-s",
            "0.1",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_code(&run, 2);
    assert!(
        text(&run.stderr).contains("notes.txt was not written by hexadob"),
        "{}",
        text(&run.stderr)
    );
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"mine");
}
