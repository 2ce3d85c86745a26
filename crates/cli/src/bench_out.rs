//! What the bench commands share: their errors' exit codes and the optional report file.

use crate::error::InputError;
use armgym_bench::BenchError;
use std::path::Path;

/// A bench's error as the CLI reports it: input problems exit with 2.
pub fn bench_error(e: BenchError) -> anyhow::Error {
    match e {
        BenchError::Input(m) => InputError(m).into(),
        other => other.into(),
    }
}

/// Writes `report` to `path` when one was given (atomically, directories created) and says so
/// on stderr; without a path nothing is written.
pub fn emit(bench: &str, report: &str, path: Option<&Path>) -> anyhow::Result<()> {
    if let Some(path) = path {
        crate::files::write_atomic(path, report.as_bytes())?;
        eprintln!("bench {bench}: wrote {}", path.display());
    }
    Ok(())
}
