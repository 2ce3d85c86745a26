//! Errors of the collision crate.

use armgym_kinematics::KinematicsError;
use std::path::PathBuf;

/// What can go wrong when building a collision model or reading obstacles. Collision *results*
/// (a pair overlaps, an IK solve ended on an obstacle) are values, not errors.
#[derive(Debug, thiserror::Error)]
pub enum CollisionError {
    /// Loading the robot itself failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Invalid TOML or a schema violation (unknown key, missing key, wrong type); the parser's
    /// message names the key, line and column.
    #[error("{file}: {message}")]
    Parse {
        /// The file (or `<string>`).
        file: PathBuf,
        /// Parser message.
        message: String,
    },
    /// A value is well-typed but not acceptable.
    #[error("{file}: key `{key}`: expected {expected}")]
    Invalid {
        /// The file (or `<string>`).
        file: PathBuf,
        /// The offending key, e.g. `colliders[3].size`.
        key: String,
        /// What was expected.
        expected: String,
    },
    /// More colliders than [`crate::MAX_COLLIDERS`].
    #[error("{file}: {count} colliders, at most {max} are supported")]
    TooManyColliders {
        /// The file.
        file: PathBuf,
        /// Colliders given.
        count: usize,
        /// The limit.
        max: usize,
    },
}
