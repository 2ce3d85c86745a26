//! What the bench commands share: their errors' exit codes and the optional report file.

use crate::error::InputError;
use armgym_bench::BenchError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Options the thesis-table benches (`bench kinematics`, `bench collision`) share.
#[derive(clap::Args, Debug)]
pub struct BenchCommonArgs {
    /// Seed of all random draws.
    #[arg(long, default_value_t = 2024)]
    pub seed: u64,
    /// Also write the Markdown report to this file (directories are created), e.g.
    /// results/bench/kinematics.md.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Directory holding the robot files (ur3.toml, …). Default: `robots` in the current
    /// directory if it exists, else the workspace's robots directory this binary was built
    /// from.
    #[arg(long)]
    pub robots_dir: Option<PathBuf>,
}

impl BenchCommonArgs {
    /// The robots directory to use.
    pub fn robots_dir(&self) -> PathBuf {
        armgym_bench::robots_dir(self.robots_dir.as_deref())
    }
}

/// A bench's error as the CLI reports it: input problems exit with 2.
fn bench_error(e: BenchError) -> anyhow::Error {
    match e {
        BenchError::Input(m) => InputError(m).into(),
        other => other.into(),
    }
}

/// Prints a bench's `report` to `out` (unless `print` is false) and writes it to `path` when
/// one was given (atomically, directories created), saying so on stderr; without a path no file
/// is written.
pub fn emit(
    bench: &str,
    report: Result<String, BenchError>,
    print: bool,
    out: &mut dyn Write,
    path: Option<&Path>,
) -> anyhow::Result<()> {
    let report = report.map_err(bench_error)?;
    if print {
        out.write_all(report.as_bytes())?;
    }
    if let Some(path) = path {
        crate::files::write_atomic(path, report.as_bytes())?;
        eprintln!("bench {bench}: wrote {}", path.display());
    }
    Ok(())
}
