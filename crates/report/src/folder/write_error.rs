//! Why a file of an output folder cannot be written: one error for the run files
//! ([`super::run_files`]) and the campaign files ([`super::campaign_files`]), naming
//! the file and keeping the I/O or CSV error as its source.

use std::path::{Path, PathBuf};

/// A file or folder that cannot be created or written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The file system refused.
    #[error("cannot write {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A CSV record cannot be written.
    #[error("cannot write {}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: csv::Error,
    },
}

impl WriteError {
    /// The I/O error of writing `path`, for `map_err`.
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        |source| WriteError::Io {
            path: path.to_owned(),
            source,
        }
    }

    /// The CSV error of writing `path`, for `map_err`.
    pub fn csv(path: &Path) -> impl FnOnce(csv::Error) -> Self + '_ {
        |source| WriteError::Csv {
            path: path.to_owned(),
            source,
        }
    }
}
