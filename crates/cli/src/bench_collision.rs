//! `armgym bench collision`: parses the options and runs [`armgym_bench::collision::run`]
//! (thesis Table 5.2 and self-collision check times); the report goes to stdout, and to
//! `--out` when given.

use crate::bench_out::{emit, BenchCommonArgs};
use armgym_bench::collision::{run as bench, CollisionOptions};
use std::io::Write;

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
    /// Seed, report file and robots directory.
    #[command(flatten)]
    pub common: BenchCommonArgs,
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
        seed: args.common.seed,
        robots_dir: args.common.robots_dir(),
        quick: args.quick,
    });
    emit("collision", report, true, out, args.common.out.as_deref())
}
