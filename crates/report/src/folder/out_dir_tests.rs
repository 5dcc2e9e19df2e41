//! Unit tests of [`super::OutputDir`]: ownership, `--force`, atomic
//! replacement, cleanup on failure.

use super::*;
use crate::folder::test_names as names;
use std::fs;

/// Writes `files` (path, content) into a prepared output and commits it.
fn write_run(out: &Path, force: bool, files: &[(&str, &str)]) -> Result<Manifest, FolderError> {
    let dir = OutputDir::prepare(out, "test", force)?;
    for (rel, text) in files {
        let path = dir.staging().join(rel);
        fs::create_dir_all(path.parent().unwrap())?;
        fs::write(path, text)?;
    }
    dir.commit()
}

#[test]
fn a_new_folder_appears_complete_with_its_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("nested/out");
    let dir = OutputDir::prepare(&out, "test", false).unwrap();
    // Checked before the run: the staging folder exists, DIR does not.
    assert!(dir.staging().is_dir());
    assert!(!out.exists());
    fs::write(dir.staging().join("a.txt"), "a").unwrap();
    fs::create_dir(dir.staging().join("sub")).unwrap();
    fs::write(dir.staging().join("sub/b.txt"), "b").unwrap();
    let m = dir.commit().unwrap();
    assert_eq!(names(&out), [MANIFEST_NAME, "a.txt", "sub"]);
    assert_eq!(names(&tmp.path().join("nested")), ["out"]);
    assert_eq!(Manifest::read(&out).unwrap(), Some(m.clone()));
    assert!(m.complete);
    assert_eq!(m.dirs, ["sub"]);
    assert_eq!(
        m.file_paths().into_iter().collect::<Vec<_>>(),
        ["a.txt", "sub/b.txt"]
    );
}

#[test]
fn a_rerun_replaces_its_own_files_and_removes_those_it_no_longer_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(
        &out,
        false,
        &[("a.txt", "1"), ("old/x.txt", "x"), ("keep.txt", "k")],
    )
    .unwrap();
    write_run(
        &out,
        false,
        &[("a.txt", "2"), ("keep.txt", "k"), ("new/y.txt", "y")],
    )
    .unwrap();
    assert_eq!(names(&out), [MANIFEST_NAME, "a.txt", "keep.txt", "new"]);
    assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "2");
    let m = Manifest::read(&out).unwrap().unwrap();
    assert!(m.complete);
    assert_eq!(m.files.len(), 3);
    assert_eq!(names(tmp.path()), ["out"]);
}

#[test]
fn foreign_files_are_refused_before_the_run_and_kept_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(&out, false, &[("a.txt", "1"), ("figs/f.svg", "f")]).unwrap();
    fs::write(out.join("analysis.md"), "mine").unwrap();
    fs::create_dir(out.join("mydata")).unwrap();
    fs::write(out.join("mydata/raw.bin"), "raw").unwrap();
    fs::write(out.join("figs/notes.txt"), "note").unwrap();

    let err = OutputDir::prepare(&out, "test", false).unwrap_err();
    assert!(err.is_refusal(), "{err}");
    let msg = format!("{err:#}");
    // Sorted: analysis.md comes first; two more follow.
    assert!(
        msg.contains("out/analysis.md was not written by hexadob (and 2 more)"),
        "{msg}"
    );
    assert!(msg.contains("--force"), "{msg}");
    assert_eq!(
        names(&out),
        [MANIFEST_NAME, "a.txt", "analysis.md", "figs", "mydata"]
    );

    write_run(&out, true, &[("a.txt", "2"), ("b.txt", "b")]).unwrap();
    assert_eq!(fs::read_to_string(out.join("analysis.md")).unwrap(), "mine");
    assert_eq!(
        fs::read_to_string(out.join("mydata/raw.bin")).unwrap(),
        "raw"
    );
    // Our figs/f.svg is gone; the folder stays for the user's file in it.
    assert_eq!(names(&out.join("figs")), ["notes.txt"]);
    assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "2");
    let m = Manifest::read(&out).unwrap().unwrap();
    assert_eq!(
        m.file_paths().into_iter().collect::<Vec<_>>(),
        ["a.txt", "b.txt"]
    );
}

#[test]
fn a_changed_file_is_the_users_and_is_never_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(&out, false, &[("report.md", "generated")]).unwrap();
    fs::write(out.join("report.md"), "edited by hand").unwrap();
    let err = OutputDir::prepare(&out, "test", false).unwrap_err();
    assert!(
        format!("{err:#}").contains("out/report.md was changed after hexadob wrote it"),
        "{err:#}"
    );
    // --force keeps it: writing the same name is refused at commit, and
    // nothing in the folder changes.
    let before = Manifest::read(&out).unwrap();
    let err = write_run(&out, true, &[("report.md", "new"), ("other.txt", "o")]).unwrap_err();
    assert!(err.is_refusal(), "{err}");
    assert!(format!("{err:#}").contains("would overwrite"), "{err:#}");
    assert_eq!(
        fs::read_to_string(out.join("report.md")).unwrap(),
        "edited by hand"
    );
    assert_eq!(names(&out), [MANIFEST_NAME, "report.md"]);
    assert_eq!(Manifest::read(&out).unwrap(), before);
}

