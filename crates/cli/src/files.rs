//! Writing output files safely.

/// The workspace's one atomic write (temporary file, fsync, rename, fsync of the directory;
/// creates the directory): a reader, or a run killed midway, never sees a half-written file.
pub use armgym_env::write_atomic;
