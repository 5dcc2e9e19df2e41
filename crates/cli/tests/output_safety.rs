//! The output-folder contract of every command that writes (`simulate`,
//! `reproduce`), run on the real binary in temp folders: a command replaces
//! only the files it wrote (its manifest lists them), refuses any other
//! content unless `--force` (which keeps it), checks `--out` before the run,
//! leaves nothing behind when interrupted or killed, writes a
//! `scenario.toml` that reruns as it is, and tells the truth when its
//! summary cannot be printed.

#![cfg(unix)]

mod common;

use common::{assert_code, hexadob, stderr};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const MANIFEST: &str = ".hexadob-manifest.json";

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// A scenario of `duration_s` with the default controller.
fn scenario(dir: &Path, name: &str, duration_s: f64) {
    write(
        &dir.join(name),
        &format!("[simulation]\nduration_s = {duration_s:?}\n"),
    );
}

/// Every file under `dir` (hidden ones too) with its content.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(dir: &Path, prefix: &str, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let rel = format!("{prefix}{}", e.file_name().to_string_lossy());
            if e.file_type().unwrap().is_dir() {
                out.insert(format!("{rel}/"), Vec::new());
                walk(&e.path(), &format!("{rel}/"), out);
            } else {
                out.insert(rel, std::fs::read(e.path()).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, "", &mut out);
    out
}

/// Names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn metrics(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("metrics.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["wall_time_s"] = serde_json::Value::Null;
    m
}

/// The files the manifest of `dir` lists.
fn manifest_files(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).unwrap();
    let m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap().to_owned())
        .collect()
}

// ---- 1. Only hexadob's own files are replaced ----------------------------

/// `dir/run`: a 0.1 s simulation (of `dir/ok.toml`) with the user's
/// `analysis.md` and `mydata/raw.csv` added.
fn run_with_user_files(dir: &Path) {
    scenario(dir, "ok.toml", 0.1);
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", "run"]), 0);
    write(&dir.join("run/analysis.md"), "my notes");
    write(&dir.join("run/mydata/raw.csv"), "1,2,3");
}

#[test]
fn simulate_refuses_a_folder_with_user_files_and_keeps_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    run_with_user_files(dir);
    let before = tree(&dir.join("run"));

    scenario(dir, "other.toml", 0.2);
    let out = hexadob(dir, &["simulate", "other.toml", "--out", "run"]);
    assert_code(&out, 2);
    let err = stderr(&out);
    assert!(
        err.contains("run/analysis.md was not written by hexadob (and 1 more)"),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
    assert_eq!(tree(&dir.join("run")), before);
    assert_eq!(names(dir), ["ok.toml", "other.toml", "run"]);
}

#[test]
fn force_keeps_user_files_and_replaces_only_hexadobs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    run_with_user_files(dir);

    scenario(dir, "other.toml", 0.2);
    let out = hexadob(dir, &["simulate", "other.toml", "--out", "run", "--force"]);
    assert_code(&out, 0);
    let run = dir.join("run");
    assert_eq!(
        std::fs::read_to_string(run.join("analysis.md")).unwrap(),
        "my notes"
    );
    assert_eq!(
        std::fs::read_to_string(run.join("mydata/raw.csv")).unwrap(),
        "1,2,3"
    );
    assert_eq!(metrics(&run)["steps"].as_u64(), Some(200));
    let listed = manifest_files(&run);
    assert!(listed.contains(&"metrics.json".to_owned()), "{listed:?}");
    assert!(!listed
        .iter()
        .any(|f| f.contains("analysis") || f.contains("mydata")));
    // The user's files stay foreign: a run without --force still refuses.
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", "run"]), 2);
}

