//! `hexadob presets`: the built-in scenarios, listed and shown.

use hexadob_sim::Scenario;
use std::path::Path;
use std::process::Output;

mod common;

use common::{hexadob, stderr};

/// Every preset's name, from the crate that owns them.
fn preset_names() -> impl Iterator<Item = &'static str> {
    hexadob_study::PRESETS.iter().map(|p| p.name)
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).expect("stdout is UTF-8")
}

/// The preset's file in the repository.
fn preset_file(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../study/presets")
        .join(format!("{name}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn list_names_every_preset_with_its_description() {
    let dir = tempfile::tempdir().unwrap();
    for args in [&["presets"][..], &["presets", "list"][..]] {
        let out = hexadob(dir.path(), args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let text = stdout(&out);
        for name in preset_names() {
            let line = text
                .lines()
                .find(|l| l.split_whitespace().next() == Some(name))
                .unwrap_or_else(|| panic!("{name} not listed:\n{text}"));
            let description = Scenario::from_toml_str(&preset_file(name))
                .unwrap()
                .description;
            assert!(line.ends_with(&description), "{line}");
        }
    }
}

#[test]
fn show_prints_every_section_with_defaults_and_it_parses_back_as_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    for p in hexadob_study::PRESETS {
        let name = p.name;
        let out = hexadob(dir.path(), &["presets", "show", name]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let shown = stdout(&out);
        assert_eq!(shown, p.complete_text().unwrap(), "{name}");
        let file = preset_file(name);
        let leading_comments: Vec<&str> = file.lines().take_while(|l| l.starts_with('#')).collect();
        assert!(!leading_comments.is_empty(), "{name} has no comment lines");
        assert!(shown.lines().zip(&leading_comments).all(|(a, b)| a == *b));
        // Sections the preset file leaves to their defaults are written out.
        for section in [
            "[sensors]",
            "[failure]",
            "[simulation]",
            "[uncertainty.vehicle]",
        ] {
            assert!(
                shown.contains(&format!("\n{section}\n")),
                "{name}: {section}"
            );
        }
        let parsed = Scenario::from_toml_str(&shown).unwrap();
        assert_eq!(parsed, Scenario::from_toml_str(&file).unwrap());
        assert_eq!(parsed.name, name);
    }
}

#[test]
fn unknown_preset_is_bad_input_listing_the_known_names() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["presets", "show", "paper-case4-hover"][..],
        &["simulate", "--preset", "paper-case4-hover", "--out", "out"][..],
        &["bench", "--preset", "paper-case4-hover"][..],
    ] {
        let out = hexadob(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = stderr(&out);
        assert!(err.contains("paper-case4-hover"), "{err}");
        for name in preset_names() {
            assert!(err.contains(name), "{err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!dir.path().join("out").exists());
}
