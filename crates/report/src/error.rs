//! The error type of the crate.

use std::path::PathBuf;
use thiserror::Error;

/// Why a report could not be made.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReportError {
    /// An input file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// An input file holds no usable data (the message says what was expected).
    #[error("{}: {what}", file.display())]
    NoData {
        /// The file.
        file: PathBuf,
        /// What was missing.
        what: String,
    },
    /// plotters could not draw (a layout problem such as an area too small).
    #[error("cannot draw the SVG: {0}")]
    Draw(String),
}

impl ReportError {
    /// Whether the error is about the caller's input files (rather than drawing).
    pub fn is_input(&self) -> bool {
        matches!(self, Self::Read { .. } | Self::NoData { .. })
    }
}
