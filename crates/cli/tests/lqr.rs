//! `hexadob lqr --system FILE.json [--json]`, run through the real binary in a temporary
//! directory: numbers against closed forms, and the exit codes of bad input.

mod common;

use common::hexadob;
use std::path::Path;

fn write(dir: &Path, name: &str, content: &str) {
    std::fs::write(dir.join(name), content).expect("write system file");
}

fn json_run(dir: &Path, file: &str) -> serde_json::Value {
    let out = hexadob(dir, &["lqr", "--system", file, "--json"]);
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn double_integrator_matches_the_closed_form() {
    // ẍ = u, Q = diag(1, 2), R = 1 (CAREX 1.1): S = [[2, 1], [1, 2]], K = [1, 2],
    // closed loop s² + 2s + 1 (a double pole at −1).
    let dir = tempfile::tempdir().expect("temp dir");
    write(
        dir.path(),
        "di.json",
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 2]], "r": [[1]]}"#,
    );
    let j = json_run(dir.path(), "di.json");
    let s = [[2.0, 1.0], [1.0, 2.0]];
    for (i, row) in s.iter().enumerate() {
        for (k, &x) in row.iter().enumerate() {
            assert!(
                (num(&j["s"][i][k]) - x).abs() < 1e-13,
                "S[{i}][{k}] = {}",
                j["s"][i][k]
            );
        }
    }
    assert!((num(&j["k"][0][0]) - 1.0).abs() < 1e-13);
    assert!((num(&j["k"][0][1]) - 2.0).abs() < 1e-13);
    let poles = j["closed_loop_poles"].as_array().expect("list of poles");
    assert_eq!(poles.len(), 2);
    for p in poles {
        // A double root is computed to about √ε.
        assert!(
            (num(&p[0]) + 1.0).abs() < 1e-7 && num(&p[1]).abs() < 1e-7,
            "{p}"
        );
    }
    assert!(num(&j["relative_residual"]) < 1e-14);
    assert!(j["iterations"].as_u64().expect("an integer") >= 1);
}

#[test]
fn badly_scaled_scalar_matches_the_closed_form() {
    // ẋ = a·x + b·u: s = r(a + √(a² + b²q/r))/b², k = b·s/r, pole −√(a² + b²q/r).
    let (a, b, q, r) = (1.0f64, 2e-6f64, 700.0f64, 1000.0f64);
    let dir = tempfile::tempdir().expect("temp dir");
    write(
        dir.path(),
        "scalar.json",
        &format!(r#"{{"a": [[{a}]], "b": [[{b:e}]], "q": [[{q}]], "r": [[{r}]]}}"#),
    );
    let j = json_run(dir.path(), "scalar.json");
    let w = (a * a + b * b * q / r).sqrt();
    let s = r * (a + w) / (b * b);
    assert!((num(&j["s"][0][0]) - s).abs() < 1e-13 * s);
    assert!((num(&j["k"][0][0]) - b * s / r).abs() < 1e-13 * (b * s / r));
    assert!((num(&j["closed_loop_poles"][0][0]) + w).abs() < 1e-13 * w);
}

#[test]
fn table_output_is_readable() {
    let dir = tempfile::tempdir().expect("temp dir");
    write(
        dir.path(),
        "di.json",
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 2]], "r": [[1]]}"#,
    );
    let out = hexadob(dir.path(), &["lqr", "--system", "di.json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    for needle in [
        "S, stabilising solution",
        "K = R^-1 B'S",
        "closed-loop poles",
        "relative residual",
        "iterations",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    assert!(text.contains("2.000000e0"), "{text}");
}

fn bad(dir: &Path, file: &str, content: &str, expect: &str) {
    write(dir, file, content);
    let out = hexadob(dir, &["lqr", "--system", file]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{file}: stderr {err}");
    assert!(err.contains(expect), "{file}: expected {expect:?} in {err}");
    assert!(!err.contains("panicked"), "{file}: {err}");
    assert!(out.stdout.is_empty(), "{file}: nothing on stdout");
}

#[test]
fn bad_input_exits_with_code_2_and_says_why() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    bad(
        d,
        "unknown.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1]], "n": [[0]]}"#,
        "unknown field `n`",
    );
    bad(
        d,
        "ragged.json",
        r#"{"a": [[0, 1], [0, 0]], "b": [[0, 1], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
        "field \"b\": row 1 has 1 entries but row 0 has 2",
    );
    bad(
        d,
        "missing.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]]}"#,
        "missing field `r`",
    );
    bad(
        d,
        "syntax.json",
        r#"{"a": [[1]], "b": "#,
        "EOF while parsing",
    );
    bad(
        d,
        "shape.json",
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1], [2]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
        "matrix B is 3×1, but it must be 2×1",
    );
    bad(
        d,
        "unstabilisable.json",
        r#"{"a": [[1, 0], [0, -1]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
        "(A, B) is not stabilisable",
    );
    bad(
        d,
        "r.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[-1]]}"#,
        "matrix R must be positive definite",
    );
    bad(
        d,
        "empty.json",
        r#"{"a": [], "b": [], "q": [], "r": []}"#,
        "is empty",
    );
    // A file that does not exist.
    let out = hexadob(d, &["lqr", "--system", "nowhere.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read nowhere.json"));
}
