//! `hexadob design`: the LQR of a scenario and δ_G, run through the real binary.

use nalgebra::{SMatrix, Vector3};

mod common;

use common::hexadob;

fn matrix<const R: usize, const C: usize>(v: &serde_json::Value) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| v[i][j].as_f64().expect("number"))
}

#[test]
fn json_design_is_consistent_with_eq23_and_eq24() {
    let dir = tempfile::tempdir().unwrap();
    let out = hexadob(
        dir.path(),
        &["design", "--preset", "paper-case3-hover", "--json"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "k",
        "s",
        "closed_loop_poles",
        "care_relative_residual",
        "observer_bandwidth_rad_s",
        "delta_g",
    ] {
        assert!(j.get(key).is_some(), "missing key {key}");
    }
    let k: SMatrix<f64, 3, 9> = matrix(&j["k"]);
    let s: SMatrix<f64, 9, 9> = matrix(&j["s"]);
    let v: Vector3<f64> = Vector3::new(
        j["v_nominal"][0].as_f64().unwrap(),
        j["v_nominal"][1].as_f64().unwrap(),
        j["v_nominal"][2].as_f64().unwrap(),
    );
    // Eq. 23: K = r^-1 B^T S with B = [0; V^N; 0], r = 1000 I.
    let mut b = SMatrix::<f64, 9, 3>::zeros();
    for i in 0..3 {
        b[(3 + i, i)] = v[i];
    }
    let k23 = b.transpose() * s / 1000.0;
    for i in 0..3 {
        for c in 0..9 {
            let scale = k.row(i).amax();
            assert!(
                (k[(i, c)] - k23[(i, c)]).abs() <= 1e-9 * scale,
                "K[{i},{c}]"
            );
        }
    }
    assert!(j["care_relative_residual"].as_f64().unwrap() <= 1e-12);
    // Eq. 24: every reported pole is an eigenvalue of A - BK (det(A - BK - pI) ~ 0
    // is ill-scaled; check the smallest singular value of A - BK - pI instead).
    let mut a = SMatrix::<f64, 9, 9>::zeros();
    for i in 0..3 {
        a[(i, 3 + i)] = 1.0;
        a[(6 + i, i)] = 1.0;
    }
    let a_h = (a - b * k).map(|x| nalgebra::Complex::new(x, 0.0));
    let poles = j["closed_loop_poles"].as_array().unwrap();
    assert_eq!(poles.len(), 9);
    for p in poles {
        let p = nalgebra::Complex::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(p.re < 0.0);
        let m = a_h - SMatrix::<nalgebra::Complex<f64>, 9, 9>::identity() * p;
        // Bounded SVD (nalgebra's `singular_values` iterates without limit).
        let smin = nalgebra::SVD::try_new(m, false, false, f64::EPSILON, 10_000)
            .expect("the SVD converges")
            .singular_values
            .min();
        assert!(
            smin < 1e-6 * p.norm().max(1e-3),
            "pole {p}: smallest singular value {smin}"
        );
    }
    assert!(j["delta_g"].as_f64().unwrap() > 0.0);
}

#[test]
fn wider_observer_bandwidths_give_a_smaller_delta_g() {
    let dir = tempfile::tempdir().unwrap();
    let preset = hexadob(dir.path(), &["presets", "show", "paper-case3-hover"]);
    let text = String::from_utf8(preset.stdout).unwrap();
    let wide = text.replace(
        "observer_bandwidth_rad_s = [1.0, 2.0, 5.0]",
        "observer_bandwidth_rad_s = [4.0, 8.0, 20.0]",
    );
    assert_ne!(wide, text);
    std::fs::write(dir.path().join("narrow.toml"), &text).unwrap();
    std::fs::write(dir.path().join("wide.toml"), &wide).unwrap();
    let dg = |file: &str| {
        let out = hexadob(dir.path(), &["design", file, "--json"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        j["delta_g"].as_f64().unwrap()
    };
    assert!(dg("wide.toml") < dg("narrow.toml"));
}

#[test]
fn bad_design_input_exits_2_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("pid.toml"),
        "[controller]\nkind = \"pid\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("bad.toml"),
        "[controller]\nr_diag = [1.0, -1.0, 1.0]\n",
    )
    .unwrap();
    for (args, needle) in [
        (vec!["design", "pid.toml"], "pid"),
        (vec!["design", "bad.toml"], "controller.r_diag[1]"),
        (vec!["design", "missing.toml"], "missing.toml"),
        (
            vec!["design", "--preset", "no-such-preset"],
            "no-such-preset",
        ),
        (
            vec!["design", "--preset", "paper-case3-hover", "pid.toml"],
            "cannot be used",
        ),
    ] {
        let out = hexadob(dir.path(), &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn an_observer_too_fast_for_the_controller_rate_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let preset = hexadob(dir.path(), &["presets", "show", "paper-case3-hover"]);
    let text = String::from_utf8(preset.stdout).unwrap();
    // RK4 at 1 kHz: stable for g·h < 2.78 up to the flight code's longest step,
    // 4 ms, i.e. g < 695 rad/s.
    let fast = text.replace(
        "observer_bandwidth_rad_s = [1.0, 2.0, 5.0]",
        "observer_bandwidth_rad_s = [1.0, 700.0, 5.0]",
    );
    assert_ne!(fast, text);
    std::fs::write(dir.path().join("fast.toml"), &fast).unwrap();
    for args in [
        &["design", "fast.toml"][..],
        &["simulate", "fast.toml", "--out", "o"][..],
        &["bench", "fast.toml", "--repeat", "1"][..],
    ] {
        let out = hexadob(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        for needle in [
            "controller.observer_bandwidth_rad_s[1] = 700 rad/s is too high for the controller rate",
            "rk4",
            "g·h < 2.78",
            "g must be below 695 rad/s",
        ] {
            assert!(err.contains(needle), "{args:?}: {needle:?} not in {err}");
        }
    }
    assert!(!dir.path().join("o").exists());
}
