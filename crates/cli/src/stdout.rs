//! Printing to stdout.

use anyhow::Context as _;
use std::io::Write as _;

/// Writes `text` to stdout. A closed pipe (`hexadob presets | head -1`) is
/// not an error; other write errors are.
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(e).context("cannot write to stdout")
        }
        _ => Ok(()),
    }
}
