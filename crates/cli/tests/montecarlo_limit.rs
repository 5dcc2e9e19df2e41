//! `hexadob montecarlo ... --find-limit FIELD --target-failure P`: the
//! search's files and line, and clean refusal of bad fields and targets.

use std::path::Path;

mod common;

use common::{folder_with, hexadob, montecarlo, stderr, stdout};

/// Case-3 hover shortened to 0.4 s (bound from 0.2 s), failing on an
/// ultimate bound above 0.01 deg.
fn write_scenario(dir: &Path) {
    let preset = include_str!("../../study/presets/paper-case3-hover.toml");
    assert!(preset.contains("duration_s = 30.0\n") && !preset.contains("[failure]"));
    let text = preset.replace(
        "duration_s = 30.0\n",
        "duration_s = 0.4\nsettle_time_s = 0.2\n",
    ) + "\n[failure]\nmax_ultimate_bound_deg = 0.01\nmax_saturation_percent = inf\n";
    std::fs::write(dir.join("s.toml"), text).unwrap();
}

#[test]
fn a_search_writes_limit_json_whose_bracket_straddles_the_target() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let limit = ["--find-limit", "disturbance.sine[0].amplitude"];
    let out = montecarlo(
        dir,
        "3",
        &[&limit[..], &["--target-failure", "0.5"]].concat(),
        "lim",
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let line = stdout(&out);
    assert!(
        line.contains(
            "disturbance.sine[0].amplitude: the failure rate crosses 0.5 between multiplier"
        ) && line.contains("limit.json, scenario.toml"),
        "{line}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lim/limit.json")).unwrap())
            .unwrap();
    assert_eq!(json["field"], "disturbance.sine[0].amplitude");
    assert_eq!(json["x"], "multiplier");
    assert_eq!(json["target_failure"], 0.5);
    assert_eq!(json["outcome"]["found"], "bracketed");
    let (safe, failing) = (&json["outcome"]["safe"], &json["outcome"]["failing"]);
    assert!(safe["failure_probability"].as_f64().unwrap() < 0.5);
    assert!(failing["failure_probability"].as_f64().unwrap() >= 0.5);
    let (s, f) = (safe["x"].as_f64().unwrap(), failing["x"].as_f64().unwrap());
    assert!(s < f && f - s <= 1e-3 * f, "{s} {f}");
    let evaluations = json["evaluations"].as_array().unwrap();
    assert_eq!(evaluations[0]["x"], 1.0);
    assert_eq!(
        json["total_runs"].as_u64().unwrap(),
        3 * evaluations.len() as u64
    );
    for e in evaluations {
        let w = &e["failure_probability_wilson_95"];
        assert!(w["low"].as_f64().unwrap() <= w["high"].as_f64().unwrap());
    }
    assert!(dir.join("lim/scenario.toml").is_file());
    assert!(!dir.join("lim/runs.csv").exists());
}

#[test]
fn bad_fields_and_targets_exit_2_naming_them_and_write_nothing() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    for (extra, needle) in [
        (
            &["--find-limit", "name", "--target-failure", "0.1"][..],
            "limit field \"name\" is a string, not a number",
        ),
        (
            &["--find-limit", "sensors.nope", "--target-failure", "0.1"][..],
            "limit field \"sensors.nope\" cannot be resolved",
        ),
        (
            &["--find-limit", "sensors.seed", "--target-failure", "0.1"][..],
            "is a seed",
        ),
        (
            &[
                "--find-limit",
                "disturbance.sine[0].amplitude",
                "--target-failure",
                "1.5",
            ][..],
            "--target-failure: must lie strictly between 0 and 1, got 1.5",
        ),
        (
            &[
                "--find-limit",
                "disturbance.sine[0].amplitude",
                "--target-failure",
                "0",
            ][..],
            "--target-failure: must lie strictly between 0 and 1, got 0",
        ),
        (
            &["--find-limit", "disturbance.sine[0].amplitude"][..],
            "--target-failure",
        ),
        (
            &[
                "--find-limit",
                "sensors.delay_samples",
                "--target-failure",
                "0.1",
                "--limit-range",
                "0.5:2",
            ][..],
            "--limit-range",
        ),
    ] {
        let mut args = vec!["montecarlo", "s.toml", "--runs", "2", "--out", "bad"];
        args.extend_from_slice(extra);
        let out = hexadob(dir, &args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{extra:?}: {}", stderr(&out));
        assert!(!dir.join("bad").exists(), "{extra:?}");
    }
}
