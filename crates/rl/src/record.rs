//! Saving and loading the learnable state: module parameters and optimizer state as burnpack
//! (`.bpk`) files, written atomically (temporary file in the same folder, flushed, then
//! renamed over the destination), so a crash mid-write never leaves a half-written file under
//! the real name.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;

use crate::error::{Result, RlError};

/// Writes `bytes` to `path` atomically: to `path.tmp` first, synced, then renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| RlError::Io {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temp_path(path);
    {
        let mut file = File::create(&tmp).map_err(io)?;
        file.write_all(bytes).map_err(io)?;
        file.sync_all().map_err(io)?;
    }
    std::fs::rename(&tmp, path).map_err(io)?;
    Ok(())
}

fn temp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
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
