//! `hexadob bench`: closed-loop speed, as a table or one JSON object.

mod common;

use common::{hexadob, stderr};

/// Case 3 (observer, eq. 48 disturbance, V = 1.9 V^N) for 0.5 s.
const SHORT: &str = r#"
name = "short case 3"
[uncertainty]
input_gain_scale = [1.9, 1.9, 1.9]
[[disturbance.sine]]
amplitude = [70.0, 60.0, 5000.0]
frequency_rad_s = [1.2, 1.2, 0.5]
[controller]
kind = "lqr+dob"
[simulation]
duration_s = 0.5
"#;

#[test]
fn json_reports_positive_rates_for_the_best_repeat() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("short.toml"), SHORT).unwrap();
    let out = hexadob(
        dir.path(),
        &["bench", "short.toml", "--json", "--repeat", "2"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let num = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("no number {k}: {v}"))
    };
    assert!(num("steps_per_s") > 0.0 && num("steps_per_s").is_finite());
    assert!(num("realtime_factor") > 0.0 && num("realtime_factor").is_finite());
    assert!(num("wall_time_s") > 0.0);
    assert_eq!(v["steps"].as_u64(), Some(500));
    assert_eq!(v["scenario"].as_str(), Some("short case 3"));
    assert_eq!(v["repeats"].as_u64(), Some(2));
    // The rates are consistent with the reported time.
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(rel(num("steps_per_s") * num("wall_time_s"), 500.0) < 1e-9);
    assert!(rel(num("realtime_factor") * num("wall_time_s"), 0.5) < 1e-9);
    // Nothing is written.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn table_output_and_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("short.toml"), SHORT).unwrap();
    let out = hexadob(dir.path(), &["bench", "short.toml", "--repeat", "1"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("steps/s") && text.contains("realtime factor"),
        "{text}"
    );

    for args in [
        &["bench", "short.toml", "--repeat", "0"][..],
        &["bench", "missing.toml"][..],
        &["bench"][..],
        &["bench", "short.toml", "--preset", "paper-case1-hover"][..],
    ] {
        let out = hexadob(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn a_diverging_scenario_fails_with_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let diverging = "[controller]\nkind = \"lqr\"\n[simulation]\nduration_s = 0.5\n\
                     initial_rate_deg_s = [0.0, 5000.0, 0.0]\n";
    std::fs::write(dir.path().join("d.toml"), diverging).unwrap();
    let out = hexadob(dir.path(), &["bench", "d.toml", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("simulation diverged at t = "),
        "{}",
        stderr(&out)
    );
    assert!(out.stdout.is_empty());
}
