//! Errors of the environment crate.

use armgym_collision::CollisionError;
use armgym_kinematics::KinematicsError;
use std::path::PathBuf;

/// What can go wrong when building an environment, reading its task or configuration, or
/// calling it with buffers of the wrong size. Episode outcomes (success, leaving the Search
/// box, a rejected IK step, the time limit) are values ([`crate::EndReason`]), not errors.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// Loading the robot failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// Loading the collision model failed.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// A file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Invalid TOML or a schema violation (unknown, missing or mistyped key). The message names
    /// the key (and the line where it is known).
    #[error("{file}: {message}")]
    Parse {
        /// The file (or `<string>`).
        file: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A value is well-typed but not acceptable.
    #[error("{file}: key `{key}`: expected {expected}")]
    Invalid {
        /// The file (or `<string>`, or `<config>` for a configuration built in code).
        file: PathBuf,
        /// The offending key, e.g. `tasks.e2.obstacle.radius` or `environment.step_size`.
        key: String,
        /// What was expected.
        expected: String,
    },
    /// The robot file has no task of that name.
    #[error("{file}: no task `{task}` (key `tasks.{task}`); the file defines: {available}")]
    MissingTask {
        /// The robot file.
        file: PathBuf,
        /// The task asked for.
        task: String,
        /// The tasks the file has, comma-separated (or "none").
        available: String,
    },
    /// A caller-owned buffer has the wrong length.
    #[error("buffer `{name}` has length {got}, expected {expected}")]
    Buffer {
        /// Which buffer.
        name: &'static str,
        /// Its length.
        got: usize,
        /// The length needed.
        expected: usize,
    },
}
