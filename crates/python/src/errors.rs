//! The library errors as Python exceptions: a file that cannot be read is a
//! `FileNotFoundError` (or `OSError` for other I/O failures), everything the user can fix in
//! an argument or a file's content a `ValueError`; the message is the library's, naming the
//! file and the key.

use armgym_collision::CollisionError;
use armgym_env::EnvError;
use armgym_kinematics::KinematicsError;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::PyErr;
use std::path::Path;

/// An I/O error as the matching Python exception.
fn io_error(e: &std::io::Error, message: String) -> PyErr {
    if e.kind() == std::io::ErrorKind::NotFound {
        PyFileNotFoundError::new_err(message)
    } else {
        PyOSError::new_err(message)
    }
}

/// [`KinematicsError`] as a Python exception.
pub fn kinematics(e: KinematicsError) -> PyErr {
    match &e {
        KinematicsError::Io { source, .. } => io_error(source, e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// [`CollisionError`] as a Python exception.
pub fn collision(e: CollisionError) -> PyErr {
    match e {
        CollisionError::Kinematics(k) => kinematics(k),
        CollisionError::Io { ref source, .. } => io_error(source, e.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// [`EnvError`] as a Python exception.
pub fn env(e: EnvError) -> PyErr {
    match e {
        EnvError::Kinematics(k) => kinematics(k),
        EnvError::Collision(c) => collision(c),
        EnvError::Io { ref source, .. } => io_error(source, e.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// `FileNotFoundError` unless `path` is a file: checked before loading, so that a missing
/// robot file or run directory reads as what it is.
pub fn require_file(path: &Path, what: &str) -> Result<(), PyErr> {
    if path.is_file() {
        Ok(())
    } else if path.exists() {
        Err(PyValueError::new_err(format!(
            "{what} {}: not a file",
            path.display()
        )))
    } else {
        Err(PyFileNotFoundError::new_err(format!(
            "{what} {}: no such file",
            path.display()
        )))
    }
}
