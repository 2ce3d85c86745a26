//! Writing output files safely, and finding the shipped robot files.

use std::path::{Path, PathBuf};

/// The workspace's one atomic write (temporary file, fsync, rename, fsync of the directory;
/// creates the directory): a reader, or a run killed midway, never sees a half-written file.
pub use armgym_env::write_atomic;

/// The robots directory: the option, else `./robots`, else the one of the checkout this
/// binary was built from (so benches work from any directory).
pub fn robots_dir(opt: Option<&Path>) -> PathBuf {
    if let Some(d) = opt {
        return d.to_path_buf();
    }
    let local = PathBuf::from("robots");
    if local.is_dir() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}
