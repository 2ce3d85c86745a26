//! Saving and loading the learnable state: module parameters and optimizer state as burnpack
//! (`.bpk`) files, written atomically (temporary file in the same folder, flushed, then
//! renamed over the destination), so a crash mid-write never leaves a half-written file under
//! the real name.

use std::path::Path;

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;

use crate::error::{Result, RlError};

/// Writes `bytes` to `path` atomically with the workspace's one [`armgym_env::write_atomic`]
/// (temporary file, fsync, rename, fsync of the directory).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    armgym_env::write_atomic(path, bytes).map_err(|source| RlError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn record_error(path: &Path, err: impl std::fmt::Display) -> RlError {
    RlError::Record {
        path: path.to_path_buf(),
        message: err.to_string(),
    }
}

/// Saves a module's parameters to a burnpack file, atomically.
pub fn save_module<M: Module>(module: &M, path: &Path) -> Result<()> {
    let bytes = module
        .clone()
        .into_record()
        .into_bytes()
        .map_err(|e| record_error(path, e))?;
    write_atomic(path, &bytes)
}

/// Loads parameters saved by [`save_module`] into `module` (which must have the same
/// structure) and returns it. Parameter ids are restored too, so an optimizer state saved with
/// [`save_optimizer`] at the same time still matches.
pub fn load_module<M: Module>(module: M, path: &Path) -> Result<M> {
    let record = ModuleRecord::load(path).map_err(|e| record_error(path, e))?;
    module
        .try_load_record(record)
        .map_err(|e| record_error(path, e))
}

/// Saves an optimizer's state (Adam moments and step counts, keyed by parameter id) to a
/// burnpack file, atomically.
pub fn save_optimizer(optimizer: &ModuleOptimizer, path: &Path) -> Result<()> {
    let bytes = optimizer.into_bytes().map_err(|e| record_error(path, e))?;
    write_atomic(path, &bytes)
}

/// Loads an optimizer state saved by [`save_optimizer`] into `optimizer` (built from the same
/// configuration) and returns it.
pub fn load_optimizer(optimizer: ModuleOptimizer, path: &Path) -> Result<ModuleOptimizer> {
    let bytes = std::fs::read(path).map_err(|source| RlError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    optimizer
        .from_bytes(Bytes::from_bytes_vec(bytes))
        .map_err(|e| record_error(path, e))
}
