//! Helpers shared by the CLI tests that run the real binary in a temp folder.
// Each test file uses its own subset.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `hexadob` binary in `cwd` with `args`.
pub fn hexadob(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hexadob"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("cannot run hexadob")
}

/// Standard output as text (invalid UTF-8 replaced).
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Standard error as text (invalid UTF-8 replaced).
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
