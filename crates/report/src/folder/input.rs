//! Input files read with a size cap: a scenario (TOML), a linear system
//! (JSON), a disturbance series (CSV). A path to `/dev/zero`, a FIFO or a
//! 1 GB file is refused once the cap is passed, never read until memory runs
//! out; the message gives the limit.
//!
//! The caps are far above what a real input needs (a complete scenario is
//! about 4 kB; a 64 MiB series holds about two million samples, over half an
//! hour at 1 kHz) and keep what one command holds in memory bounded:
//!
//! | input | limit |
//! |---|---|
//! | scenario file (`design`, `simulate`, `bench`, `montecarlo`) | [`SCENARIO_TOML_MAX_BYTES`] |
//! | `lqr --system` JSON | [`SYSTEM_JSON_MAX_BYTES`] |
//! | one `[[disturbance.series]]` CSV | [`SERIES_CSV_MAX_BYTES`] |
//! | all series CSVs of a scenario, each entry counted | [`SERIES_CSV_TOTAL_MAX_BYTES`] |

use std::fmt;
use std::fs::File;
use std::io::{self, Read as _};
use std::path::Path;

/// Largest scenario file read: 1 MiB.
pub const SCENARIO_TOML_MAX_BYTES: u64 = 1 << 20;
/// Largest `lqr --system` file read: 16 MiB (a dense n = 500 system in JSON
/// is about 25 MB in 4 matrices; the solver's own limit on n is lower).
pub const SYSTEM_JSON_MAX_BYTES: u64 = 16 << 20;
/// Largest series CSV file read: 64 MiB.
pub const SERIES_CSV_MAX_BYTES: u64 = 64 << 20;
/// Largest sum of the series files over all `[[disturbance.series]]`
/// entries: 128 MiB. A file named by several entries is read once but
/// counted once per entry, because the simulation holds one table per entry.
pub const SERIES_CSV_TOTAL_MAX_BYTES: u64 = 128 << 20;

/// `bytes` for a message: `64 MiB`, `1.5 kiB`, `12 bytes`.
pub fn size_text(bytes: u64) -> String {
    const UNITS: [(u64, &str); 3] = [(1 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "kiB")];
    for (unit, name) in UNITS {
        if bytes >= unit {
            let value = bytes as f64 / unit as f64;
            return if bytes % unit == 0 {
                format!("{} {name}", bytes / unit)
            } else {
                format!("{value:.1} {name}")
            };
        }
    }
    format!("{bytes} bytes")
}

/// Why an input file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// Opening or reading failed.
    Io(io::Error),
    /// The file holds more than `limit_bytes` (reading stopped there).
    TooLarge {
        /// The cap that was passed.
        limit_bytes: u64,
    },
    /// The file is not UTF-8 text.
    NotText,
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::TooLarge { limit_bytes } => write!(
                f,
                "larger than the {} limit for this input",
                size_text(*limit_bytes)
            ),
            ReadError::NotText => f.write_str("not UTF-8 text"),
        }
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReadError::Io(e) => Some(e),
            _ => None,
        }
    }
}

/// The bytes of `path`, at most `limit_bytes` of them: a longer file (or an
/// endless one such as `/dev/zero`) is refused after `limit_bytes + 1` bytes
/// were read, a regular file longer than the cap without reading it.
pub fn read_capped(path: &Path, limit_bytes: u64) -> Result<Vec<u8>, ReadError> {
    let file = File::open(path).map_err(ReadError::Io)?;
    let meta = file.metadata().map_err(ReadError::Io)?;
    if meta.is_dir() {
        return Err(ReadError::Io(io::Error::other("is a directory")));
    }
    if meta.is_file() && meta.len() > limit_bytes {
        return Err(ReadError::TooLarge { limit_bytes });
    }
    let expected = if meta.is_file() { meta.len() } else { 0 };
    let mut bytes = Vec::with_capacity(usize::try_from(expected).unwrap_or(0));
    file.take(limit_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit_bytes {
        return Err(ReadError::TooLarge { limit_bytes });
    }
    Ok(bytes)
}

/// [`read_capped`] as UTF-8 text.
pub fn read_text_capped(path: &Path, limit_bytes: u64) -> Result<String, ReadError> {
    String::from_utf8(read_capped(path, limit_bytes)?).map_err(|_| ReadError::NotText)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_as_units() {
        assert_eq!(size_text(12), "12 bytes");
        assert_eq!(size_text(1536), "1.5 kiB");
        assert_eq!(size_text(SERIES_CSV_MAX_BYTES), "64 MiB");
        assert_eq!(size_text(3 << 30), "3 GiB");
    }

    #[test]
    fn reads_up_to_the_cap_and_refuses_beyond() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.txt");
        std::fs::write(&path, b"0123456789").unwrap();
        assert_eq!(read_capped(&path, 10).unwrap(), b"0123456789");
        assert_eq!(read_text_capped(&path, 100).unwrap(), "0123456789");
        let err = read_capped(&path, 9).unwrap_err();
        assert!(
            matches!(err, ReadError::TooLarge { limit_bytes: 9 }),
            "{err}"
        );
        assert!(err.to_string().contains("9 bytes limit"), "{err}");
        std::fs::write(&path, [0xff, 0xfe]).unwrap();
        assert!(matches!(
            read_text_capped(&path, 10),
            Err(ReadError::NotText)
        ));
        assert!(matches!(read_capped(dir.path(), 10), Err(ReadError::Io(_))));
        assert!(matches!(
            read_capped(&dir.path().join("missing"), 10),
            Err(ReadError::Io(_))
        ));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn an_endless_device_is_refused_at_the_cap() {
        let err = read_capped(Path::new("/dev/zero"), 1 << 16).unwrap_err();
        assert!(matches!(err, ReadError::TooLarge { .. }), "{err}");
    }
}