#[test]
fn a_file_edited_after_the_run_is_never_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, "ok.toml", 0.1);
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", "run"]), 0);
    write(&dir.join("run/metrics.json"), "{\"annotated\": true}\n");
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "run"]);
    assert_code(&out, 2);
    assert!(
        stderr(&out).contains("run/metrics.json was changed after hexadob wrote it"),
        "{}",
        stderr(&out)
    );
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "run", "--force"]);
    assert_code(&out, 2);
    assert!(stderr(&out).contains("would overwrite"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(dir.join("run/metrics.json")).unwrap(),
        "{\"annotated\": true}\n"
    );
    assert!(names(&dir.join("run")).iter().all(|n| !n.contains(".tmp-")));
}

#[test]
fn an_input_csv_inside_the_out_folder_is_read_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let wind = "t_s,w_phi,w_theta,w_psi\n0,1,2,3\n1,1,2,3\n";
    write(&dir.join("run/wind.csv"), wind);
    write(
        &dir.join("windy.toml"),
        "[[disturbance.series]]\nfile = \"run/wind.csv\"\n[simulation]\nduration_s = 0.1\n",
    );
    let out = hexadob(dir, &["simulate", "windy.toml", "--out", "run"]);
    assert_code(&out, 2);
    assert!(
        stderr(&out).contains("run/wind.csv was not written by hexadob"),
        "{}",
        stderr(&out)
    );
    let out = hexadob(dir, &["simulate", "windy.toml", "--out", "run", "--force"]);
    assert_code(&out, 0);
    let run = dir.join("run");
    assert_eq!(std::fs::read_to_string(run.join("wind.csv")).unwrap(), wind);
    assert_eq!(
        std::fs::read_to_string(run.join("series/wind.csv")).unwrap(),
        wind
    );
    assert!(run.join("timeseries.csv").is_file());
}

#[test]
fn reproduce_keeps_user_files_in_its_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let args = [
        "reproduce",
        "--only",
        "tuned",
        "--duration-s",
        "0.2",
        "--out",
        "rep",
    ];
    assert_code(&hexadob(dir, &args), 0);
    write(&dir.join("rep/figures/annotated.svg"), "<svg/>");
    let before = tree(&dir.join("rep"));
    let out = hexadob(dir, &args);
    assert_code(&out, 2);
    assert!(
        stderr(&out).contains("rep/figures/annotated.svg was not written by hexadob"),
        "{}",
        stderr(&out)
    );
    assert_eq!(tree(&dir.join("rep")), before);
    let mut forced = args.to_vec();
    forced.push("--force");
    assert_code(&hexadob(dir, &forced), 0);
    assert_eq!(
        std::fs::read_to_string(dir.join("rep/figures/annotated.svg")).unwrap(),
        "<svg/>"
    );
    assert!(dir.join("rep/report.md").is_file());
}

// ---- 2. Interrupted and killed runs leave nothing behind -----------------

/// Starts the binary in `cwd` with `args`, stdout discarded.
fn spawn(cwd: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_hexadob"))
        .current_dir(cwd)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start hexadob")
}

/// The first entry of `dir` whose name starts with `prefix`, waiting up to
/// two minutes for one that `ready` accepts.
fn wait_for_entry(dir: &Path, prefix: &str, ready: impl Fn(&Path) -> bool) -> PathBuf {
    let start = Instant::now();
    loop {
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(prefix) && ready(&e.path()) {
                    return e.path();
                }
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no {prefix}* appeared in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn send(signal: &str, child: &Child) {
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .expect("cannot run kill");
    assert!(status.success());
}

#[test]
fn sigint_during_reproduce_removes_its_temporary_folder_and_partial_output() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let child = spawn(
        dir,
        &[
            "reproduce",
            "--only",
            "tuned",
            "--duration-s",
            "20",
            "--out",
            "rep",
        ],
    );
    // Wait until the run has written part of its output: a run folder.
    let staging = wait_for_entry(dir, ".rep.tmp-", |p| {
        names(p).iter().any(|n| n.starts_with("tuned-"))
    });
    assert!(staging.is_dir());
    send("INT", &child);
    let out = child.wait_with_output().unwrap();
    assert_code(&out, 130);
    assert!(
        stderr(&out).contains("interrupted by SIGINT"),
        "{}",
        stderr(&out)
    );
    assert_eq!(names(dir), Vec::<String>::new());
}

#[test]
fn sigterm_during_a_rerun_keeps_the_previous_output_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, "ok.toml", 0.1);
    scenario(dir, "long.toml", 600.0);
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", "run"]), 0);
    write(&dir.join("run/notes.md"), "mine");
    let before = tree(&dir.join("run"));
    let child = spawn(dir, &["simulate", "long.toml", "--out", "run", "--force"]);
    wait_for_entry(&dir.join("run"), ".hexadob.tmp-", |_| true);
    send("TERM", &child);
    let out = child.wait_with_output().unwrap();
    assert_code(&out, 143);
    assert_eq!(tree(&dir.join("run")), before);
    assert_eq!(names(dir), ["long.toml", "ok.toml", "run"]);
}