#[test]
fn a_failed_or_abandoned_run_leaves_nothing_and_keeps_the_previous_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("a/b/out");
    // Fresh: the staging folder and the parents made for it go.
    let dir = OutputDir::prepare(&out, "test", false).unwrap();
    fs::write(dir.staging().join("half.txt"), "half").unwrap();
    drop(dir);
    assert_eq!(names(tmp.path()), Vec::<String>::new());
    // Existing: untouched.
    write_run(&out, false, &[("good.txt", "good")]).unwrap();
    let dir = OutputDir::prepare(&out, "test", false).unwrap();
    fs::write(dir.staging().join("good.txt"), "half").unwrap();
    drop(dir);
    assert_eq!(names(&out), [MANIFEST_NAME, "good.txt"]);
    assert_eq!(fs::read_to_string(out.join("good.txt")).unwrap(), "good");
}

#[test]
fn bad_places_are_refused_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("file");
    fs::write(&file, "x").unwrap();
    for (out, needle) in [
        (file.clone(), "exists and is not a folder"),
        (file.join("out"), "is a file, not a folder"),
        (file.join("a/b/out"), "is a file, not a folder"),
        (tmp.path().join("x".repeat(256)), "256 bytes long"),
        (PathBuf::from("/"), "must name a folder"),
        (tmp.path().join(".."), "must name a folder"),
    ] {
        let err = OutputDir::prepare(&out, "test", true).unwrap_err();
        assert!(err.is_refusal(), "{out:?}");
        assert!(format!("{err:#}").contains(needle), "{out:?}: {err:#}");
    }
    assert_eq!(names(tmp.path()), ["file"]);
    // The longest legal name works, though its staging name is cut.
    let long = tmp.path().join("y".repeat(NAME_MAX_BYTES));
    write_run(&long, false, &[("a.txt", "a")]).unwrap();
    assert!(long.join("a.txt").is_file());
}

#[test]
fn another_live_writer_is_refused_and_a_dead_ones_leftovers_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(&out, false, &[("a.txt", "1")]).unwrap();
    // pid 1 lives in every Linux system and container.
    if Path::new("/proc/1").exists() {
        let live = out.join(format!("{}1-0", staging::INSIDE_PREFIX));
        fs::create_dir(&live).unwrap();
        let err = OutputDir::prepare(&out, "test", false).unwrap_err();
        assert!(format!("{err:#}").contains("(pid 1) is writing"), "{err:#}");
        fs::remove_dir(&live).unwrap();
    }
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let stale_inside = staging::create(&out, staging::INSIDE_PREFIX, "x").unwrap();
    let stale_inside_dead = out.join(format!("{}{dead}-0", staging::INSIDE_PREFIX));
    fs::rename(&stale_inside, &stale_inside_dead).unwrap();
    let sibling = tmp
        .path()
        .join(format!("{}{dead}-0", staging::sibling_prefix("out")));
    fs::create_dir(&sibling).unwrap();
    write_run(&out, false, &[("a.txt", "2")]).unwrap();
    assert_eq!(names(tmp.path()), ["out"]);
    assert_eq!(names(&out), [MANIFEST_NAME, "a.txt"]);
}

#[test]
fn an_interrupted_merge_leaves_every_file_recognised() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(&out, false, &[("a.txt", "old"), ("gone.txt", "g")]).unwrap();
    let old = Manifest::read(&out).unwrap().unwrap();
    // What a merge writes before it moves anything: the union.
    let staged = tempfile::tempdir().unwrap();
    fs::write(staged.path().join("a.txt"), "new").unwrap();
    let new = Manifest::of_tree(staged.path(), "test").unwrap();
    let pending = old.union(&new);
    fs::write(out.join(MANIFEST_NAME), pending.to_bytes()).unwrap();
    // Killed after a.txt moved: both contents count as hexadob's.
    fs::write(out.join("a.txt"), "new").unwrap();
    write_run(&out, false, &[("a.txt", "newer")]).unwrap();
    assert_eq!(names(&out), [MANIFEST_NAME, "a.txt"]);
    assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "newer");
}

#[test]
fn a_corrupt_manifest_owns_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    write_run(&out, false, &[("a.txt", "1")]).unwrap();
    fs::write(out.join(MANIFEST_NAME), "{ not json").unwrap();
    let err = OutputDir::prepare(&out, "test", false).unwrap_err();
    assert!(
        format!("{err:#}").contains("cannot tell hexadob's files"),
        "{err:#}"
    );
    // With --force nothing is hexadob's: a.txt cannot be replaced…
    assert!(write_run(&out, true, &[("a.txt", "2")]).is_err());
    // …but new names can be written beside it.
    write_run(&out, true, &[("b.txt", "b")]).unwrap();
    assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "1");
    assert!(out.join("b.txt").is_file());
}
