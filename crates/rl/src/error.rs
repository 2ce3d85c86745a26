//! The errors of this crate.

use std::path::PathBuf;

/// What can go wrong in an agent, its buffers or its files.
#[derive(Debug, thiserror::Error)]
pub enum RlError {
    /// A loss came out NaN or infinite; the update was not applied.
    #[error("{algorithm}: non-finite {loss} loss ({value}) at update step {step}")]
    NonFiniteLoss {
        /// The algorithm whose update failed (`"TD3"`, `"SAC"`, `"DDPG"`).
        algorithm: &'static str,
        /// Which loss (`"critic"`, `"actor"`, `"entropy coefficient"`).
        loss: &'static str,
        /// The number of the update (1 for the first) in which it happened.
        step: u64,
        /// The value that was found.
        value: f32,
    },
    /// A configuration value is out of its range.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// A slice passed in has the wrong length for the sizes it should hold.
    #[error("{what}: expected {expected} values, got {got}")]
    Shape {
        /// The argument that was wrong.
        what: &'static str,
        /// The length it should have had.
        expected: usize,
        /// The length it had.
        got: usize,
    },
    /// The replay buffer holds nothing that can be sampled yet.
    #[error("replay buffer: {0}")]
    EmptyBuffer(&'static str),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A Burn record (module parameters or optimizer state) could not be encoded, decoded or
    /// applied.
    #[error("{path}: {message}")]
    Record {
        /// The file (or a description of the in-memory record).
        path: PathBuf,
        /// Burn's message.
        message: String,
    },
}

/// What can stop a training run.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// An update failed (a non-finite loss), at this environment time step.
    #[error("at time step {step}: {source}")]
    Update {
        /// The environment time step.
        step: u64,
        /// The agent's error.
        source: RlError,
    },
    /// Anything else of the agent crate (files, shapes).
    #[error(transparent)]
    Rl(#[from] RlError),
    /// A log or checkpoint file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, RlError>;

/// Checks that `got` equals `expected`, naming the argument otherwise.
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(RlError::Shape {
            what,
            expected,
            got,
        })
    }
}
