//! The Slurm path of a Monte Carlo campaign, for real: `examples/slurm/`'s
//! array script submitted with `sbatch --array=1-4 --wait`, its merge step
//! submitted after it, and the merged folder compared with the unsharded
//! run's, bit for bit.
//!
//! It needs a running Slurm cluster whose clients find their configuration
//! (`SLURM_CONF`): `.ci/run` starts a one-node cluster (`.ci/slurm-cluster`)
//! and sets `HEXADOB_SLURM_TEST=1`. Without it the test says "skipped: needs
//! Slurm" on stderr and passes.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{hexadob, stderr, stdout};

/// Longest wait for the array (s); a campaign of 16 short runs takes seconds.
const ARRAY_TIMEOUT_S: u32 = 300;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/slurm")
}

/// `sbatch --wait ARGS` in `dir`, at most `timeout_s`; on a timeout the job is
/// cancelled.
fn sbatch_wait(dir: &Path, args: &[&str], timeout_s: u32) -> Output {
    let out = Command::new("timeout")
        .arg(timeout_s.to_string())
        .arg("sbatch")
        .arg("--wait")
        .args(args)
        .current_dir(dir)
        .env("HEXADOB", env!("CARGO_BIN_EXE_hexadob"))
        .output()
        .expect("cannot run sbatch (is Slurm installed?)");
    if out.status.code() == Some(124) {
        // "Submitted batch job N"
        if let Some(id) = stdout(&out).split_whitespace().last() {
            let _ = Command::new("scancel").arg(id).status();
        }
    }
    out
}

/// The Slurm output files of `dir`, for a failure's message.
fn job_logs(dir: &Path) -> String {
    let mut text = String::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".out") {
            text += &format!(
                "--- {name}\n{}",
                std::fs::read_to_string(entry.path()).unwrap_or_default()
            );
        }
    }
    text
}

fn summary_without_wall_time(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut s: serde_json::Value = serde_json::from_str(&text).unwrap();
    let map = s.as_object_mut().unwrap();
    assert!(map.remove("wall_time_s").is_some());
    assert!(map.remove("vehicle_steps_per_s").is_some());
    s
}

#[test]
fn a_slurm_array_and_its_merge_give_the_unsharded_campaign_bit_for_bit() {
    if std::env::var("HEXADOB_SLURM_TEST").as_deref() != Ok("1") {
        // Straight to the process's stderr, past the test harness's capture.
        let _ = writeln!(
            std::io::stderr(),
            "skipped: needs Slurm (.ci/run starts a one-node cluster and sets HEXADOB_SLURM_TEST=1)"
        );
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let shown = hexadob(dir, &["presets", "show", "paper-case3-hover-dispersed"]);
    assert_eq!(shown.status.code(), Some(0), "{}", stderr(&shown));
    std::fs::write(dir.join("s.toml"), &shown.stdout).unwrap();

    let campaign = examples().join("campaign.sbatch");
    let out = sbatch_wait(
        dir,
        &[
            "--array=1-4",
            campaign.to_str().unwrap(),
            "s.toml",
            "16",
            "9",
            "mc",
        ],
        ARRAY_TIMEOUT_S,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "the array failed or timed out:\n{}{}\n{}",
        stdout(&out),
        stderr(&out),
        job_logs(dir)
    );
    for i in 1..=4u64 {
        let s = summary_without_wall_time(&dir.join(format!("mc/shard-{i}")));
        assert_eq!(s["shard"]["index"], i, "{}", job_logs(dir));
        assert_eq!(s["shard"]["count"], 4);
        assert_eq!(s["runs"], 4);
    }
    let merge = examples().join("merge.sbatch");
    let out = sbatch_wait(dir, &[merge.to_str().unwrap(), "mc"], ARRAY_TIMEOUT_S);
    assert_eq!(
        out.status.code(),
        Some(0),
        "the merge failed or timed out:\n{}{}\n{}",
        stdout(&out),
        stderr(&out),
        job_logs(dir)
    );

    let whole = hexadob(
        dir,
        &[
            "montecarlo",
            "s.toml",
            "--runs",
            "16",
            "--seed",
            "9",
            "--out",
            "all",
        ],
    );
    assert_eq!(whole.status.code(), Some(0), "{}", stderr(&whole));
    let (merged, all) = (dir.join("mc/merged"), dir.join("all"));
    for f in ["runs.parquet", "runs.csv", "scenario.toml", "report.html"] {
        let same = std::fs::read(merged.join(f)).unwrap() == std::fs::read(all.join(f)).unwrap();
        assert!(
            same,
            "{f} of the Slurm run differs from the unsharded run's"
        );
    }
    assert_eq!(
        summary_without_wall_time(&merged),
        summary_without_wall_time(&all)
    );
}
