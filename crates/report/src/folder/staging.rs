//! Temporary folders that hold a run's output until it is complete, their
//! names, and the removal of those that interrupted runs left behind.
//!
//! A staging folder is named after the process that made it:
//!
//! - `.<NAME>.tmp-<pid>-<n>` beside a new output folder `NAME` (NAME cut to
//!   [`SIBLING_NAME_MAX_BYTES`] so the whole name fits in 255 bytes);
//! - `DIR/.hexadob.tmp-<pid>-<n>` inside an existing output folder DIR.
//!
//! It holds an incomplete manifest from the moment it exists, which marks it
//! as hexadob's. A staging folder is stale when its process is gone: on
//! Linux (and wherever `/proc/self` exists) when `/proc/<pid>` does not
//! exist; on other Unix systems when `kill -0 <pid>` says there is no such
//! process; elsewhere never (leftovers stay). A stale folder is removed only
//! if it holds a hexadob manifest or no file at all, so a user's folder that
//! happens to match the pattern is never touched. A PID reused by a live
//! process keeps the leftover until that process ends.

use super::manifest::{Manifest, MANIFEST_NAME};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The staging folder's name prefix inside an existing output folder.
pub const INSIDE_PREFIX: &str = ".hexadob.tmp-";

/// Longest part of NAME kept in a sibling staging name: 255 bytes less the
/// dots, `.tmp-`, a PID (10 digits) and a counter (20 digits).
pub const SIBLING_NAME_MAX_BYTES: usize = 255 - 37;

/// Distinguishes the staging folders made by one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many names to try before giving up.
const MAX_ATTEMPTS: u32 = 64;

/// The prefix `.<NAME>.tmp-` of the staging folders beside `NAME`.
pub fn sibling_prefix(name: &str) -> String {
    let mut end = name.len().min(SIBLING_NAME_MAX_BYTES);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}.tmp-", &name[..end])
}

/// Makes a fresh staging folder `<prefix><pid>-<n>` in `parent`, holding an
/// incomplete manifest of `command`.
pub fn create(parent: &Path, prefix: &str, command: &str) -> io::Result<PathBuf> {
    let mut attempts = 0;
    let path = loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = parent.join(format!("{prefix}{}-{n}", std::process::id()));
        match std::fs::create_dir(&path) {
            Ok(()) => break path,
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < MAX_ATTEMPTS => {
                attempts += 1;
            }
            Err(e) => return Err(e),
        }
    };
    if let Err(e) = std::fs::write(path.join(MANIFEST_NAME), Manifest::new(command).to_bytes()) {
        let _ = std::fs::remove_dir_all(&path);
        return Err(e);
    }
    Ok(path)
}

/// The PID in a staging name `<prefix><pid>-<n>`, if `name` is one.
pub fn pid_of(name: &str, prefix: &str) -> Option<u32> {
    let (pid, n) = name.strip_prefix(prefix)?.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !(digits(pid) && digits(n)) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` exists (see the module doc for each platform).
pub fn pid_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if Path::new("/proc/self").exists() {
        return Path::new("/proc").join(pid.to_string()).exists();
    }
    #[cfg(unix)]
    {
        match std::process::Command::new("kill")
            .args(["-0", &pid.to_string()])
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .output()
        {
            Ok(out) if out.status.success() => true,
            // Only "no such process" is proof; "not permitted" means it lives.
            Ok(out) => !String::from_utf8_lossy(&out.stderr)
                .to_ascii_lowercase()
                .contains("no such process"),
            Err(_) => true,
        }
    }
    #[cfg(not(unix))]
    {
        true
    }
}

/// True when the folder holds a hexadob manifest at its top or no file at
/// any depth.
fn looks_like_staging(dir: &Path) -> bool {
    fn has_files(dir: &Path) -> bool {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return true;
        };
        entries.flatten().any(|e| match e.file_type() {
            Ok(t) if t.is_dir() => has_files(&e.path()),
            _ => true,
        })
    }
    let manifest = dir.join(MANIFEST_NAME);
    let ours = std::fs::read(&manifest)
        .map(|bytes| Manifest::parse(&bytes).is_ok())
        .unwrap_or(false);
    ours || !has_files(dir)
}

/// Removes the stale staging folders named `<prefix><pid>-<n>` in `parent`
/// (errors are ignored: leftovers are tidied, never a reason to fail) and
/// returns the live ones as (path, pid).
pub fn tidy(parent: &Path, prefix: &str) -> Vec<(PathBuf, u32)> {
    let mut live = Vec::new();
    let Ok(entries) = std::fs::read_dir(parent) else {
        return live;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| pid_of(n, prefix)) else {
            continue;
        };
        let path = entry.path();
        if !entry.file_type().map(|t| t.is_dir()).unwrap_or(false) {
            continue;
        }
        if pid_alive(pid) {
            if pid != std::process::id() {
                live.push((path, pid));
            }
        } else if looks_like_staging(&path) {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
    live
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_long_names_are_cut_to_fit() {
        assert_eq!(sibling_prefix("run"), ".run.tmp-");
        assert_eq!(pid_of(".run.tmp-12-0", ".run.tmp-"), Some(12));
        assert_eq!(pid_of(".run.tmp-12-x", ".run.tmp-"), None);
        assert_eq!(pid_of(".run.tmp-12", ".run.tmp-"), None);
        assert_eq!(pid_of(".runs.tmp-12-0", ".run.tmp-"), None);
        assert_eq!(pid_of(".hexadob.tmp-7-3", INSIDE_PREFIX), Some(7));
        let long = "é".repeat(200); // 400 bytes
        let p = sibling_prefix(&long);
        assert!(p.len() + 10 + 1 + 20 <= 255, "{}", p.len());
        assert!(long.starts_with(&p[1..p.len() - 5]));
    }

    #[test]
    fn this_process_lives_and_a_finished_child_does_not() {
        assert!(pid_alive(std::process::id()));
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        assert!(!pid_alive(pid));
    }

    #[test]
    fn only_stale_folders_that_are_hexadobs_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let prefix = sibling_prefix("out");
        // A dead run's staging (with its manifest and some output): removed.
        let stale = dir.path().join(format!("{prefix}{dead}-0"));
        std::fs::create_dir_all(stale.join("run")).unwrap();
        std::fs::write(stale.join(MANIFEST_NAME), Manifest::new("x").to_bytes()).unwrap();
        std::fs::write(stale.join("run/t.csv"), b"1").unwrap();
        // An empty one (killed before its manifest was written): removed.
        let empty = dir.path().join(format!("{prefix}{dead}-1"));
        std::fs::create_dir_all(empty.join("figures")).unwrap();
        // A user's folder matching the pattern, with files: kept.
        let users = dir.path().join(format!("{prefix}{dead}-2"));
        std::fs::create_dir(&users).unwrap();
        std::fs::write(users.join("notes.txt"), b"mine").unwrap();
        // A live process's (this one's): kept, not reported as another's.
        let mine = create(dir.path(), &prefix, "x").unwrap();
        assert!(mine.join(MANIFEST_NAME).is_file());

        let live = tidy(dir.path(), &prefix);
        assert!(live.is_empty(), "{live:?}");
        assert!(!stale.exists());
        assert!(!empty.exists());
        assert!(users.join("notes.txt").exists());
        assert!(mine.exists());
    }
}
