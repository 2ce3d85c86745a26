//! `armgym bench collision`: parses the options and runs [`armgym_bench::collision::run`]
//! (thesis Table 5.2 and self-collision check times); the report goes to stdout, and to
//! `--out` when given.

use crate::bench_out::{bench_error, emit};
use armgym_bench::collision::{run as bench, CollisionOptions};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym bench collision`.
#[derive(clap::Args, Debug)]
pub struct BenchCollisionArgs {
    /// Random configurations of the fresh pair reduction per robot (the thesis: 100 000).
    #[arg(long, default_value_t = 100_000)]
    pub reduce_samples: usize,
    /// Random configurations timed per robot.
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    /// Timed passes (interleaved across the variants); the median is reported.
    #[arg(long, default_value_t = 9)]
    pub repeats: usize,
    /// Seed of all draws.
    #[arg(long, default_value_t = 2024)]
    pub seed: u64,
    /// Also write the Markdown report to this file, e.g. results/bench/collision.md.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Directory holding the robot files. Default: `./robots`, else the checkout's.
    #[arg(long)]
    pub robots_dir: Option<PathBuf>,
    /// Small sizes for smoke tests (2 000 reduction samples, 500 timed, 1 pass).
    #[arg(long)]
    pub quick: bool,
}

/// Runs the benchmark, prints the report to `out` and writes it to `--out` when given.
pub fn run(args: &BenchCollisionArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let report = bench(&CollisionOptions {
        reduce_samples: args.reduce_samples,
        samples: args.samples,
        repeats: args.repeats,
        seed: args.seed,
        robots_dir: armgym_bench::robots_dir(args.robots_dir.as_deref()),
        quick: args.quick,
    })
    .map_err(bench_error)?;
    out.write_all(report.as_bytes())?;
    emit("collision", &report, args.out.as_deref())
}
