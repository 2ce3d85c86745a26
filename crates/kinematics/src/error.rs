//! Errors of the kinematics crate.

use std::path::PathBuf;

/// What can go wrong when building or loading a robot, or when calling a function with
/// arguments of the wrong shape. Solver outcomes (not converged, limits, NaN targets) are not
/// errors: they are reported in [`crate::IkResult`].
#[derive(Debug, thiserror::Error)]
pub enum KinematicsError {
    /// The robot file could not be read.
    #[error("{file}: cannot read robot file: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The robot file is not valid TOML or does not match the schema (unknown or missing key,
    /// wrong type). The message from the TOML parser names the key and the line.
    #[error("{file}: {message}")]
    Parse {
        /// The file (or `<string>` for text parsed from memory).
        file: PathBuf,
        /// Parser message, with line and column.
        message: String,
    },
    /// A value is present and well-typed but not acceptable.
    #[error("{file}: key `{key}`: expected {expected}")]
    Invalid {
        /// The file (or `<string>`).
        file: PathBuf,
        /// The offending key, e.g. `joints[2].limits`.
        key: String,
        /// What was expected, e.g. `lower limit < upper limit, got [1, -1]`.
        expected: String,
    },
    /// A joint vector has the wrong length for the robot.
    #[error("joint vector has {got} values, the robot has {expected} joints")]
    JointCount {
        /// Number of joints of the robot.
        expected: usize,
        /// Length of the vector given.
        got: usize,
    },
    /// A conversion between DH conventions is not possible for this robot.
    #[error("cannot convert joint {joint}: {reason}")]
    Conversion {
        /// Joint index (0-based).
        joint: usize,
        /// Why.
        reason: String,
    },
}
