//! Output folders (`--out DIR`) that never lose a user's file and never show
//! a half-written one.
//!
//! A command that writes DIR calls [`OutputDir::prepare`] before it runs,
//! writes everything into [`OutputDir::staging`], then calls
//! [`OutputDir::commit`]; dropping it without a commit removes the staging
//! folder and any folder `prepare` created.
//!
//! **Ownership.** DIR's manifest ([`super::manifest`]) lists the files and
//! folders hexadob wrote there. A run replaces or removes only those (and
//! only while unchanged). Anything else in DIR, say an `analysis.md`, a
//! `mydata/` folder or the very CSV the scenario reads, makes `prepare`
//! refuse (bad input, exit 2) naming the first such entry, unless `--force`
//! is given. With `--force` such files and folders are kept untouched and
//! the run writes beside them; a file that is not hexadob's is never
//! overwritten, even with `--force`: if the run would write a file of the
//! same name, `commit` refuses and changes nothing.
//!
//! **Early checks.** `prepare` creates the staging folder at once, so an
//! illegal or too long name, a read-only parent or a parent that is a file
//! fails in milliseconds, before the run, with exit 2.
//!
//! **Atomicity.** A new DIR is built as a sibling `.<NAME>.tmp-<pid>-<n>`
//! and renamed into place: it appears complete, with its manifest, or not
//! at all. An existing DIR is updated from a staging folder inside it
//! (`DIR/.hexadob.tmp-<pid>-<n>`, so every move is a rename within one file
//! system even when DIR is a mount point): each file is replaced by one
//! rename, so a reader sees the old or the new complete file, never a
//! partial one; while the files move, the manifest says `"complete": false`
//! and lists old and new files; it is rewritten complete when all are in
//! place. The set of files as a whole is therefore consistent whenever the
//! manifest says complete. Signals wait until the moves are done
//! ([`signals::hold`]).
//!
//! **Interruption.** SIGINT, SIGTERM and SIGHUP remove the staging folder
//! (see [`signals`]; the command installs the handling); an abort or
//! out-of-memory kill leaves it, and the next run writing the same DIR
//! removes staging folders whose process is gone ([`staging`]). One writer
//! at a time: a live staging folder of another process in DIR makes
//! `prepare` refuse.
//!
//! **Errors.** A refusal ([`FolderError::Refused`]) is bad input; the others
//! are failures to write.

use super::atomic::{split_path, sync_dir};
use super::manifest::{Manifest, Stamps, MANIFEST_NAME};
use super::signals;
use super::staging;
use std::io;
use std::path::{Path, PathBuf};

/// Why an output folder cannot be prepared or committed.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    /// `--out` names a place or folder the run refuses to write (bad input).
    #[error("--out {}: {why}", out.display())]
    Refused {
        /// DIR.
        out: PathBuf,
        /// Why, naming the entry in the way.
        why: String,
    },
    /// Reading or writing failed.
    #[error("{what}")]
    Io {
        /// What could not be done.
        what: String,
        /// Why.
        #[source]
        source: io::Error,
    },
    /// Moving the files in failed halfway.
    #[error(
        "{} now holds part of the previous and part of the new output \
         (its manifest says \"complete\": false)",
        out.display()
    )]
    Moving {
        /// DIR.
        out: PathBuf,
        /// What failed.
        #[source]
        source: Box<FolderError>,
    },
    /// A plain I/O error (inside [`FolderError::Moving`]).
    #[error(transparent)]
    Plain(#[from] io::Error),
}

impl FolderError {
    /// Whether this is bad input (a refusal), not a failure to write.
    pub fn is_refusal(&self) -> bool {
        matches!(self, FolderError::Refused { .. })
    }
}

/// `Err(e)` as [`FolderError::Io`] doing `what`.
fn io_err<T>(r: io::Result<T>, what: impl FnOnce() -> String) -> Result<T, FolderError> {
    r.map_err(|source| FolderError::Io {
        what: what(),
        source,
    })
}

/// The longest file name accepted (bytes): the limit of ext4, XFS, Btrfs,
/// APFS and NTFS alike.
pub const NAME_MAX_BYTES: usize = 255;

/// An output folder being written: see the module doc.
#[derive(Debug)]
pub struct OutputDir {
    out: PathBuf,
    command: &'static str,
    force: bool,
    staging: PathBuf,
    /// DIR did not exist when the run started.
    fresh: bool,
    /// Folders `prepare` created above DIR, deepest first.
    created: Vec<PathBuf>,
    /// DIR's files that `prepare` verified as hexadob's.
    verified: Stamps,
    committed: bool,
    _registration: signals::Registration,
}

