//! The error kind that maps to exit code 2, and loading robot files as user input.

use armgym_collision::CollisionModel;
use armgym_kinematics::{load_robot, Robot};
use std::fmt;
use std::path::Path;

/// A problem with what the user gave (a file's contents, a path, an option value).
///
/// `main` reports it with exit code 2, the code clap uses for usage errors, so that scripts
/// can tell "your input is wrong" (2) from "something failed while running" (1). The message
/// already names the file and, where there is one, the line.
#[derive(Debug)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Loads a robot file; any failure (unreadable, bad TOML, invalid value) is an [`InputError`].
///
/// The kinematics crate's messages already start with the file and carry the TOML parser's
/// line and column (or the offending key for values that parse but are out of range).
pub fn load_robot_file(path: &Path) -> Result<Robot, InputError> {
    load_robot(path).map_err(|e| InputError(e.to_string()))
}

/// Loads a robot file with its collision model (`[[colliders]]`, `[collision]`; generated
/// boxes when there are none), rejecting any key neither layer knows; any failure is an
/// [`InputError`] naming the file and key.
pub fn load_robot_and_model(path: &Path) -> Result<(Robot, CollisionModel), InputError> {
    CollisionModel::load(path).map_err(|e| InputError(e.to_string()))
}
