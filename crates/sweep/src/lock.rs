//! One worker per run directory: an exclusive advisory lock (`flock`) on `seed<S>.lock` beside
//! the run's folder, held while a sweep process works on that run. Two local sweeps, or two
//! Slurm tasks on a shared filesystem, never write the same directory; the kernel drops the
//! lock when its holder dies, even by `kill -9`, so a stale lock cannot block a rerun.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::{io_err, Result};

/// A held lock; released when dropped.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

/// The lock file of a run directory.
pub fn lock_path(run_dir: &Path) -> PathBuf {
    let mut name = run_dir.file_name().unwrap_or_default().to_os_string();
    name.push(".lock");
    run_dir.with_file_name(name)
}

/// Takes the run's lock without waiting: `Ok(None)` when another process holds it.
///
/// # Errors
/// The lock file cannot be created.
pub fn try_lock(run_dir: &Path) -> Result<Option<RunLock>> {
    let path = lock_path(run_dir);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    }
    let file = File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(io_err(&path))?;
    if flock_exclusive(&file) {
        Ok(Some(RunLock { _file: file }))
    } else {
        Ok(None)
    }
}

#[cfg(unix)]
fn flock_exclusive(file: &File) -> bool {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a file descriptor this function borrows for the call.
    unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) == 0 }
}

#[cfg(not(unix))]
fn flock_exclusive(_file: &File) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_is_refused_until_the_first_lets_go() {
        let dir = std::env::temp_dir().join(format!("armgym-lock-{}", std::process::id()));
        let run = dir.join("seed0");
        let a = try_lock(&run).unwrap();
        assert!(a.is_some());
        assert!(try_lock(&run).unwrap().is_none());
        drop(a);
        assert!(try_lock(&run).unwrap().is_some());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
