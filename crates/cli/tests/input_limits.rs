//! Input files are read with a size cap (real binary, temp folders): an
//! endless device or a huge file is refused at the cap with the limit in the
//! message, never read until memory runs out.
//!
//! Each run is started under `prlimit --as` (4 GiB of address space) where
//! that tool exists, so a regression fails the test instead of exhausting
//! the machine's memory.

mod common;

use common::stderr;
use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary in `cwd` with `args`, under a 4 GiB address-space limit
/// when `prlimit` is available.
fn hexadob_capped(cwd: &Path, args: &[&str]) -> Output {
    let bin = env!("CARGO_BIN_EXE_hexadob");
    let limited = Command::new("prlimit")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let mut cmd = if limited {
        let mut c = Command::new("prlimit");
        c.arg(format!("--as={}", 4u64 << 30)).arg(bin);
        c
    } else {
        Command::new(bin)
    };
    cmd.current_dir(cwd)
        .args(args)
        .output()
        .expect("cannot run hexadob")
}

fn assert_refused(out: &Output, needles: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "missing {n:?} in:\n{err}");
    }
    assert!(err.len() < 2000, "{} bytes of stderr", err.len());
}

/// A sparse file of `bytes` (no disk space used).
fn sparse(path: &Path, bytes: u64) {
    std::fs::File::create(path).unwrap().set_len(bytes).unwrap();
}

#[test]
fn endless_or_huge_inputs_are_refused_at_the_cap() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    sparse(&dir.join("huge.toml"), 1 << 30);
    sparse(&dir.join("huge.json"), 1 << 30);
    let zero = "/dev/zero";
    let toml_cases: Vec<Vec<&str>> = vec![
        vec!["simulate", "huge.toml", "--out", "o"],
        vec!["bench", "huge.toml"],
        vec!["design", "huge.toml"],
        vec!["simulate", zero, "--out", "o"],
        vec!["bench", zero],
        vec!["design", zero],
    ];
    for args in &toml_cases {
        let out = hexadob_capped(dir, args);
        assert_refused(&out, &["larger than the 1 MiB limit"]);
    }
    for file in ["huge.json", zero] {
        let out = hexadob_capped(dir, &["lqr", "--system", file]);
        assert_refused(&out, &[file, "larger than the 16 MiB limit"]);
    }
    assert!(!dir.join("o").exists());
}

#[test]
fn series_files_are_capped_per_file_and_over_all_entries() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let entries = |file: &str, n: usize| {
        let mut text = String::new();
        for _ in 0..n {
            text.push_str(&format!("[[disturbance.series]]\nfile = \"{file}\"\n"));
        }
        text + "[simulation]\nduration_s = 0.01\n"
    };

    // One 89 MB file named 30 times: refused at the first entry.
    sparse(&dir.join("big.csv"), 89_000_000);
    std::fs::write(dir.join("big.toml"), entries("big.csv", 30)).unwrap();
    let out = hexadob_capped(dir, &["simulate", "big.toml", "--out", "o"]);
    assert_refused(
        &out,
        &[
            "disturbance.series[0].file",
            "big.csv",
            "larger than the 64 MiB limit",
        ],
    );

    // A 5 MB file is fine once, but 30 entries of it pass the total.
    let mut csv = String::from("t_s,w_phi,w_theta,w_psi\n");
    let mut k = 0u64;
    while csv.len() < 5_000_000 {
        csv.push_str(&format!("{}.000,0.125,-0.25,0.5\n", k));
        k += 1;
    }
    std::fs::write(dir.join("mid.csv"), &csv).unwrap();
    std::fs::write(dir.join("mid.toml"), entries("mid.csv", 30)).unwrap();
    let out = hexadob_capped(dir, &["simulate", "mid.toml", "--out", "o"]);
    assert_refused(
        &out,
        &[
            "disturbance.series[26].file",
            "more than the 128 MiB limit for all series of a scenario",
        ],
    );
    assert!(!dir.join("o").exists());

    // Three entries of it run, with one copy in the run folder.
    std::fs::write(dir.join("ok.toml"), entries("mid.csv", 3)).unwrap();
    let out = hexadob_capped(dir, &["simulate", "ok.toml", "--out", "o"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let copies: Vec<_> = std::fs::read_dir(dir.join("o/series")).unwrap().collect();
    assert_eq!(copies.len(), 1);
    assert_eq!(
        std::fs::read(dir.join("o/series/mid.csv")).unwrap(),
        csv.as_bytes()
    );
}
