//! `hexadob airframe --px4-params FILE`: the real binary on PX4's quad-X
//! geometry, in text and JSON, and on files it must refuse.

use hexadob_sim::airframe::AirframeSettings;
use std::path::Path;

mod common;

use common::{hexadob, stderr, stdout};

// PX4-Autopilot's 4001_quad_x airframe script, geometry lines (its licence:
// crates/sim/tests/data/px4/README.md).
const QUAD_X: &str = include_str!("../../sim/tests/data/px4/4001_quad_x");

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn json_gives_six_rows_of_n_columns_in_px4_units_and_the_section_in_si() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "4001_quad_x", QUAD_X);
    let out = hexadob(
        dir.path(),
        &[
            "airframe",
            "--px4-params",
            "4001_quad_x",
            "--json",
            "--thrust-coeff-n-s2",
            "1e-5",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let e = doc["effectiveness"].as_array().unwrap();
    assert_eq!(e.len(), 6);
    assert!(e.iter().all(|row| row.as_array().unwrap().len() == 4));
    // Rotor 0 at (0.15, 0.15), CT 6.5, KM 0.05 (PX4's defaults):
    // roll −CT·y, pitch CT·x, yaw CT·KM, thrust z −CT.
    let col0: Vec<f64> = e.iter().map(|r| r[0].as_f64().unwrap()).collect();
    let want = [-6.5 * 0.15, 6.5 * 0.15, 6.5 * 0.05, 0.0, 0.0, -6.5];
    for (g, w) in col0.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{col0:?}");
    }
    assert_eq!(doc["rotor_count"], 4);
    assert_eq!(doc["format"], "airframe-script");
    // The section parses as [airframe] with SI thrust coefficients.
    let toml_text = doc["airframe_toml"].as_str().unwrap();
    #[derive(serde::Deserialize)]
    struct Doc {
        airframe: AirframeSettings,
    }
    let parsed: Doc = toml::from_str(toml_text).unwrap();
    parsed.airframe.validate().unwrap();
    assert_eq!(parsed.airframe.rotor.len(), 4);
    assert_eq!(parsed.airframe.rotor[2].thrust_coeff_n_s2, Some(1e-5));
    assert_eq!(parsed.airframe.rotor[2].moment_ratio_m, -0.05);
    assert_eq!(parsed.airframe.rotor[3].position_m, [-0.15, 0.15, 0.0]);
}

#[test]
fn text_shows_the_matrix_and_the_section_to_paste() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "quad.params", QUAD_X);
    let out = hexadob(dir.path(), &["airframe", "--px4-params", "quad.params"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("4 rotors (PX4 airframe script)"), "{text}");
    let roll = text
        .lines()
        .find(|l| l.trim_start().starts_with("roll_moment"))
        .unwrap();
    assert_eq!(roll.split_whitespace().count(), 5, "{roll}");
    assert!(roll.contains("-0.9750"), "{roll}");
    assert_eq!(text.matches("[[airframe.rotor]]").count(), 4, "{text}");
    assert!(!text.contains("thrust_coeff_n_s2 ="), "{text}");
}

#[test]
fn bad_input_exits_2_naming_the_line_or_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "bad",
        "param set CA_ROTOR_COUNT 4\nparam set CA_ROTOR1_PY left\n",
    );
    let cases: &[(&[&str], &str)] = &[
        (
            &["airframe", "--px4-params", "bad"],
            "line 2: CA_ROTOR1_PY: \"left\" is not a finite number",
        ),
        (
            &["airframe", "--px4-params", "missing"],
            "cannot read missing",
        ),
        (
            &["airframe", "--px4-params", "bad", "--thrust-coeff-n-s2=-1"],
            "--thrust-coeff-n-s2 must be positive",
        ),
        (&["airframe"], "--px4-params"),
    ];
    for (args, needle) in cases {
        let out = hexadob(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(stdout(&out).is_empty(), "{args:?}");
    }
}

#[test]
fn survivability_tells_the_alternating_hexa_from_the_octo_in_text_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = hexadob(dir.path(), &["airframe", "--survivability", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(doc["origin"], "preset hexa-x-550");
    assert_eq!(doc["speed_max_rad_s"], 4170.0);
    let layouts = doc["layouts"].as_array().unwrap();
    let find = |name: &str| {
        layouts
            .iter()
            .find(|l| l["airframe"] == name)
            .unwrap_or_else(|| panic!("{name} missing"))
    };
    // Hexa-X (PNPNPN): every single failure loses yaw, keeps roll and pitch.
    let hexa = find("hexa-x");
    assert!(hexa["intact"]["acai_with_yaw"].as_f64().unwrap() > 0.0);
    let failures = hexa["single_failures"].as_array().unwrap();
    assert_eq!(failures.len(), 6);
    for f in failures {
        assert!(f["acai_with_yaw"].as_f64().unwrap() <= 0.0, "{f}");
        assert!(f["acai_without_yaw"].as_f64().unwrap() > 0.0, "{f}");
    }
    // Octa-X keeps every axis after any single failure.
    for f in find("octa-x")["single_failures"].as_array().unwrap() {
        assert!(f["acai_with_yaw"].as_f64().unwrap() > 0.0, "{f}");
    }
    let out = hexadob(dir.path(), &["airframe", "--survivability"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("| hexa-x | "), "{text}");
    assert!(
        text.contains("| octa-x | ") && text.contains("| all | all |"),
        "{text}"
    );
    // Neither a file nor the table: refused.
    let out = hexadob(dir.path(), &["airframe"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}
