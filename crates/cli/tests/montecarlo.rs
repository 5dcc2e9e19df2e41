//! `hexadob montecarlo`: the files of a campaign, shards that rebuild the
//! unsharded rows, and clean refusal of bad settings.

use std::path::Path;
use std::process::Output;

mod common;

use common::{hexadob, stderr, stdout};

fn assert_ok(out: &Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        stdout(out),
        stderr(out)
    );
}

/// The dispersed case-3 preset shortened to 1 s, failing on an ultimate bound
/// above 0.003 deg so that some runs fail and some do not.
fn write_scenario(dir: &Path) {
    let out = hexadob(dir, &["presets", "show", "paper-case3-hover-dispersed"]);
    assert_ok(&out);
    let mut text = String::new();
    let mut section = String::new();
    for line in stdout(&out).lines() {
        if line.starts_with('[') {
            section = line.split(']').next().unwrap_or("").to_owned();
        }
        let key = line.split('=').next().unwrap_or("").trim();
        text += &match (section.as_str(), key) {
            ("[simulation", "duration_s") => "duration_s = 1.0\n".to_owned(),
            ("[failure", "max_ultimate_bound_deg") => "max_ultimate_bound_deg = 0.003\n".into(),
            _ => format!("{line}\n"),
        };
    }
    assert!(text.contains("duration_s = 1.0\n") && text.contains("= 0.003\n"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
}

const DISPERSED: [&str; 9] = [
    "uncertainty.vehicle.inertia[0]",
    "uncertainty.vehicle.inertia[1]",
    "uncertainty.vehicle.inertia[2]",
    "uncertainty.input_gain_scale[0]",
    "uncertainty.input_gain_scale[1]",
    "uncertainty.input_gain_scale[2]",
    "disturbance.sine[0].phase_rad[0]",
    "disturbance.sine[0].phase_rad[1]",
    "disturbance.sine[0].phase_rad[2]",
];

const RESULTS: [&str; 13] = [
    "ultimate_bound_phi_deg",
    "ultimate_bound_theta_deg",
    "ultimate_bound_psi_deg",
    "rms_err_phi_deg",
    "rms_err_theta_deg",
    "rms_err_psi_deg",
    "max_abs_err_phi_deg",
    "max_abs_err_theta_deg",
    "max_abs_err_psi_deg",
    "saturation_fraction",
    "failed",
    "diverged",
    "diverged_at_s",
];

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The data lines of runs.csv (after the header).
fn rows(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    text.lines().skip(1).map(str::to_owned).collect()
}

#[test]
fn a_campaign_writes_one_row_per_run_and_a_summary_that_agrees() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_scenario(dir);
    let out = hexadob(
        dir,
        &[
            "montecarlo",
            "s.toml",
            "--runs",
            "30",
            "--seed",
            "7",
            "--out",
            "mc",
        ],
    );
    assert_ok(&out);
    // Not a terminal: no progress bar, nothing on stderr; one summary line.
    assert_eq!(stderr(&out), "");
    assert_eq!(stdout(&out).lines().count(), 1, "{}", stdout(&out));
    let mc = dir.join("mc");
    for f in ["runs.csv", "summary.json", "scenario.toml"] {
        assert!(mc.join(f).is_file(), "{f}");
    }

    let mut reader = csv::Reader::from_path(mc.join("runs.csv")).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let mut expected = vec!["run_index", "seed"];
    expected.extend(DISPERSED);
    expected.extend(RESULTS);
    assert_eq!(header, expected);
    let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 30);
    let failed_col = header.iter().position(|h| h == "failed").unwrap();
    let mut failed = 0;
    for (k, r) in records.iter().enumerate() {
        assert_eq!(r[0].parse::<u64>().unwrap(), k as u64);
        let inertia: f64 = r[2].parse().unwrap();
        assert!((0.85..=1.15).contains(&inertia), "{inertia}");
        // A run fails when the ultimate bound of any axis exceeds the limit.
        let ub = (11..14)
            .map(|c| r[c].parse::<f64>().unwrap())
            .fold(f64::NEG_INFINITY, f64::max);
        let f = &r[failed_col];
        assert_eq!(f, if ub > 0.003 { "true" } else { "false" }, "run {k}");
        failed += u64::from(f == "true");
    }
    assert!(
        failed > 0 && failed < 30,
        "{failed} failed: the test needs both"
    );

    let s = summary(&mc);
    assert_eq!(s["runs"], 30);
    assert_eq!(s["failures"], failed);
    assert_eq!(s["diverged"], 0);
    assert_eq!(s["seed"], 7);
    assert_eq!(s["failure_probability"], failed as f64 / 30.0);
    let w = &s["failure_probability_wilson_95"];
    assert!(w["low"].as_f64().unwrap() < w["high"].as_f64().unwrap());
    assert_eq!(s["scenario_sha256"].as_str().unwrap().len(), 64);
    assert_eq!(s["hexadob_version"], env!("CARGO_PKG_VERSION"));
    let max_ub = records
        .iter()
        .map(|r| r[11].parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(s["metrics"]["ultimate_bound_phi_deg"]["max"], max_ub);
    assert_eq!(s["metrics"]["ultimate_bound_phi_deg"]["count"], 30);
    assert!(s["vehicle_steps_per_s"].as_f64().unwrap() > 0.0);
    assert_eq!(s["vehicle_steps"], 30 * 1000);
}

#[test]
fn shards_together_write_the_unsharded_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_scenario(dir);
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec!["montecarlo", "s.toml", "--runs", "11", "--seed", "5"];
        args.extend(extra);
        args.extend(["--out", out]);
        assert_ok(&hexadob(dir, &args));
    };
    run("all", &[]);
    run("a", &["--shard", "1/2"]);
    run("b", &["--shard", "2/2"]);
    let (a, b) = (rows(&dir.join("a")), rows(&dir.join("b")));
    assert_eq!((a.len(), b.len()), (6, 5));
    let mut merged: Vec<String> = a.into_iter().chain(b).collect();
    merged.sort_by_key(|l| l.split(',').next().unwrap().parse::<u64>().unwrap());
    assert_eq!(merged, rows(&dir.join("all")));
    let (sa, sb, s) = (
        summary(&dir.join("a")),
        summary(&dir.join("b")),
        summary(&dir.join("all")),
    );
    assert_eq!(sa["shard"]["index"], 1);
    assert_eq!(sb["shard"]["count"], 2);
    assert_eq!(sa["scenario_sha256"], s["scenario_sha256"]);
    assert_eq!(
        sa["failures"].as_u64().unwrap() + sb["failures"].as_u64().unwrap(),
        s["failures"].as_u64().unwrap()
    );
}

#[test]
fn bad_settings_exit_2_naming_the_flag_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_scenario(dir);
    for (extra, needles) in [
        (&["--runs", "0"][..], &["--runs", "1000000"][..]),
        (&["--runs", "1000001"], &["--runs", "1000001", "limit"]),
        (
            &["--runs", "4", "--shard", "3/2"],
            &["--shard", "index must be 1 to 2"],
        ),
        (&["--runs", "4", "--shard", "1/0"], &["--shard", "count"]),
        (&["--runs", "4", "--shard", "x"], &["--shard", "I/N"]),
    ] {
        let mut args = vec!["montecarlo", "s.toml"];
        args.extend(extra);
        args.extend(["--out", "mc"]);
        let out = hexadob(dir, &args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", stderr(&out));
        for n in needles {
            assert!(stderr(&out).contains(n), "{extra:?}: {}", stderr(&out));
        }
        assert!(!dir.join("mc").exists());
    }
    let entries: Vec<_> = std::fs::read_dir(dir).unwrap().collect();
    assert_eq!(entries.len(), 1, "only s.toml is left");
}
