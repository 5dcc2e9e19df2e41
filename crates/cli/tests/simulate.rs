//! `hexadob simulate`: the files of a run, their consistency, and clean
//! failure on bad input.

use hexadob_sim::run::{ROTOR_COLUMNS, TIMESERIES_COLUMNS};
use hexadob_sim::Scenario;
use std::path::Path;

mod common;

use common::{assert_ok, hexadob, stderr, stdout};

/// A preset's text with its run shortened to `duration_s` (settle at half).
fn shortened_preset(cwd: &Path, name: &str, duration_s: f64) -> String {
    let out = hexadob(cwd, &["presets", "show", name]);
    assert_ok(&out);
    let mut in_simulation = false;
    let mut text = String::new();
    for line in stdout(&out).lines() {
        if line.starts_with('[') {
            in_simulation = line.starts_with("[simulation]");
        }
        let key = line.split('=').next().unwrap_or("").trim();
        match key {
            "duration_s" if in_simulation => text += &format!("duration_s = {duration_s:?}\n"),
            "settle_time_s" if in_simulation => {
                text += &format!("settle_time_s = {:?}\n", duration_s / 2.0)
            }
            _ => text += &format!("{line}\n"),
        }
    }
    assert!(text.contains(&format!("duration_s = {duration_s:?}")));
    text
}

/// The CSV as its header and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(|f| f.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn metrics(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap()
}

