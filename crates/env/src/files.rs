//! Writing files atomically, for every crate of the workspace: a reader, or a run killed at any
//! moment, sees the old file or the new one, never half of one.
//!
//! It lives here, in the lowest crate whose callers need it: the trainer (rl, above this crate)
//! writes the checkpoints of environments and agents with it, and the command-line tools and
//! benches above that write their outputs with it; nothing below (kinematics, collision,
//! trajectory) writes files.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically: into a temporary file `.NAME.tmp.PID` in the same
/// directory, synced to disk, renamed over `path`, and the directory synced so that the rename
/// itself survives a power cut. Creates the directory (and its parents) when missing. On
/// failure the temporary file is removed and `path` is left as it was.
///
/// # Errors
/// The operating system's error, with the path it concerns (directory, temporary file or
/// `path`) in its message.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let named = |what: &Path, e: std::io::Error| {
        std::io::Error::new(e.kind(), format!("{}: {e}", what.display()))
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| named(&dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp.{}", std::process::id()));
    let written = File::create(&tmp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_all()
    });
    let renamed = written
        .map_err(|e| named(&tmp, e))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| named(path, e)));
    if let Err(e) = renamed {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    // The rename is durable once the directory entry is; not every platform can open a
    // directory for syncing, and then the rename stands as the operating system keeps it.
    if let Ok(d) = File::open(&dir) {
        d.sync_all().map_err(|e| named(&dir, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("armgym-env-files-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn writes_replaces_and_creates_the_directory() {
        let dir = scratch("write");
        let file = dir.join("a/b/out.txt");
        write_atomic(&file, b"first").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"first");
        write_atomic(&file, b"second, longer").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"second, longer");
        let left: Vec<_> = std::fs::read_dir(dir.join("a/b")).unwrap().collect();
        assert_eq!(left.len(), 1, "no temporary file left behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_names_the_path_and_keeps_the_old_file() {
        let dir = scratch("fail");
        std::fs::create_dir_all(dir.join("taken")).unwrap();
        // Renaming a file over a non-empty directory fails.
        std::fs::write(dir.join("taken/x"), b"x").unwrap();
        let err = write_atomic(&dir.join("taken"), b"data").unwrap_err();
        assert!(err.to_string().contains("taken"), "{err}");
        assert_eq!(std::fs::read(dir.join("taken/x")).unwrap(), b"x");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(left.len(), 1, "temporary file removed");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
