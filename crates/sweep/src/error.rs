//! What sweeps and reports fail with.

use std::path::PathBuf;

/// A sweep's or a report's failure.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Bad input: a sweep file, an experiment it names, an override, a run directory given to
    /// the report. The message names the file and the key.
    #[error("{0}")]
    Input(String),
    /// A file or folder could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A child process could not be started or a backend tool (sbatch) failed.
    #[error("{0}")]
    Backend(String),
}

impl SweepError {
    /// Whether this is bad input (the CLI's exit code 2).
    pub fn is_input(&self) -> bool {
        matches!(self, SweepError::Input(_))
    }
}

/// A closure mapping an I/O error on `path` to [`SweepError::Io`].
pub(crate) fn io_err(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Result of this crate.
pub type Result<T> = std::result::Result<T, SweepError>;
