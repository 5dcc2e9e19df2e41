//! Atomic output: a file or a whole directory appears complete or not at all.
//!
//! Both helpers build the new content under a hidden sibling name in the same
//! directory (so the final step is a rename within one file system) and
//! remove it again on any error, so an interrupted or failed run never leaves
//! half-written output behind.

// A general-purpose module inside the binary crate: not every command uses
// every item (say, `render_png` or `LineStyle::with_width`), which would be
// "never used" warnings in the binary build. The unit tests use all of it, so
// the test build (clippy --all-targets) still reports code that is truly dead.
#![cfg_attr(not(test), allow(dead_code))]

use anyhow::{bail, Context as _};
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes the temporary names made by one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many unique names to try before giving up on stale leftovers.
const MAX_ATTEMPTS: u32 = 64;

/// The parent directory and the final name of `path`, or an error when `path`
/// names no file (`/`, `..`, an empty path).
fn split_path(path: &Path) -> io::Result<(PathBuf, String)> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{}: not a file or directory name", path.display()),
        )
    })?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name.to_string_lossy().into_owned()))
}

/// A fresh sibling name `.<name>.<tag>-<pid>-<n>` in `parent`.
fn sibling(parent: &Path, name: &str, tag: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".{name}.{tag}-{}-{n}", std::process::id()))
}

/// Makes a rename in `dir` durable (best effort; a no-op where directories
/// cannot be opened).
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// Writes `bytes` to `path` atomically: the bytes go to a uniquely named
/// temporary file in the same directory, which is flushed to disk and then
/// renamed over `path`. Readers see either the old file or the complete new
/// one; on error the temporary file is removed and `path` is untouched.
///
/// The directory must exist. Errors are the plain I/O errors (they do not
/// repeat `path`; callers name it in their message).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let (parent, name) = split_path(path)?;
    let mut attempts = 0;
    let (tmp, mut file) = loop {
        let tmp = sibling(&parent, &name, "tmp");
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => break (tmp, file),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < MAX_ATTEMPTS => {
                attempts += 1;
            }
            Err(e) => return Err(e),
        }
    };
    let result = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, path)
        });
    match result {
        Ok(()) => {
            sync_dir(&parent);
            Ok(())
        }
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Removes a temporary directory when dropped, unless disarmed: cleans up on
/// errors and on panics inside the caller's closure alike.
struct TempDir {
    path: PathBuf,
    armed: bool,
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if self.armed {
            let _ = fs::remove_dir_all(&self.path);
        }
    }
}

