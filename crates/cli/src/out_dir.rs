//! Output folders (`--out DIR`) as the commands use them:
//! [`hexadob_report::folder::OutputDir`] (which never loses a user's file
//! and never shows a half-written one; its doc says how) with the process's
//! signal handling installed and its refusals mapped to exit 2, and the
//! summary printed once the output is in place.

use crate::exit::bad_input_error;
use crate::scenario_source::write_copies;
use crate::signals;
use anyhow::{anyhow, Context as _};
use hexadob_report::folder::{self, manifest::Manifest, FolderError};
use std::path::Path;

/// An output folder being written: see [`folder::OutputDir`].
#[derive(Debug)]
pub struct OutputDir(folder::OutputDir);

/// A refusal is bad input (exit 2), anything else a failed run (exit 1).
fn folder_error(e: FolderError) -> anyhow::Error {
    if e.is_refusal() {
        bad_input_error(e)
    } else {
        anyhow::Error::new(e)
    }
}

impl OutputDir {
    /// Checks `out` and gets it ready before the run
    /// ([`folder::OutputDir::prepare`]); SIGINT, SIGTERM and SIGHUP remove
    /// the unfinished output from then on.
    pub fn prepare(out: &Path, command: &'static str, force: bool) -> anyhow::Result<Self> {
        signals::install();
        folder::OutputDir::prepare(out, command, force)
            .map(OutputDir)
            .map_err(folder_error)
    }

    /// Where the command writes its output.
    pub fn staging(&self) -> &Path {
        self.0.staging()
    }

    /// Puts the staged output in place and returns its manifest. A foreign
    /// file in the way is bad input (exit 2) and changes nothing; an I/O
    /// failure is a failed run (exit 1).
    pub fn commit(self) -> anyhow::Result<Manifest> {
        self.0.commit().map_err(folder_error)
    }

    /// The end of a command: each of `files` (name, text), then what `more`
    /// writes, then the series `copies` ([`write_copies`]) into the staging
    /// folder, which is then committed. Any failure says `cannot_write()`.
    pub fn write_and_commit<B: AsRef<[u8]>>(
        self,
        files: &[(&str, &str)],
        more: impl FnOnce(&Path) -> anyhow::Result<()>,
        copies: &[(String, B)],
        cannot_write: &dyn Fn() -> String,
    ) -> anyhow::Result<()> {
        let dir = self.staging();
        (|| {
            for (name, text) in files {
                std::fs::write(dir.join(name), text)
                    .with_context(|| format!("cannot write {name}"))?;
            }
            more(dir)?;
            write_copies(dir, copies)?;
            anyhow::Ok(())
        })()
        .with_context(cannot_write)?;
        self.commit().with_context(cannot_write)?;
        Ok(())
    }
}

/// Prints a command's summary once its output is in place. A failure to
/// print (a full disk behind `> file`, `> /dev/full`) is an error, exit 1,
/// as for any command whose standard output fails, but its message says
/// that the output is complete: `output written to DIR; could not print the
/// summary: No space left on device`. A closed pipe is not an error.
pub fn print_summary(out: &Path, text: &str) -> anyhow::Result<()> {
    crate::stdout::print(text).map_err(|e| {
        anyhow!(
            "output written to {}; could not print the summary: {}",
            out.display(),
            e.root_cause()
        )
    })
}
