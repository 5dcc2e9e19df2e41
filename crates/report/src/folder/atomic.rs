//! Atomic files: [`write_atomic`] makes a file appear complete or not at all.
//!
//! It builds the new content under a hidden sibling name in the same
//! directory (so the final step is a rename within one file system) and
//! removes it again on any error. Whole output folders are
//! [`super::OutputDir`]'s.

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
pub(crate) fn split_path(path: &Path) -> io::Result<(PathBuf, String)> {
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
pub(crate) fn sync_dir(dir: &Path) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::folder::test_names as names;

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
}