/// A path inside DIR for messages: `DIR/rel`.
fn shown(out: &Path, rel: &str) -> String {
    out.join(rel).display().to_string()
}

/// `first` and how many others there are, for a message.
fn first_and_count(list: &[String]) -> String {
    match list.len() {
        0 | 1 => list.first().cloned().unwrap_or_default(),
        n => format!("{} (and {} more)", list[0], n - 1),
    }
}

/// Creates `dir` and its missing parents; returns those created, deepest
/// first. Errors name the folder that could not be created.
fn create_parents(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut missing = Vec::new();
    let mut at = dir;
    loop {
        match std::fs::metadata(at) {
            Ok(meta) if meta.is_dir() => break,
            Ok(_) => return Err(format!("{}: is a file, not a folder", at.display())),
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
                ) =>
            {
                missing.push(at.to_path_buf())
            }
            Err(e) => return Err(format!("{}: {e}", at.display())),
        }
        match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => at = p,
            _ => break,
        }
    }
    let mut created = Vec::new();
    for d in missing.iter().rev() {
        if let Err(e) = std::fs::create_dir(d) {
            remove_empty(&created);
            return Err(format!("cannot create the folder {}: {e}", d.display()));
        }
        created.insert(0, d.clone());
    }
    Ok(created)
}

/// Removes each folder of `dirs` (deepest first) if empty.
fn remove_empty(dirs: &[PathBuf]) {
    for d in dirs {
        let _ = std::fs::remove_dir(d);
    }
}

/// An entry of DIR that is not hexadob's, for messages: `DIR/x` (a file),
/// `DIR/x/` (a folder), with why.
fn foreign_text(out: &Path, rel: &str, is_dir: bool, changed: bool) -> String {
    let slash = if is_dir { "/" } else { "" };
    let why = if changed {
        "was changed after hexadob wrote it"
    } else {
        "was not written by hexadob"
    };
    format!("{}{slash} {why}", shown(out, rel))
}

/// Everything under `dir` that `manifest` does not list unchanged, in
/// sorted order (a foreign folder is reported, not entered). Skips the
/// manifest itself and staging folders at the top.
fn foreign_entries(
    out: &Path,
    dir: &Path,
    prefix: &str,
    manifest: Option<&Manifest>,
    owned: &Stamps,
    found: &mut Vec<String>,
) -> io::Result<()> {
    for (name, path) in super::manifest::sorted_entries(dir)? {
        if prefix.is_empty()
            && (name == MANIFEST_NAME || staging::pid_of(&name, staging::INSIDE_PREFIX).is_some())
        {
            continue;
        }
        let rel = format!("{prefix}{name}");
        let meta = std::fs::symlink_metadata(&path)?;
        let listed_file = manifest.is_some_and(|m| m.files.iter().any(|f| f.path == rel));
        if meta.is_dir() && manifest.is_some_and(|m| m.owns_dir(&rel)) {
            foreign_entries(out, &path, &format!("{rel}/"), manifest, owned, found)?;
        } else if meta.is_file() && owned.contains_key(&rel) {
            continue;
        } else {
            found.push(foreign_text(out, &rel, meta.is_dir(), listed_file));
        }
    }
    Ok(())
}

