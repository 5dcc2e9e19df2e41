//! Helpers shared by the CLI tests that run the real binary in a temp folder.
// Each test file uses its own subset.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `hexadob` binary in `cwd` with `args`.
pub fn hexadob(cwd: &Path, args: &[&str]) -> Output {
    hexadob_env(cwd, args, &[])
}

/// Runs the `hexadob` binary in `cwd` with `args` and the extra environment variables `env`.
pub fn hexadob_env(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hexadob"))
        .current_dir(cwd)
        .args(args)
        .envs(env.iter().copied())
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
