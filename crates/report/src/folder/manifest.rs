//! The manifest of an output folder, `DIR/.hexadob-manifest.json`: which
//! files and folders a hexadob command wrote there, with the command and
//! the version that wrote them.
//!
//! It is how a later run tells its own files, which it may replace, from the
//! user's, which it never touches: a file is hexadob's only if the manifest
//! lists its path *and* it is still the file written, so a file the user
//! edited after the run counts as the user's.
//!
//! A file is identified by its size and modification time to the
//! nanosecond, which any edit, download or plain copy changes (`cp -a`,
//! `rsync -a` and `tar` keep them), as make and rsync do; hashing every
//! output instead would cost about a fifth of `reproduce`'s CPU time (SHA-256
//! runs at about 100 MB/s per core here, a full report is 146 MB). A time
//! vouches for a file only if it was at least [`SETTLE_S`] old when the
//! manifest was written: file systems keep times in ticks (up to 2 s), and
//! an edit within the tick of the write would keep the time (git's "racy
//! clean" problem). Files written within that window, or on a file system
//! without times, are recorded with their SHA-256 instead, and checked by it.
//!
//! ```json
//! { "format": 1, "written_by": "hexadob 0.1.0", "command": "simulate",
//!   "complete": true, "dirs": ["series"],
//!   "files": [{ "path": "timeseries.csv", "bytes": 10299463,
//!               "modified_unix_ns": 1765900000123456789 },
//!             { "path": "metrics.json", "bytes": 1834, "sha256": "9f…" }] }
//! ```
//!
//! Paths are relative to DIR, `/`-separated, and made only of plain names
//! (a manifest naming `..` or an absolute path is refused, so no manifest
//! can make a run touch anything outside DIR). `complete` is false while a
//! run moves its files in: the manifest then lists the previous and the new
//! files (a path may appear twice, with each content), so whatever an
//! interruption leaves is still recognised as hexadob's.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest as _, Sha256};
use std::collections::{BTreeSet, HashMap};
use std::fmt;
use std::fs::File;
use std::io;
use std::path::{Component, Path, PathBuf};
use std::time::SystemTime;

/// The manifest's file name in an output folder.
pub const MANIFEST_NAME: &str = ".hexadob-manifest.json";

/// Largest manifest read: 16 MiB (about 100 000 files).
const MANIFEST_MAX_BYTES: u64 = 16 << 20;

/// The manifest format this build writes and reads.
const FORMAT: u32 = 1;

/// One file a command wrote.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileEntry {
    /// Path relative to the folder, `/`-separated.
    pub path: String,
    /// Size in bytes.
    pub bytes: u64,
    /// Modification time when written, in ns since the Unix epoch, if it
    /// identifies the file (see the module doc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modified_unix_ns: Option<u64>,
    /// SHA-256 of the content, lowercase hex, for a file without a time
    /// that identifies it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

/// What a command wrote into an output folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Format version (1).
    pub format: u32,
    /// `hexadob <version>`.
    pub written_by: String,
    /// The subcommand: `simulate`, `reproduce`.
    pub command: String,
    /// False while the files are being moved in (see the module doc).
    pub complete: bool,
    /// Folders the command created, relative, parents before children.
    pub dirs: Vec<String>,
    /// Files the command wrote, sorted by path.
    pub files: Vec<FileEntry>,
}

/// Why a manifest could not be read.
#[derive(Debug)]
pub enum ManifestError {
    /// Reading failed.
    Io(io::Error),
    /// Not a manifest this build understands.
    Malformed(String),
}

impl fmt::Display for ManifestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ManifestError::Io(e) => write!(f, "{e}"),
            ManifestError::Malformed(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for ManifestError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ManifestError::Io(e) => Some(e),
            ManifestError::Malformed(_) => None,
        }
    }
}

/// True when `rel` is a non-empty relative path of plain names.
fn is_plain_relative(rel: &str) -> bool {
    !rel.is_empty()
        && !rel.starts_with('/')
        && !rel.contains('\\')
        && Path::new(rel)
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
        && rel.split('/').all(|part| !part.is_empty() && part != ".")
}

/// Size and modification time of a file: tells, within one run, that a
/// file verified by hash has not changed since.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stamp {
    bytes: u64,
    modified_unix_ns: Option<u64>,
}

impl Stamp {
    /// The stamp of a file's metadata.
    pub fn of(meta: &std::fs::Metadata) -> Self {
        Stamp {
            bytes: meta.len(),
            modified_unix_ns: meta
                .modified()
                .ok()
                .and_then(|t| t.duration_since(SystemTime::UNIX_EPOCH).ok())
                .and_then(|d| u64::try_from(d.as_nanos()).ok()),
        }
    }