/// Width and height of a PNG, decoded completely.
fn decode_png(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

/// Names in `dir` starting with a dot (leftover temporary files).
fn hidden_entries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn writes_every_file_and_the_metrics_agree_with_the_time_series() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = shortened_preset(dir, "paper-case3-aggressive", 0.5);
    std::fs::write(dir.join("case3.toml"), &text).unwrap();
    let out = hexadob(dir, &["simulate", "case3.toml", "--out", "run"]);
    assert_ok(&out);
    let run = dir.join("run");

    // Summary table.
    let summary = stdout(&out);
    for word in ["phi", "theta", "psi", "steps 500", "bound", "saturation"] {
        assert!(summary.contains(word), "{word} missing:\n{summary}");
    }

    // The CSV: exact header, one row per controller step.
    let (header, rows) = read_csv(&run.join("timeseries.csv"));
    assert_eq!(header, TIMESERIES_COLUMNS);
    let raw = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    assert!(raw.starts_with(&(TIMESERIES_COLUMNS.join(",") + "\n")));
    let m = metrics(&run);
    assert_eq!(m["steps"].as_u64(), Some(500));
    assert_eq!(rows.len(), 500);
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[499][0] - 0.499).abs() < 1e-12);
    assert_eq!(m["scenario"].as_str(), Some("paper-case3-aggressive"));

    // metrics.json recomputed from the CSV.
    let col = |name: &str| TIMESERIES_COLUMNS.iter().position(|c| *c == name).unwrap();
    let settle = m["settle_time_s"].as_f64().unwrap();
    assert_eq!(settle, 0.25);
    for axis in ["phi", "theta", "psi"] {
        let e = col(&format!("err_{axis}_deg"));
        let dhat = col(&format!("dhat_{axis}"));
        let delta = col(&format!("delta_{axis}"));
        let max = rows.iter().map(|r| r[e].abs()).fold(0.0, f64::max);
        let bound = rows
            .iter()
            .filter(|r| r[0] >= settle)
            .map(|r| r[e].abs())
            .fold(0.0, f64::max);
        let n = rows.len() as f64;
        let rms = (rows.iter().map(|r| r[e] * r[e]).sum::<f64>() / n).sqrt();
        let est = (rows
            .iter()
            .map(|r| (r[dhat] - r[delta]).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        let a = &m["axes"][axis];
        assert!(max > 0.0, "{axis}: the aggressive mission has errors");
        assert_eq!(a["max_abs_err_deg"].as_f64(), Some(max), "{axis}");
        assert_eq!(a["ultimate_bound_deg"].as_f64(), Some(bound), "{axis}");
        let close = |got: f64, want: f64| (got - want).abs() <= 1e-12 * want.abs().max(1e-300);
        assert!(close(a["rms_err_deg"].as_f64().unwrap(), rms), "{axis}");
        assert!(
            close(a["dob_estimate_rms"].as_f64().unwrap(), est),
            "{axis}"
        );
    }
    for key in ["saturation_fraction", "wall_time_s"] {
        assert!(m[key].as_f64().is_some(), "{key}");
    }

    // The scenario as run parses back to the input.
    let as_run = std::fs::read_to_string(run.join("scenario.toml")).unwrap();
    assert_eq!(
        Scenario::from_toml_str(&as_run).unwrap(),
        Scenario::from_toml_str(&text).unwrap()
    );

    // Figures: valid SVG with legends, decodable PNG.
    let legends: [(&str, &[&str]); 4] = [
        (
            "attitude",
            &["attitude", "reference", "φ [deg]", "time [s]"],
        ),
        ("errors", &["tracking error", "[deg]"]),
        ("inputs", &["u_φ", "[rad²/s²]"]),
        ("disturbance", &["estimate", "true Δ", "external w"]),
    ];
    for (stem, labels) in legends {
        let svg = std::fs::read_to_string(run.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg");
        assert!(
            svg.contains("paper-case3-aggressive"),
            "{stem}.svg has no title"
        );
        for label in labels {
            assert!(svg.contains(label), "{stem}.svg lacks {label:?}");
        }
        let (w, h) = decode_png(&run.join(format!("{stem}.png")));
        assert!(w >= 400 && h >= 400, "{stem}.png is {w}x{h}");
    }
    assert!(!run.join("rotors.svg").exists());
    assert!(hidden_entries(dir).is_empty());
}

#[test]
fn a_preset_runs_from_its_initial_attitude() {
    // The full 30 s paper-case1-hover run (a fraction of a second).
    let tmp = tempfile::tempdir().unwrap();
    let out = hexadob(
        tmp.path(),
        &[
            "simulate",
            "--preset",
            "paper-case1-hover",
            "--out",
            "case1",
        ],
    );
    assert_ok(&out);
    let (_, rows) = read_csv(&tmp.path().join("case1/timeseries.csv"));
    assert_eq!(rows.len(), 30_000);
    assert!((rows[0][1] + 1.0).abs() < 1e-12, "phi(0) = {}", rows[0][1]);
    assert!(
        (rows[0][2] - 1.0).abs() < 1e-12,
        "theta(0) = {}",
        rows[0][2]
    );
    assert!(rows[0][3].abs() < 1e-12, "psi(0) = {}", rows[0][3]);
    let as_run = std::fs::read_to_string(tmp.path().join("case1/scenario.toml")).unwrap();
    assert_eq!(
        Scenario::from_toml_str(&as_run).unwrap().name,
        "paper-case1-hover"
    );
}

#[test]
fn rotors_add_six_columns_and_a_figure_and_output_every_thins_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = r#"
name = "rotor test"
[actuators]
model = "rotors"
motor_time_constant_s = 0.02
[simulation]
duration_s = 0.5
output_every = 5
initial_attitude_deg = [2.0, 0.0, 0.0]
"#;
    std::fs::write(tmp.path().join("rotors.toml"), scenario).unwrap();
    let out = hexadob(tmp.path(), &["simulate", "rotors.toml", "--out", "r"]);
    assert_ok(&out);
    let r = tmp.path().join("r");
    let (header, rows) = read_csv(&r.join("timeseries.csv"));
    let mut want: Vec<&str> = TIMESERIES_COLUMNS.to_vec();
    want.extend(&ROTOR_COLUMNS[..6]);
    assert_eq!(header, want);
    assert_eq!(metrics(&r)["steps"].as_u64(), Some(500));
    assert_eq!(rows.len(), 500 / 5);
    assert!((rows[1][0] - 0.005).abs() < 1e-12);
    // Hover needs about sqrt(m g / 6 b) = 2946 rad/s per rotor.
    assert!(rows
        .iter()
        .all(|row| row[22..].iter().all(|w| (2000.0..4000.0).contains(w))));
    let svg = std::fs::read_to_string(r.join("rotors.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("ω6") && svg.contains("[rad/s]"));
    decode_png(&r.join("rotors.png"));
}

#[test]
fn series_files_are_read_relative_to_the_scenario_file() {
    let tmp = tempfile::tempdir().unwrap();
    let sub = tmp.path().join("cases");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(
        sub.join("wind.csv"),
        "t_s,w_phi,w_theta,w_psi\n0,10,20,30\n1,10,20,30\n",
    )
    .unwrap();
    std::fs::write(
        sub.join("windy.toml"),
        "[[disturbance.series]]\nfile = \"wind.csv\"\n[simulation]\nduration_s = 0.1\n",
    )
    .unwrap();
    let out = hexadob(tmp.path(), &["simulate", "cases/windy.toml", "--out", "w"]);
    assert_ok(&out);
    let (header, rows) = read_csv(&tmp.path().join("w/timeseries.csv"));
    let w = header.iter().position(|c| c == "w_phi").unwrap();
    assert!(rows.iter().all(|r| r[w..w + 3] == [10.0, 20.0, 30.0]));
    // The name falls back to the file stem in titles.
    let svg = std::fs::read_to_string(tmp.path().join("w/attitude.svg")).unwrap();
    assert!(svg.contains("windy: attitude"));

    // Run from elsewhere, the same relative name is not found in the cwd.
    let out = hexadob(&sub, &["simulate", "windy.toml", "--out", "w2"]);
    assert_ok(&out);
    std::fs::remove_file(sub.join("wind.csv")).unwrap();
    std::fs::write(
        tmp.path().join("wind.csv"),
        "t_s,w_phi,w_theta,w_psi\n0,1,2,3\n",
    )
    .unwrap();
    let out = hexadob(tmp.path(), &["simulate", "cases/windy.toml", "--out", "w3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("wind.csv"), "{}", stderr(&out));
}

/// Runs `simulate` on `scenario` (written to bad.toml) and checks the
/// bad-input contract: exit 2, every `needles` on stderr, no output, no
/// leftovers, no panic.
fn assert_bad_input(dir: &Path, scenario: Option<&str>, extra: &[&str], needles: &[&str]) {
    if let Some(text) = scenario {
        std::fs::write(dir.join("bad.toml"), text).unwrap();
    }
    let mut args = vec!["simulate", "bad.toml", "--out", "out"];
    args.extend(extra);
    let out = hexadob(dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{scenario:?}\n{err}");
    for needle in needles {
        assert!(err.contains(needle), "{needle:?} not in:\n{err}");
    }
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    assert!(!dir.join("out").exists(), "{scenario:?} left an output");
    assert!(hidden_entries(dir).is_empty(), "{:?}", hidden_entries(dir));
}

#[test]
fn bad_scenarios_exit_2_naming_the_field_and_leave_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let cases: &[(&str, &[&str])] = &[
        ("[simulation\nduration_s = 0.5\n", &["bad.toml", "line 1"]),
        (
            "[simulation]\nduration_s = 0.5\nduraton_s = 1.0\n",
            &["unknown field", "duraton_s"],
        ),
        (
            "[vehicle]\ninertia_kg_m2 = [-0.0358, 0.0357, 0.0728]\n",
            &["vehicle.inertia_kg_m2[0]", "-0.0358"],
        ),
        (
            "[vehicle]\nmass_kg = nan\n",
            &["vehicle.mass_kg", "not a number"],
        ),
        (
            "[simulation]\nduration_s = 0.0\n",
            &["simulation.duration_s"],
        ),
        (
            "[reference]\nattitude_deg = [0.0, 90.0, 0.0]\n",
            &["reference.attitude_deg[1]", "90"],
        ),
        (
            "[reference]\nkind = \"square\"\namplitude_deg = [20.0, 90.0, 30.0]\n",
            &["reference.amplitude_deg[1]"],
        ),
        (
            "[simulation]\ninitial_attitude_deg = [0.0, 90.0, 0.0]\n",
            &["simulation.initial_attitude_deg[1]"],
        ),
        (
            "[[disturbance.series]]\nfile = \"nowhere.csv\"\n",
            &["disturbance.series[0].file", "nowhere.csv"],
        ),
        ("name = 3\n", &["name"]),
        // Accepted by the parser, refused while building the run.
        (
            "[controller]\nq_diag = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
            &["controller design", "detectable"],
        ),
        (
            "[[disturbance.gust]]\nstd_dev = [1.0, 1.0, 1.0]\n\
             correlation_time_s = [1.0, 1.0, 1.0]\nsample_period_s = 1e-9\n\
             [simulation]\nduration_s = 0.1\n",
            &["disturbance.gust[0].sample_period_s"],
        ),
    ];
    for (text, needles) in cases {
        assert_bad_input(dir, Some(text), &[], needles);
    }

    // A series file with a bad line names the file and the line.
    std::fs::write(
        dir.join("gust.csv"),
        "t_s,w_phi,w_theta,w_psi\n0,1,2,3\n# comment\n0.5,1,two,3\n",
    )
    .unwrap();
    assert_bad_input(
        dir,
        Some("[[disturbance.series]]\nfile = \"gust.csv\"\n"),
        &[],
        &["gust.csv", "line 4", "w_theta"],
    );

    // A missing scenario file.
    std::fs::remove_file(dir.join("bad.toml")).unwrap();
    assert_bad_input(dir, None, &[], &["bad.toml", "cannot read"]);
}

#[test]
fn usage_errors_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("ok.toml"), "[simulation]\nduration_s = 0.1\n").unwrap();
    for args in [
        &["simulate", "--out", "out"][..],
        &[
            "simulate",
            "ok.toml",
            "--preset",
            "paper-case1-hover",
            "--out",
            "out",
        ][..],
        &["simulate", "ok.toml", "--out", "out", "--frobnicate"][..],
    ] {
        let out = hexadob(dir, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!dir.join("out").exists());
    }
}

#[test]
fn without_out_a_run_goes_to_out_slash_its_scenario_name() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = shortened_preset(dir, "paper-case1-hover", 0.2);
    std::fs::write(dir.join("short.toml"), &text).unwrap();
    let out = hexadob(dir, &["simulate", "short.toml"]);
    assert_ok(&out);
    let folder = dir.join("out").join("paper-case1-hover");
    assert_eq!(metrics(&folder)["scenario"], "paper-case1-hover");
    assert!(
        stdout(&out).contains("wrote out/paper-case1-hover"),
        "{}",
        stdout(&out)
    );

    // A scenario without a name is named after its file; a name that is not a
    // plain file name still gives one folder inside out/.
    let unnamed = text.replace("name = \"paper-case1-hover\"", "name = \"\"");
    assert_ne!(unnamed, text);
    std::fs::write(dir.join("my-run.toml"), &unnamed).unwrap();
    assert_ok(&hexadob(dir, &["simulate", "my-run.toml"]));
    assert!(dir.join("out/my-run/metrics.json").is_file());
    let odd = text.replace("name = \"paper-case1-hover\"", "name = \"../up/there\"");
    std::fs::write(dir.join("odd.toml"), &odd).unwrap();
    assert_ok(&hexadob(dir, &["simulate", "odd.toml"]));
    assert!(dir.join("out/_up_there/metrics.json").is_file());
    assert!(!dir.join("up").exists());
}

#[test]
fn the_torque_entry_run_diverges_as_expected_and_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = shortened_preset(dir, "paper-case3-hover", 0.5);
    let torque = text
        .replace(
            "name = \"paper-case3-hover\"",
            &format!("name = \"{}\"", hexadob_study::TORQUE_RUN),
        )
        .replace("entry = \"input\"", "entry = \"torque\"");
    std::fs::write(dir.join("torque.toml"), &torque).unwrap();
    std::fs::write(
        dir.join("other.toml"),
        torque.replace("-torque-entry", "-mine"),
    )
    .unwrap();
    for args in [
        &["simulate", "torque.toml", "--out", "o"][..],
        &["bench", "torque.toml", "--repeat", "1"][..],
    ] {
        let out = hexadob(dir, args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(
            err.contains("the run diverged, as expected (eq. 13 read literally"),
            "{err}"
        );
        assert!(err.contains("diverged at t = "), "{err}");
    }
    // The same divergence of any other scenario is not labelled expected.
    let out = hexadob(dir, &["simulate", "other.toml", "--out", "o"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!stderr(&out).contains("as expected"), "{}", stderr(&out));
    assert!(!dir.join("o").exists());
}

#[test]
fn a_diverging_run_exits_1_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Table 2's LQR cannot stop a 5000 deg/s pitch rate before 89 deg.
    std::fs::write(
        dir.join("spin.toml"),
        "[controller]\nkind = \"lqr\"\n[simulation]\nduration_s = 0.5\n\
         initial_rate_deg_s = [0.0, 5000.0, 0.0]\n",
    )
    .unwrap();
    let out = hexadob(dir, &["simulate", "spin.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("simulation diverged at t = "),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("out").exists());
    assert!(hidden_entries(dir).is_empty());

    // An existing output stays as it was.
    std::fs::write(dir.join("ok.toml"), "[simulation]\nduration_s = 0.1\n").unwrap();
    assert_ok(&hexadob(dir, &["simulate", "ok.toml", "--out", "out"]));
    let before = std::fs::read(dir.join("out/metrics.json")).unwrap();
    let out = hexadob(dir, &["simulate", "spin.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(std::fs::read(dir.join("out/metrics.json")).unwrap(), before);
    assert!(hidden_entries(dir).is_empty());
    assert_eq!(hidden_entries(&dir.join("out")), [".hexadob-manifest.json"]);
}

#[test]
fn an_existing_output_is_replaced_only_on_success() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out_dir = dir.join("out");
    std::fs::write(dir.join("first.toml"), "[simulation]\nduration_s = 0.2\n").unwrap();
    assert_ok(&hexadob(dir, &["simulate", "first.toml", "--out", "out"]));
    assert_eq!(metrics(&out_dir)["steps"].as_u64(), Some(200));

    // Bad input: untouched.
    std::fs::write(dir.join("bad.toml"), "[simulation]\nduration_s = -1.0\n").unwrap();
    let out = hexadob(dir, &["simulate", "bad.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(metrics(&out_dir)["steps"].as_u64(), Some(200));

    // Success: the earlier run's files replaced.
    std::fs::write(dir.join("ok.toml"), "[simulation]\nduration_s = 0.1\n").unwrap();
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "out"]);
    assert_ok(&out);
    assert_eq!(metrics(&out_dir)["steps"].as_u64(), Some(100));
    assert!(hidden_entries(dir).is_empty());

    // A directory that is not simulate output, or a file, is never replaced.
    let precious = dir.join("precious");
    std::fs::create_dir(&precious).unwrap();
    std::fs::write(precious.join("thesis.tex"), "keep").unwrap();
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "precious"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("precious/thesis.tex was not written by hexadob"),
        "{}",
        stderr(&out)
    );
    assert!(precious.join("thesis.tex").exists());
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "ok.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(dir.join("ok.toml").is_file());

    // A nested output directory is created with its parents.
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "a/b/run"]);
    assert_ok(&out);
    assert!(dir.join("a/b/run/metrics.json").is_file());
}