impl OutputDir {
    /// Checks `out` and gets it ready before the run (see the module doc):
    /// refuses, as bad input, a path with no usable name, a name over
    /// [`NAME_MAX_BYTES`], something that is not a folder, a folder with
    /// foreign content (unless `force`) or one another hexadob is writing,
    /// and a place where no folder can be created. Removes stale staging
    /// folders of DIR on the way.
    pub fn prepare(out: &Path, command: &'static str, force: bool) -> Result<Self, FolderError> {
        let at = |why: String| FolderError::Refused {
            out: out.to_owned(),
            why,
        };
        let (parent, name) = split_path(out)
            .ok()
            .filter(|(_, n)| n != "..")
            .ok_or_else(|| at("must name a folder to create or replace".into()))?;
        if name.len() > NAME_MAX_BYTES {
            return Err(at(format!(
                "the name is {} bytes long; file systems allow at most {NAME_MAX_BYTES}",
                name.len()
            )));
        }
        let sibling_prefix = staging::sibling_prefix(&name);
        match std::fs::metadata(out) {
            Ok(meta) if meta.is_dir() => {
                staging::tidy(&parent, &sibling_prefix);
                Self::prepare_existing(out, command, force)
            }
            Ok(_) => Err(at("exists and is not a folder; not replacing it".into())),
            // Absent, or under a file (create_parents names that file).
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
                ) =>
            {
                if std::fs::symlink_metadata(out).is_ok() {
                    return Err(at("is a symbolic link to nothing; not replacing it".into()));
                }
                staging::tidy(&parent, &sibling_prefix);
                // Signals wait until what is created here is registered.
                let mut hold = signals::hold();
                let created = create_parents(&parent).map_err(at)?;
                let staging = staging::create(&parent, &sibling_prefix, command);
                let staging = match staging {
                    Ok(s) => s,
                    Err(e) => {
                        remove_empty(&created);
                        return Err(at(format!(
                            "cannot create a folder in {}: {e}",
                            parent.display()
                        )));
                    }
                };
                let registration = hold.register(staging.clone(), created.clone());
                drop(hold);
                let dir = OutputDir {
                    out: out.to_path_buf(),
                    command,
                    force,
                    staging,
                    fresh: true,
                    created,
                    verified: Stamps::new(),
                    committed: false,
                    _registration: registration,
                };
                // The staging name is cut to fit; try the real name, on the
                // same file system, inside the staging folder.
                let probe = dir.staging.join(&name);
                std::fs::create_dir(&probe)
                    .and_then(|()| std::fs::remove_dir(&probe))
                    .map_err(|e| at(format!("cannot create a folder of that name: {e}")))?;
                Ok(dir)
            }
            Err(e) => Err(at(e.to_string())),
        }
    }

    fn prepare_existing(
        out: &Path,
        command: &'static str,
        force: bool,
    ) -> Result<Self, FolderError> {
        let at = |why: String| FolderError::Refused {
            out: out.to_owned(),
            why,
        };
        if let Some((path, pid)) = staging::tidy(out, staging::INSIDE_PREFIX).first() {
            return Err(at(format!(
                "another hexadob process (pid {pid}) is writing this folder ({}); \
                 wait for it to finish",
                path.display()
            )));
        }
        let manifest = match Manifest::read(out) {
            Ok(m) => m,
            Err(_) if force => None,
            Err(e) => {
                return Err(at(format!(
                    "{}: {e}; cannot tell hexadob's files from others: remove the \
                     folder's content, choose another --out, or add --force to keep \
                     every file there and only add new ones",
                    shown(out, MANIFEST_NAME)
                )))
            }
        };
        let verified = manifest
            .as_ref()
            .map(|m| m.owned_files(out, &Stamps::new()))
            .unwrap_or_default();
        let mut foreign = Vec::new();
        foreign_entries(out, out, "", manifest.as_ref(), &verified, &mut foreign)
            .map_err(|e| at(format!("cannot list the folder: {e}")))?;
        if !force && !foreign.is_empty() {
            let ours = if manifest.is_some() {
                format!("those listed, unchanged, in {}", shown(out, MANIFEST_NAME))
            } else {
                format!(
                    "the folder has no {MANIFEST_NAME}; output of a hexadob from before \
                     manifests has none either"
                )
            };
            return Err(at(format!(
                "{}; a command replaces only the files it wrote ({ours}): move other files \
                 away, choose another --out, or add --force to keep them untouched and \
                 replace only hexadob's files",
                first_and_count(&foreign)
            )));
        }
        let mut hold = signals::hold();
        let staging = staging::create(out, staging::INSIDE_PREFIX, command)
            .map_err(|e| at(format!("cannot write in the folder: {e}")))?;
        let registration = hold.register(staging.clone(), Vec::new());
        drop(hold);
        Ok(OutputDir {
            out: out.to_path_buf(),
            command,
            force,
            staging,
            fresh: false,
            created: Vec::new(),
            verified,
            committed: false,
            _registration: registration,
        })
    }

    /// Where the command writes its output (an empty folder but for the
    /// manifest in progress; never write `.hexadob-manifest.json` there).
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Puts the staged output in place (see the module doc) and returns its
    /// manifest. A foreign file in the way is bad input (exit 2) and
    /// changes nothing; an I/O failure is a failed run (exit 1).
    pub fn commit(mut self) -> Result<Manifest, FolderError> {
        let manifest = io_err(Manifest::of_tree(&self.staging, self.command), || {
            format!("cannot list the output in {}", self.staging.display())
        })?;
        io_err(
            std::fs::write(self.staging.join(MANIFEST_NAME), manifest.to_bytes()),
            || format!("cannot write {MANIFEST_NAME}"),
        )?;
        let hold = signals::hold();
        if self.fresh {
            match std::fs::rename(&self.staging, &self.out) {
                Ok(()) => {
                    self.committed = true;
                    drop(hold);
                    if let Ok((parent, _)) = split_path(&self.out) {
                        sync_dir(&parent);
                    }
                    return Ok(manifest);
                }
                // DIR appeared during the run: merge into it as into any
                // existing folder.
                Err(_) if self.out.is_dir() => {}
                Err(e) => {
                    return io_err(Err(e), || {
                        format!("cannot move {} into place", self.out.display())
                    })
                }
            }
        }
        self.merge(&manifest)?;
        self.committed = true;
        drop(hold);
        let _ = std::fs::remove_dir_all(&self.staging);
        sync_dir(&self.out);
        Ok(manifest)
    }

    /// Moves the staged files into the existing DIR: checks first that
    /// nothing foreign is in the way, then writes the incomplete union
    /// manifest, moves the files, removes the previous run's files that
    /// this one did not write again, and writes the complete manifest.
    fn merge(&self, new: &Manifest) -> Result<(), FolderError> {
        let out = &self.out;
        // With --force an unreadable manifest owns nothing (so nothing is
        // replaced); without it, prepare refused it already.
        let old = Manifest::read(out).ok().flatten();
        let owned = old
            .as_ref()
            .map(|m| m.owned_files(out, &self.verified))
            .unwrap_or_default();
        let owns = |rel: &str| owned.contains_key(rel);
        let mut in_the_way = Vec::new();
        let mut replace_by_dir = Vec::new();
        for d in &new.dirs {
            let dest = out.join(d);
            match std::fs::symlink_metadata(&dest) {
                Ok(meta) if meta.is_dir() => {}
                Ok(meta) if meta.is_file() && owns(d) => replace_by_dir.push(dest),
                Ok(_) => in_the_way.push(foreign_text(out, d, false, false)),
                Err(_) => {}
            }
        }
        for f in &new.files {
            let dest = out.join(&f.path);
            match std::fs::symlink_metadata(&dest) {
                Ok(meta) if meta.is_file() && owns(&f.path) => {}
                Ok(meta) => {
                    let listed = old
                        .as_ref()
                        .is_some_and(|m| m.files.iter().any(|e| e.path == f.path));
                    in_the_way.push(foreign_text(out, &f.path, meta.is_dir(), listed));
                }
                Err(_) => {}
            }
        }
        if !in_the_way.is_empty() {
            let hint = if self.force {
                "--force keeps such files and never overwrites them"
            } else {
                "they appeared during the run"
            };
            return Err(FolderError::Refused {
                out: out.clone(),
                why: format!(
                    "the run would overwrite {}; {hint}: nothing was changed, move \
                     them away or choose another --out",
                    first_and_count(&in_the_way)
                ),
            });
        }

        let moving = |e: FolderError| FolderError::Moving {
            out: out.clone(),
            source: Box::new(e),
        };
        let pending = match &old {
            Some(old) => old.union(new),
            None => Manifest {
                complete: false,
                ..new.clone()
            },
        };
        self.put_manifest(&pending)?;
        for dest in &replace_by_dir {
            std::fs::remove_file(dest).map_err(|e| moving(e.into()))?;
        }
        for d in &new.dirs {
            match std::fs::create_dir(out.join(d)) {
                Err(e) if e.kind() != io::ErrorKind::AlreadyExists => {
                    return io_err(Err(e), || format!("cannot create {}", shown(out, d)))
                        .map_err(moving)
                }
                _ => {}
            }
        }
        for f in &new.files {
            io_err(
                std::fs::rename(self.staging.join(&f.path), out.join(&f.path)),
                || format!("cannot move {} into place", shown(out, &f.path)),
            )
            .map_err(moving)?;
        }
        if let Some(old) = &old {
            let keep = new.file_paths();
            for f in old.file_paths().difference(&keep) {
                if owns(f) {
                    let _ = std::fs::remove_file(out.join(f));
                }
            }
            // Folders of the previous run that this one does not use, if
            // now empty (a foreign file kept with --force keeps its folder).
            let mut unused: Vec<&String> = old.dirs.iter().filter(|d| !new.owns_dir(d)).collect();
            unused.sort_by_key(|d| std::cmp::Reverse(d.matches('/').count()));
            for d in unused {
                let _ = std::fs::remove_dir(out.join(d));
            }
        }
        self.put_manifest(new)
    }

    /// Replaces DIR's manifest with `m` in one rename (written in the
    /// staging folder, on the same file system).
    fn put_manifest(&self, m: &Manifest) -> Result<(), FolderError> {
        let tmp = self.staging.join(format!("{MANIFEST_NAME}.next"));
        io_err(
            std::fs::write(&tmp, m.to_bytes())
                .and_then(|()| std::fs::rename(&tmp, self.out.join(MANIFEST_NAME))),
            || format!("cannot write {}", shown(&self.out, MANIFEST_NAME)),
        )
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
            remove_empty(&self.created);
        }
    }
}

#[cfg(test)]
#[path = "out_dir_tests.rs"]
mod tests;