/// Produces the directory `final_dir` atomically.
///
/// Creates a sibling temporary directory `.<name>.tmp-<pid>-<n>` (creating
/// the parent directories if needed), lets `fill` write the content into it,
/// then moves it into place by rename. An existing `final_dir` is first
/// renamed away (to `.<name>.old-<pid>-<n>`) and removed once the new one is
/// in place, so `final_dir` always holds either the old complete content or
/// the new complete content. If `fill` fails (or panics), or any step fails,
/// the temporary directory is removed and an existing `final_dir` is kept as
/// it was.
///
/// It is an error for `final_dir` to exist as anything but a directory (a
/// file or a symbolic link is never replaced).
pub fn write_dir_atomic(
    final_dir: &Path,
    fill: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let (parent, name) = split_path(final_dir)?;
    let existed = match fs::symlink_metadata(final_dir) {
        Ok(meta) if meta.is_dir() => true,
        Ok(_) => bail!(
            "{}: exists and is not a directory; not replacing it",
            final_dir.display()
        ),
        Err(e) if e.kind() == io::ErrorKind::NotFound => false,
        Err(e) => return Err(e).with_context(|| format!("cannot inspect {}", final_dir.display())),
    };
    fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create directory {}", parent.display()))?;

    let mut attempts = 0;
    let mut tmp = loop {
        let path = sibling(&parent, &name, "tmp");
        match fs::create_dir(&path) {
            Ok(()) => break TempDir { path, armed: true },
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < MAX_ATTEMPTS => {
                attempts += 1;
            }
            Err(e) => {
                return Err(e).with_context(|| {
                    format!(
                        "cannot create a temporary directory in {}",
                        parent.display()
                    )
                })
            }
        }
    };

    fill(&tmp.path)?;

    if existed {
        let old = sibling(&parent, &name, "old");
        fs::rename(final_dir, &old)
            .with_context(|| format!("cannot move the previous {} aside", final_dir.display()))?;
        if let Err(e) = fs::rename(&tmp.path, final_dir) {
            // Put the previous output back; the temporary one is dropped.
            let _ = fs::rename(&old, final_dir);
            return Err(e)
                .with_context(|| format!("cannot move {} into place", final_dir.display()));
        }
        tmp.armed = false;
        // The new output is complete and in place: failing to delete the old
        // copy is not worth failing the run for.
        let _ = fs::remove_dir_all(&old);
    } else {
        fs::rename(&tmp.path, final_dir)
            .with_context(|| format!("cannot move {} into place", final_dir.display()))?;
        tmp.armed = false;
    }
    sync_dir(&parent);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn write_atomic_creates_and_replaces_without_leftovers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomic(&path, b"first").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"first");
        write_atomic(&path, b"second, longer").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second, longer");
        write_atomic(&path, b"").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"");
        assert_eq!(names(dir.path()), vec!["a.txt"]);
    }

    #[test]
    fn a_bare_file_name_lives_in_the_current_directory() {
        // Checked on split_path, so the test does not depend on the cwd.
        let (parent, name) = split_path(Path::new("fig.svg")).unwrap();
        assert_eq!(parent, PathBuf::from("."));
        assert_eq!(name, "fig.svg");
    }

    #[test]
    fn write_atomic_failure_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        // Missing directory: open fails before anything is written.
        let missing = dir.path().join("no-such-dir").join("a.txt");
        assert!(write_atomic(&missing, b"x").is_err());
        // Target is an existing non-empty directory: rename fails after the
        // temporary file was written; it must be removed again.
        let blocker = dir.path().join("blocker");
        fs::create_dir(&blocker).unwrap();
        fs::write(blocker.join("inside"), b"keep").unwrap();
        assert!(write_atomic(&blocker, b"x").is_err());
        assert_eq!(fs::read(blocker.join("inside")).unwrap(), b"keep");
        assert_eq!(names(dir.path()), vec!["blocker"]);
        // No file name at all.
        assert!(write_atomic(Path::new("/"), b"x").is_err());
    }

    #[test]
    fn write_dir_atomic_creates_fresh_directory() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("nested").join("out");
        write_dir_atomic(&out, |tmp| {
            assert_ne!(tmp, out.as_path());
            assert!(tmp.is_dir());
            fs::write(tmp.join("a.txt"), b"a")?;
            fs::create_dir(tmp.join("sub"))?;
            fs::write(tmp.join("sub").join("b.txt"), b"b")?;
            Ok(())
        })
        .unwrap();
        assert_eq!(names(&out), vec!["a.txt", "sub"]);
        assert_eq!(fs::read(out.join("sub").join("b.txt")).unwrap(), b"b");
        assert_eq!(names(&dir.path().join("nested")), vec!["out"]);
    }

    #[test]
    fn write_dir_atomic_replaces_existing_directory() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("stale.txt"), b"old").unwrap();
        write_dir_atomic(&out, |tmp| {
            // The old content is still in place while the new one is built.
            assert!(out.join("stale.txt").exists());
            fs::write(tmp.join("new.txt"), b"new")?;
            Ok(())
        })
        .unwrap();
        assert_eq!(names(&out), vec!["new.txt"]);
        assert_eq!(names(dir.path()), vec!["out"]);
    }

    #[test]
    fn write_dir_atomic_failure_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        // Fresh target: nothing at all is left.
        let out = dir.path().join("out");
        let err = write_dir_atomic(&out, |tmp| {
            fs::write(tmp.join("half.txt"), b"half")?;
            bail!("simulated failure")
        })
        .unwrap_err();
        assert!(err.to_string().contains("simulated failure"), "{err:#}");
        assert!(!out.exists());
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));

        // Existing target: the previous content is kept untouched.
        fs::create_dir(&out).unwrap();
        fs::write(out.join("good.txt"), b"good").unwrap();
        let err = write_dir_atomic(&out, |tmp| {
            fs::write(tmp.join("half.txt"), b"half")?;
            bail!("simulated failure")
        });
        assert!(err.is_err());
        assert_eq!(names(&out), vec!["good.txt"]);
        assert_eq!(fs::read(out.join("good.txt")).unwrap(), b"good");
        assert_eq!(names(dir.path()), vec!["out"]);
    }

    #[test]
    fn write_dir_atomic_panic_in_fill_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let result = std::panic::catch_unwind(|| {
            let _ = write_dir_atomic(&out, |tmp| {
                fs::write(tmp.join("half.txt"), b"half").unwrap();
                panic!("simulated panic");
            });
        });
        assert!(result.is_err());
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }

    #[test]
    fn write_dir_atomic_refuses_to_replace_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        fs::write(&out, b"a file").unwrap();
        let mut called = false;
        let err = write_dir_atomic(&out, |_| {
            called = true;
            Ok(())
        })
        .unwrap_err();
        assert!(!called);
        assert!(err.to_string().contains("not a directory"), "{err:#}");
        assert_eq!(fs::read(&out).unwrap(), b"a file");
        assert_eq!(names(dir.path()), vec!["out"]);
    }
}
