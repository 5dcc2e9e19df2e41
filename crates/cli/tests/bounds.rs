//! The real binary on inputs that used to hang, panic, exhaust memory or give silently wrong
//! results, and on messages that used to run to megabytes: each must end, in bounded time,
//! with a true message and exit code 0, 1 or 2 (never 101).
//!
//! Commands that once hung run under a deadline: the child is killed and the test fails if
//! it has not exited by then. (A hang check, not a speed assertion: the deadline is many
//! times what the command takes.)

mod common;

use std::io::Read as _;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs the binary in `cwd` with `args`; kills it and fails if it runs past `deadline`.
fn run_with_deadline(cwd: &Path, args: &[&str], deadline: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexadob"))
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot run hexadob");
    // Drain the pipes while waiting, so that a chatty child cannot block on them.
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let out_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let err_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "hexadob {} did not finish within {} s: killed",
                args.join(" "),
                deadline.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Output {
        status,
        stdout: out_reader.join().expect("stdout reader"),
        stderr: err_reader.join().expect("stderr reader"),
    }
}

/// A deadline far beyond what the commands take (a debug build on a loaded machine).
const DEADLINE: Duration = Duration::from_secs(300);

fn preset_text(dir: &Path, name: &str) -> String {
    let out = common::hexadob(dir, &["presets", "show", name]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    common::stdout(&out)
}

/// The preset with `from` replaced by `to` (which must occur).
fn edited(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the preset");
    text.replacen(from, to, 1)
}

fn expect(out: &Output, code: i32, needle: &str) -> String {
    let err = common::stderr(out);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    assert!(err.contains(needle), "expected {needle:?} in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

// ---------------------------------------------------------------------------
// Hangs

#[test]
fn a_huge_pid_bandwidth_is_refused_by_simulate_and_bench_instead_of_hanging() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    let text = edited(&base, "kind = \"lqr+dob\"", "kind = \"pid\"");
    let text = edited(
        &text,
        "pid_bandwidth_rad_s = [4.0, 4.0, 2.0]",
        "pid_bandwidth_rad_s = [1e101, 4.0, 2.0]",
    );
    std::fs::write(dir.path().join("pid.toml"), text).unwrap();
    for args in [
        &["simulate", "pid.toml", "--out", "o"][..],
        &["bench", "pid.toml", "--repeat", "1"][..],
    ] {
        let out = run_with_deadline(dir.path(), args, DEADLINE);
        let err = expect(&out, 2, "controller.pid_bandwidth_rad_s[0]");
        assert!(err.contains("Nyquist"), "{err}");
        assert!(err.contains("1e101"), "{err}");
    }
    assert!(!dir.path().join("o").exists());
}

#[test]
fn a_vanishing_observer_bandwidth_is_refused_by_design_instead_of_hanging() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    for g in ["1e-16", "1e-300"] {
        let text = edited(
            &base,
            "observer_bandwidth_rad_s = [1.0, 2.0, 5.0]",
            &format!("observer_bandwidth_rad_s = [{g}, 2.0, 5.0]"),
        );
        std::fs::write(dir.path().join("g.toml"), text).unwrap();
        let out = run_with_deadline(dir.path(), &["design", "g.toml"], DEADLINE);
        let err = expect(&out, 2, "too stiff for the L1 norm");
        assert!(err.contains("controller.observer_bandwidth_rad_s"), "{err}");
    }
}

// ---------------------------------------------------------------------------
// Panics and true messages of `lqr`

fn lqr(dir: &Path, name: &str, json: &str) -> Output {
    std::fs::write(dir.join(name), json).unwrap();
    run_with_deadline(dir, &["lqr", "--system", name, "--json"], DEADLINE)
}

fn lqr_s00(out: &Output) -> f64 {
    assert!(out.status.success(), "{}", common::stderr(out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    v["s"][0][0].as_f64().expect("a number")
}

#[test]
fn lqr_solves_or_refuses_extreme_scalings_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // R = 1e-308 (cheap control): s = √(q·r)/b·… = 1e-154, representable: solved.
    let s = lqr_s00(&lqr(
        d,
        "cheap.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1e-308]]}"#,
    ));
    assert!((s / 1e-154 - 1.0).abs() < 1e-12, "{s:e}");
    // R = 1e150 (expensive control) of a stabilisable model: solved, s = 2e150.
    let s = lqr_s00(&lqr(
        d,
        "expensive.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1e150]]}"#,
    ));
    assert!((s / 2e150 - 1.0).abs() < 1e-12, "{s:e}");
    // The whole system scaled by 1e300: the solution of the unscaled one.
    let plain = lqr_s00(&lqr(
        d,
        "plain.json",
        r#"{"a": [[1, 1], [0, 1]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
    ));
    let big = lqr_s00(&lqr(
        d,
        "big.json",
        r#"{"a": [[1e300, 1e300], [0, 1e300]], "b": [[0], [1e300]], "q": [[1e300, 0], [0, 1e300]], "r": [[1e300]]}"#,
    ));
    assert!((big / plain - 1.0).abs() < 1e-12, "{big} vs {plain}");
    // A = 1e150 with B = 1e-150: s ≈ 2e450 is not a double. Out of range, not "unstabilisable".
    let out = lqr(
        d,
        "range.json",
        r#"{"a": [[1e150]], "b": [[1e-150]], "q": [[1]], "r": [[1]]}"#,
    );
    let err = expect(&out, 2, "numerically representable range");
    assert!(!err.contains("not stabilisable"), "{err}");
    assert!(err.len() < 600, "{err}");
}

#[test]
fn lqr_never_panics_over_a_grid_of_extreme_scalings() {
    let dir = tempfile::tempdir().unwrap();
    let exps = [-308, -150, 0, 150, 300];
    let mut cases = 0;
    for ea in exps {
        for eb in exps {
            for er in [-308, 0, 300] {
                let json = format!(
                    r#"{{"a": [[1e{ea}, 1e{ea}], [0, -1e{ea}]], "b": [[0], [1e{eb}]], "q": [[1, 0], [0, 1]], "r": [[1e{er}]]}}"#
                );
                let out = lqr(dir.path(), "x.json", &json);
                let code = out.status.code();
                assert!(
                    code == Some(0) || code == Some(2),
                    "{json}: exit {code:?}: {}",
                    common::stderr(&out)
                );
                assert!(!common::stderr(&out).contains("panicked"), "{json}");
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 75);
}

#[test]
fn lqr_refuses_more_states_than_its_limit_with_the_limit_in_the_message() {
    let dir = tempfile::tempdir().unwrap();
    let n = 101;
    let eye = |k: usize, s: f64| -> String {
        let rows: Vec<String> = (0..k)
            .map(|i| {
                let row: Vec<String> = (0..k)
                    .map(|j| if i == j { format!("{s}") } else { "0".into() })
                    .collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        format!("[{}]", rows.join(", "))
    };
    let b: Vec<String> = (0..n).map(|_| "[1]".to_owned()).collect();
    let json = format!(
        r#"{{"a": {}, "b": [{}], "q": {}, "r": [[1]]}}"#,
        eye(n, -1.0),
        b.join(", "),
        eye(n, 1.0)
    );
    let out = lqr(dir.path(), "big.json", &json);
    let err = expect(&out, 2, "has 101 rows");
    assert!(err.contains("at most 100"), "{err}");
}

// ---------------------------------------------------------------------------
// Memory: streamed time series, bounded figures, table budget

#[test]
fn a_run_longer_than_the_figure_buffer_streams_every_row_and_reduces_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    // 70 s at 1 kHz: 70 000 rows, more than the figures keep as they are.
    let text = edited(&base, "duration_s = 30.0", "duration_s = 70.0");
    std::fs::write(dir.path().join("long.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "long.toml", "--out", "o"],
        DEADLINE,
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = common::stdout(&out);
    assert!(
        stdout.contains("(70000 rows in timeseries.csv)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("lowest, highest and last sample"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.path().join("o/timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 70_001);
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|f| f.parse().unwrap())
        .collect();
    assert!((last[0] - 69.999).abs() < 1e-9, "{}", last[0]);
    for stem in ["attitude", "errors", "inputs", "disturbance"] {
        let svg = std::fs::read_to_string(dir.path().join(format!("o/{stem}.svg"))).unwrap();
        assert!(svg.contains("<polyline"), "{stem}.svg has no trace");
    }
}

#[test]
fn gust_tables_beyond_the_memory_budget_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case1-hover");
    // Two gusts of 6.25·10⁶ samples per axis over 1 s: 300 MB of tables.
    let gust = "[[disturbance.gust]]\nstd_dev = [1.0, 1.0, 1.0]\ncorrelation_time_s = [1.0, 1.0, 1.0]\nsample_period_s = 1.6e-7\n";
    let text = edited(&base, "duration_s = 30.0", "duration_s = 1.0");
    let text = edited(&text, "gust = []\n", "");
    let text = format!("{text}\n{gust}seed = 1\n\n{gust}seed = 2\n");
    std::fs::write(dir.path().join("gusty.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "gusty.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 2, "above the budget of 256 MiB");
    assert!(err.contains("MiB"), "{err}");
    assert!(!dir.path().join("o").exists());
}

// ---------------------------------------------------------------------------
// Silent wrong results

#[test]
fn array_fields_with_extra_entries_are_refused_with_their_lengths() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    for (from, to, msg) in [
        (
            "q_diag = [700.0, 700.0, 700.0, 1.0, 1.0, 1.0, 0.002, 0.002, 15.0]",
            "q_diag = [700.0, 700.0, 700.0, 1.0, 1.0, 1.0, 0.002, 0.002, 15.0, 1.0, 2.0, 3.0]",
            "controller.q_diag: expected exactly 9 entries, got 12",
        ),
        (
            "r_diag = [1000.0, 1000.0, 1000.0]",
            "r_diag = [1000.0, 1000.0, 1000.0, 1.0]",
            "controller.r_diag: expected exactly 3 entries, got 4",
        ),
    ] {
        std::fs::write(dir.path().join("a.toml"), edited(&base, from, to)).unwrap();
        for args in [
            &["simulate", "a.toml", "--out", "o"][..],
            &["design", "a.toml"][..],
        ] {
            let out = run_with_deadline(dir.path(), args, DEADLINE);
            expect(&out, 2, msg);
        }
    }
}

#[test]
fn a_run_whose_samples_the_controller_rejects_fails_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    // Every measured roll rate beyond the controller's 100 rad/s envelope.
    let text = edited(
        &base,
        "gyro_bias_rad_s = [0.0, 0.0, 0.0]",
        "gyro_bias_rad_s = [150.0, 0.0, 0.0]",
    );
    std::fs::write(dir.path().join("biased.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "biased.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 1, "the controller rejected");
    assert!(
        err.contains("outside the controller's input envelope"),
        "{err}"
    );
    assert!(!dir.path().join("o").exists(), "no output for a failed run");
    // A hover collective that overflows is bad input, refused before the run.
    let text = edited(&base, "mass_kg = 1.52", "mass_kg = 1e308");
    std::fs::write(dir.path().join("heavy.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "heavy.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 2, "vehicle.mass_kg gives a hover collective");
    assert!(err.len() < 400, "a short message: {err}");
}

#[test]
fn a_settle_time_at_the_end_of_the_run_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    for settle in ["0.9995", "1.0"] {
        let text = edited(
            &base,
            "duration_s = 30.0",
            &format!("duration_s = 1.0\nsettle_time_s = {settle}"),
        );
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let out = run_with_deadline(dir.path(), &["simulate", "s.toml", "--out", "o"], DEADLINE);
        expect(&out, 2, "simulation.settle_time_s must lie in [0, 0.999]");
    }
}

// ---------------------------------------------------------------------------
// Messages

#[test]
fn negative_numbers_reach_validation() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["reproduce", "--duration-s", "-1", "--out", "o"],
        DEADLINE,
    );
    let err = expect(
        &out,
        2,
        "--duration-s -1: must be a positive number of seconds",
    );
    assert!(!err.contains("unexpected argument"), "{err}");
    let out = run_with_deadline(
        dir.path(),
        &["bench", "--preset", "paper-case1-hover", "--repeat", "-3"],
        DEADLINE,
    );
    expect(&out, 2, "-3 is not in 1..=1000");
}

#[test]
fn a_line_of_nearly_a_megabyte_gives_a_short_message() {
    let dir = tempfile::tempdir().unwrap();
    // Just under the 1 MiB cap on scenario files, so the parser sees it.
    let text = format!("name = \"{}\"\nunknown_key = 1\n", "x".repeat(1_000_000));
    std::fs::write(dir.path().join("huge.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "huge.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 2, "unknown field `unknown_key`");
    assert!(err.len() < 4000, "{} bytes of stderr", err.len());
    // A value of the line itself is quoted shortened.
    let text = format!("[controller]\nkind = \"{}\"\n", "y".repeat(1_000_000));
    std::fs::write(dir.path().join("kind.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "kind.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 2, "bytes omitted");
    assert!(err.len() < 4000, "{} bytes of stderr", err.len());
    // Beyond the cap the file is not read at all.
    let text = format!("name = \"{}\"\n", "z".repeat(20_000_000));
    std::fs::write(dir.path().join("over.toml"), text).unwrap();
    let out = run_with_deadline(
        dir.path(),
        &["simulate", "over.toml", "--out", "o"],
        DEADLINE,
    );
    let err = expect(&out, 2, "larger than the 1 MiB limit");
    assert!(err.len() < 4000, "{} bytes of stderr", err.len());
}

#[test]
fn numbers_in_messages_have_a_few_significant_digits() {
    let dir = tempfile::tempdir().unwrap();
    let base = preset_text(dir.path(), "paper-case3-hover");
    let text = edited(&base, "mass_kg = 1.52", "mass_kg = -1e300");
    std::fs::write(dir.path().join("m.toml"), text).unwrap();
    let out = run_with_deadline(dir.path(), &["simulate", "m.toml", "--out", "o"], DEADLINE);
    let err = expect(
        &out,
        2,
        "vehicle.mass_kg must be positive and finite, got -1e300",
    );
    assert!(err.len() < 300, "{err}");
    // An R whose eigenvalues overflow a plain eigen solver: finite numbers, no NaN.
    let out = lqr(
        dir.path(),
        "r.json",
        r#"{"a": [[1, 0], [0, 1]], "b": [[1, 0], [0, 1]], "q": [[1, 0], [0, 1]], "r": [[1e308, 1.7e308], [1.7e308, 1e308]]}"#,
    );
    let err = expect(&out, 2, "matrix R must be positive definite");
    assert!(
        !err.contains("NaN") && !err.contains("not a number"),
        "{err}"
    );
    assert!(err.len() < 300, "{err}");
}