    /// The stamp with its time dropped unless that time is at least
    /// [`SETTLE_S`] before now (then it can vouch for the content).
    fn settled(self) -> Self {
        let now_ns = SystemTime::now()
            .duration_since(SystemTime::UNIX_EPOCH)
            .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
            .unwrap_or(0);
        let limit_ns = now_ns.saturating_sub(SETTLE_S * 1_000_000_000);
        Stamp {
            modified_unix_ns: self.modified_unix_ns.filter(|&t| t <= limit_ns),
            ..self
        }
    }
}

/// How old a modification time must be, when a file is hashed, for the
/// time to vouch for the content later (see the module doc).
pub const SETTLE_S: u64 = 2;

/// Files (relative paths) verified as hexadob's, with their stamps.
pub type Stamps = HashMap<String, Stamp>;

/// Size and SHA-256 (lowercase hex) of the file at `path`.
pub fn hash_file(path: &Path) -> io::Result<(u64, String)> {
    let mut file = File::open(path)?;
    let mut hasher = Sha256::new();
    let bytes = io::copy(&mut file, &mut hasher)?;
    let digest = hasher.finalize();
    let hex = digest.iter().map(|b| format!("{b:02x}")).collect();
    Ok((bytes, hex))
}

impl Manifest {
    /// An empty, incomplete manifest of `command`.
    pub fn new(command: &str) -> Self {
        Manifest {
            format: FORMAT,
            written_by: format!("hexadob {}", env!("CARGO_PKG_VERSION")),
            command: command.to_owned(),
            complete: false,
            dirs: Vec::new(),
            files: Vec::new(),
        }
    }

    /// The manifest as written to disk: pretty JSON with a final newline.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text.into_bytes()
    }

    /// Parses and checks a manifest's text.
    pub fn parse(text: &[u8]) -> Result<Self, ManifestError> {
        let m: Manifest = serde_json::from_slice(text)
            .map_err(|e| ManifestError::Malformed(format!("not a hexadob manifest: {e}")))?;
        if m.format != FORMAT {
            return Err(ManifestError::Malformed(format!(
                "manifest format {} is not the format {FORMAT} of this build",
                m.format
            )));
        }
        let paths = m.dirs.iter().chain(m.files.iter().map(|f| &f.path));
        if let Some(bad) = paths.into_iter().find(|p| !is_plain_relative(p)) {
            return Err(ManifestError::Malformed(format!(
                "lists {bad:?}, which is not a plain path inside the folder"
            )));
        }
        Ok(m)
    }

    /// The manifest of `dir`, `None` if it has none.
    pub fn read(dir: &Path) -> Result<Option<Self>, ManifestError> {
        let path = dir.join(MANIFEST_NAME);
        match std::fs::symlink_metadata(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(ManifestError::Io(e)),
            Ok(meta) if !meta.is_file() => {
                return Err(ManifestError::Malformed("not a regular file".into()))
            }
            Ok(_) => {}
        }
        let bytes = super::input::read_capped(&path, MANIFEST_MAX_BYTES).map_err(|e| match e {
            super::input::ReadError::Io(e) => ManifestError::Io(e),
            other => ManifestError::Malformed(other.to_string()),
        })?;
        Self::parse(&bytes).map(Some)
    }

    /// The complete manifest of everything under `root` (folders listed
    /// parents first), except `root/MANIFEST_NAME`; files written in the
    /// last [`SETTLE_S`] are hashed, in parallel.
    /// Anything but files and folders (a symbolic link, a socket) is an
    /// error: commands write neither.
    pub fn of_tree(root: &Path, command: &str) -> io::Result<Self> {
        let mut m = Manifest::new(command);
        let mut files = Vec::new();
        walk(root, "", &mut m.dirs, &mut files)?;
        m.files = files
            .into_par_iter()
            .map(|(rel, path)| {
                let stamp = Stamp::of(&std::fs::symlink_metadata(&path)?).settled();
                let (bytes, sha256) = match stamp.modified_unix_ns {
                    Some(_) => (stamp.bytes, None),
                    None => {
                        let (bytes, sha) = hash_file(&path)?;
                        (bytes, Some(sha))
                    }
                };
                Ok(FileEntry {
                    path: rel,
                    bytes,
                    modified_unix_ns: stamp.modified_unix_ns,
                    sha256,
                })
            })
            .collect::<io::Result<_>>()?;
        m.complete = true;
        Ok(m)
    }

    /// The files this manifest lists that are present under `root` as
    /// regular files and still the ones written (the listed size and time,
    /// or the listed size and SHA-256), with their stamps. A file whose
    /// stamp equals the one in `known` (verified earlier in the same run) is
    /// not hashed again. Files are hashed in parallel.
    pub fn owned_files(&self, root: &Path, known: &Stamps) -> Stamps {
        let paths: BTreeSet<&str> = self.file_paths();
        paths
            .into_par_iter()
            .filter_map(|rel| {
                let path = root.join(rel);
                let meta = std::fs::symlink_metadata(&path).ok()?;
                if !meta.is_file() {
                    return None;
                }
                let stamp = Stamp::of(&meta);
                if known.get(rel) == Some(&stamp) {
                    return Some((rel.to_owned(), stamp));
                }
                let claims = || self.files.iter().filter(|f| f.path == rel);
                if !claims().any(|f| f.bytes == stamp.bytes) {
                    return None;
                }
                if stamp.modified_unix_ns.is_some()
                    && claims().any(|f| {
                        f.bytes == stamp.bytes && f.modified_unix_ns == stamp.modified_unix_ns
                    })
                {
                    return Some((rel.to_owned(), stamp.settled()));
                }
                if !claims().any(|f| f.bytes == stamp.bytes && f.sha256.is_some()) {
                    return None;
                }
                let (bytes, sha) = hash_file(&path).ok()?;
                claims()
                    .any(|f| f.bytes == bytes && f.sha256.as_deref() == Some(sha.as_str()))
                    .then(|| (rel.to_owned(), stamp.settled()))
            })
            .collect()
    }

    /// True when the manifest lists `rel` as a folder.
    pub fn owns_dir(&self, rel: &str) -> bool {
        self.dirs.iter().any(|d| d == rel)
    }

    /// Every entry of `self` and of `other` (the manifest written while
    /// files are moved in: see the module doc), marked incomplete.
    pub fn union(&self, other: &Manifest) -> Manifest {
        let mut dirs: Vec<String> = self.dirs.clone();
        for d in &other.dirs {
            if !dirs.contains(d) {
                dirs.push(d.clone());
            }
        }
        let mut files: Vec<FileEntry> = self.files.clone();
        for f in &other.files {
            if !files.contains(f) {
                files.push(f.clone());
            }
        }
        files.sort_by(|a, b| a.path.cmp(&b.path));
        Manifest {
            complete: false,
            dirs,
            files,
            ..other.clone()
        }
    }

    /// The paths of the files listed.
    pub fn file_paths(&self) -> BTreeSet<&str> {
        self.files.iter().map(|f| f.path.as_str()).collect()
    }
}