#[test]
fn a_killed_runs_leftovers_are_removed_by_the_next_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, "ok.toml", 0.1);
    scenario(dir, "long.toml", 600.0);
    // Killed while building a new folder: its staging sibling stays…
    let mut child = spawn(dir, &["simulate", "long.toml", "--out", "run"]);
    let staging = wait_for_entry(dir, ".run.tmp-", |_| true);
    send("KILL", &child);
    child.wait().unwrap();
    assert!(staging.exists(), "SIGKILL cannot be handled");
    // …until the next run writing that folder removes it.
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", "run"]), 0);
    assert_eq!(names(dir), ["long.toml", "ok.toml", "run"]);

    // Killed while rerunning into the existing folder: the same inside it.
    let mut child = spawn(dir, &["simulate", "long.toml", "--out", "run"]);
    let staging = wait_for_entry(&dir.join("run"), ".hexadob.tmp-", |_| true);
    send("KILL", &child);
    child.wait().unwrap();
    assert!(staging.exists());
    let out = hexadob(dir, &["simulate", "ok.toml", "--out", "run"]);
    assert_code(&out, 0);
    assert!(
        names(&dir.join("run")).iter().all(|n| !n.contains(".tmp-")),
        "{:?}",
        names(&dir.join("run"))
    );
}

// ---- 3. --out is checked before the run ----------------------------------

/// A folder the current user cannot create anything in: a 0555 folder, or,
/// for root (whom permissions do not stop), `/sys`.
fn unwritable_folder(tmp: &Path) -> Option<PathBuf> {
    use std::os::unix::fs::PermissionsExt as _;
    let ro = tmp.join("read-only");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    let refuses = |d: &Path| std::fs::create_dir(d.join("probe")).is_err();
    if refuses(&ro) {
        return Some(ro);
    }
    std::fs::remove_dir(ro.join("probe")).unwrap();
    let sys = PathBuf::from("/sys");
    (sys.is_dir() && refuses(&sys)).then_some(sys)
}

#[test]
fn an_unusable_out_is_refused_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // This run diverges: had it started, the exit would be 1 ("diverged").
    write(
        &dir.join("spin.toml"),
        "[controller]\nkind = \"lqr\"\n[simulation]\nduration_s = 0.5\n\
         initial_rate_deg_s = [0.0, 5000.0, 0.0]\n",
    );
    write(&dir.join("a-file"), "x");
    let long = "n".repeat(256);
    let mut cases = vec![
        ("a-file/run".to_owned(), "a-file: is a file, not a folder"),
        (long, "256 bytes long"),
    ];
    match unwritable_folder(dir) {
        Some(ro) => cases.push((
            ro.join("run").to_string_lossy().into_owned(),
            "cannot create a folder in",
        )),
        None => {
            println!("skipped: the read-only parent case needs a folder this user cannot write")
        }
    }
    for (out_dir, needle) in &cases {
        let out = hexadob(dir, &["simulate", "spin.toml", "--out", out_dir]);
        assert_code(&out, 2);
        let err = stderr(&out);
        assert!(
            err.contains("--out") && err.contains(needle),
            "{out_dir}: {err}"
        );
        assert!(!err.contains("diverged"), "{err}");
        // reproduce too: refused before any of its runs.
        let out = hexadob(dir, &["reproduce", "--only", "tuned", "--out", out_dir]);
        assert_code(&out, 2);
        assert!(stderr(&out).contains(needle), "{}", stderr(&out));
    }
    let mut left = names(dir);
    left.retain(|n| n != "read-only");
    assert_eq!(left, ["a-file", "spin.toml"]);
}

