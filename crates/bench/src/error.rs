//! The error type of the benchmarks.

use thiserror::Error;

/// Why a benchmark could not run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BenchError {
    /// A problem with what the caller gave: an option value, a robot file (the message names
    /// the file and key).
    #[error("{0}")]
    Input(String),
    /// A failure while running (a library error, a thread pool that would not start).
    #[error("{0}")]
    Failed(String),
}

macro_rules! failed_from {
    ($($t:ty),*) => {$(
        impl From<$t> for BenchError {
            fn from(e: $t) -> Self {
                BenchError::Failed(e.to_string())
            }
        }
    )*};
}
failed_from!(
    armgym_kinematics::KinematicsError,
    armgym_collision::CollisionError,
    armgym_env::EnvError,
    std::fmt::Error,
    std::io::Error,
    serde_json::Error
);