/// The entries of `dir` as (name, path), sorted by name; names that are not
/// UTF-8 are kept (lossily named) so callers can report them.
pub fn sorted_entries(dir: &Path) -> io::Result<Vec<(String, PathBuf)>> {
    let mut v = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        v.push((
            entry.file_name().to_string_lossy().into_owned(),
            entry.path(),
        ));
    }
    v.sort();
    Ok(v)
}

/// Lists the folders (parents first) and files (with their paths) under
/// `dir`, sorted, skipping the manifest at the top.
fn walk(
    dir: &Path,
    prefix: &str,
    dirs: &mut Vec<String>,
    files: &mut Vec<(String, PathBuf)>,
) -> io::Result<()> {
    for (name, path) in sorted_entries(dir)? {
        if prefix.is_empty() && name == MANIFEST_NAME {
            continue;
        }
        let rel = format!("{prefix}{name}");
        let meta = std::fs::symlink_metadata(&path)?;
        if meta.is_dir() {
            dirs.push(rel.clone());
            walk(&path, &format!("{rel}/"), dirs, files)?;
        } else if meta.is_file() {
            files.push((rel, path));
        } else {
            return Err(io::Error::other(format!(
                "{}: neither a file nor a folder",
                path.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tree_is_listed_hashed_and_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        std::fs::create_dir_all(root.join("b/c")).unwrap();
        std::fs::write(root.join("a.txt"), b"abc").unwrap();
        std::fs::write(root.join("b/c/d.txt"), b"").unwrap();
        std::fs::write(root.join(MANIFEST_NAME), b"ignored").unwrap();
        let m = Manifest::of_tree(root, "simulate").unwrap();
        assert!(m.complete);
        assert_eq!(m.dirs, ["b", "b/c"]);
        assert_eq!(
            m.file_paths().into_iter().collect::<Vec<_>>(),
            ["a.txt", "b/c/d.txt"]
        );
        // Just written, so hashed: SHA-256 of "abc" (FIPS 180-2, appendix
        // B.1) and of "".
        assert_eq!(
            m.files[0].sha256.as_deref(),
            Some("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad")
        );
        assert_eq!(
            m.files[1].sha256.as_deref(),
            Some("e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855")
        );
        assert_eq!(m.files[0].modified_unix_ns, None);
        std::fs::write(root.join(MANIFEST_NAME), m.to_bytes()).unwrap();
        assert_eq!(Manifest::read(root).unwrap(), Some(m.clone()));
        let owned = m.owned_files(root, &Stamps::new());
        let mut names: Vec<&String> = owned.keys().collect();
        names.sort();
        assert_eq!(names, ["a.txt", "b/c/d.txt"]);
        assert!(m.owns_dir("b/c"));
        // Same size, other content: no longer hexadob's…
        std::fs::write(root.join("a.txt"), b"abd").unwrap();
        assert!(!m.owned_files(root, &Stamps::new()).contains_key("a.txt"));
        // …unless the run already verified a file with that stamp.
        let meta = std::fs::metadata(root.join("a.txt")).unwrap();
        let known: Stamps = [("a.txt".to_owned(), Stamp::of(&meta))].into();
        assert!(m.owned_files(root, &known).contains_key("a.txt"));
        // A folder where a file was listed is not the file.
        std::fs::remove_file(root.join("b/c/d.txt")).unwrap();
        std::fs::create_dir(root.join("b/c/d.txt")).unwrap();
        assert!(!m
            .owned_files(root, &Stamps::new())
            .contains_key("b/c/d.txt"));
        assert_eq!(Manifest::read(&root.join("b")).unwrap(), None);
    }

    #[test]
    fn a_settled_time_identifies_the_file_and_a_fresh_one_is_hashed() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        let path = root.join("a.txt");
        let set_time = |t: SystemTime| {
            File::options()
                .write(true)
                .open(&path)
                .unwrap()
                .set_modified(t)
                .unwrap()
        };
        // Written an hour ago: identified by size and time, not hashed.
        let old = SystemTime::now() - std::time::Duration::from_secs(3600);
        std::fs::write(&path, b"abc").unwrap();
        set_time(old);
        let m = Manifest::of_tree(root, "simulate").unwrap();
        assert!(m.files[0].modified_unix_ns.is_some());
        assert_eq!(m.files[0].sha256, None);
        assert!(m.owned_files(root, &Stamps::new()).contains_key("a.txt"));
        // Any edit sets a new time: no longer hexadob's, even with the
        // same size and content.
        std::fs::write(&path, b"abd").unwrap();
        assert!(m.owned_files(root, &Stamps::new()).is_empty());
        std::fs::write(&path, b"abc").unwrap();
        assert!(m.owned_files(root, &Stamps::new()).is_empty());
        // Its time restored (cp -a, rsync -a): hexadob's again.
        set_time(old);
        assert!(m.owned_files(root, &Stamps::new()).contains_key("a.txt"));
        // A file hashed because it was fresh is recognised by its content
        // whatever its time.
        std::fs::write(&path, b"xyz").unwrap();
        let fresh = Manifest::of_tree(root, "simulate").unwrap();
        assert!(fresh.files[0].sha256.is_some());
        set_time(old);
        assert!(fresh
            .owned_files(root, &Stamps::new())
            .contains_key("a.txt"));
    }

    #[test]
    fn manifests_naming_paths_outside_the_folder_are_refused() {
        let mut m = Manifest::new("simulate");
        for bad in [
            "../x",
            "/etc/passwd",
            "a/../../b",
            "",
            "a//b",
            "./a",
            "a\\..\\b",
        ] {
            m.files = vec![FileEntry {
                path: bad.into(),
                bytes: 0,
                modified_unix_ns: None,
                sha256: None,
            }];
            let err = Manifest::parse(&m.to_bytes()).unwrap_err();
            assert!(err.to_string().contains("not a plain path"), "{bad}: {err}");
        }
        m.files.clear();
        m.dirs = vec!["..".into()];
        assert!(Manifest::parse(&m.to_bytes()).is_err());
        m.dirs = vec!["figures".into()];
        assert_eq!(Manifest::parse(&m.to_bytes()).unwrap(), m);
        assert!(Manifest::parse(b"{\"format\": 1}").is_err());
        let mut future = m.clone();
        future.format = 2;
        assert!(Manifest::parse(&future.to_bytes()).is_err());
    }

    #[test]
    fn the_union_lists_both_contents_of_a_path() {
        let entry = |sha: &str| FileEntry {
            path: "a".into(),
            bytes: 1,
            modified_unix_ns: None,
            sha256: Some(sha.into()),
        };
        let mut old = Manifest::new("simulate");
        old.files = vec![entry("1")];
        old.dirs = vec!["x".into()];
        let mut new = Manifest::new("reproduce");
        new.files = vec![entry("2"), entry("1")];
        new.complete = true;
        let u = old.union(&new);
        assert!(!u.complete);
        assert_eq!(u.command, "reproduce");
        assert_eq!(u.files.len(), 2);
        assert_eq!(u.dirs, ["x"]);
    }
}
