//! Helpers shared by the CLI tests that run the real binary in a temp folder.
// Each test file uses its own subset.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `hexadob` binary in `cwd` with `args`.
pub fn hexadob(cwd: &Path, args: &[&str]) -> Output {
    hexadob_env(cwd, args, &[])
}

/// The variables a campaign takes its shard from when `--shard` is absent.
pub const SHARD_VARS: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_STEP",
    "JOB_COMPLETION_INDEX",
];

/// Runs the `hexadob` binary in `cwd` with `args` and the extra environment
/// variables `env`, and none of [`SHARD_VARS`] but those in `env` (so that
/// the tests mean the same inside a Slurm or Kubernetes job).
pub fn hexadob_env(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_hexadob"));
    for var in SHARD_VARS {
        command.env_remove(var);
    }
    command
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

/// Asserts that the run exited with `code`, showing its output otherwise.
pub fn assert_code(out: &Output, code: i32) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout:\n{}\nstderr:\n{}",
        stdout(out),
        stderr(out)
    );
}

/// Asserts that the run succeeded (exit 0), showing its output otherwise.
pub fn assert_ok(out: &Output) {
    assert_code(out, 0);
}

/// A temporary folder with `s.toml` written into it by `write_scenario`.
pub fn folder_with(write_scenario: fn(&Path)) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    write_scenario(tmp.path());
    tmp
}

/// Runs `hexadob montecarlo s.toml --runs RUNS [extra…] --out OUT` in `dir`.
pub fn montecarlo(dir: &Path, runs: &str, extra: &[&str], out: &str) -> Output {
    let mut args = vec!["montecarlo", "s.toml", "--runs", runs];
    args.extend(extra);
    args.extend(["--out", out]);
    hexadob(dir, &args)
}