#[test]
fn a_250_byte_name_is_a_legal_out() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, "ok.toml", 0.1);
    let name = "r".repeat(250);
    assert_code(&hexadob(dir, &["simulate", "ok.toml", "--out", &name]), 0);
    assert!(dir.join(&name).join("metrics.json").is_file());
    assert_eq!(names(dir), ["ok.toml", name.as_str()]);
}

// ---- 4. The written scenario.toml reruns as it is ------------------------

#[test]
fn the_written_scenario_reruns_as_is_from_another_folder_and_in_place() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write(
        &dir.join("cases/gusts.csv"),
        "t_s,w_phi,w_theta,w_psi\n0,0,0,0\n0.05,2,-1,0.5\n0.1,0,0,0\n",
    );
    write(
        &dir.join("cases/windy.toml"),
        "[[disturbance.series]]\nfile = \"gusts.csv\"\n\
         [[disturbance.series]]\nfile = \"./gusts.csv\"\n\
         [simulation]\nduration_s = 0.2\n",
    );
    assert_code(
        &hexadob(dir, &["simulate", "cases/windy.toml", "--out", "run1"]),
        0,
    );
    let run1 = dir.join("run1");
    // One copy of the file, in the manifest, named by both entries.
    assert_eq!(names(&run1.join("series")), ["gusts.csv"]);
    assert!(manifest_files(&run1).contains(&"series/gusts.csv".to_owned()));
    let written = std::fs::read_to_string(run1.join("scenario.toml")).unwrap();
    assert_eq!(
        written.matches("file = \"series/gusts.csv\"").count(),
        2,
        "{written}"
    );

    // From another working directory, the folder's scenario.toml as it is.
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let out = hexadob(
        &elsewhere,
        &["simulate", "../run1/scenario.toml", "--out", "run2"],
    );
    assert_code(&out, 0);
    let run2 = elsewhere.join("run2");
    assert_eq!(metrics(&run2), metrics(&run1));
    assert_eq!(
        std::fs::read(run2.join("timeseries.csv")).unwrap(),
        std::fs::read(run1.join("timeseries.csv")).unwrap()
    );

    // In place: the folder's own files are inputs and outputs at once.
    std::fs::remove_dir_all(dir.join("cases")).unwrap();
    let out = hexadob(dir, &["simulate", "run1/scenario.toml", "--out", "run1"]);
    assert_code(&out, 0);
    assert_eq!(metrics(&run1), metrics(&run2));
    assert_eq!(names(&run1.join("series")), ["gusts.csv"]);
}

// ---- 5. A summary that cannot be printed ---------------------------------

#[test]
fn a_full_stdout_after_the_output_is_written_says_the_output_exists() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        println!("skipped: needs /dev/full");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, "ok.toml", 0.1);
    for args in [
        &["simulate", "ok.toml", "--out", "run"][..],
        &[
            "reproduce",
            "--only",
            "tuned",
            "--duration-s",
            "0.1",
            "--out",
            "rep",
        ][..],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_hexadob"))
            .current_dir(dir)
            .args(args)
            .stdout(std::fs::OpenOptions::new().write(true).open(full).unwrap())
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_code(&out, 1);
        let target = args[args.len() - 1];
        let err = stderr(&out);
        assert!(
            err.contains(&format!(
                "output written to {target}; could not print the summary: No space left on device"
            )),
            "{err}"
        );
        assert!(!err.contains("failed"), "{err}");
        assert!(dir.join(target).join(MANIFEST).is_file());
    }
    assert!(dir.join("run/metrics.json").is_file());
    assert!(dir.join("rep/report.md").is_file());
}
