//! `armgym bench kinematics`: parses the options and runs [`armgym_bench::kinematics::run`]
//! (thesis Tables 5.1 and 5.3 and the IK of environment steps); the report goes to stdout, and
//! to `--out` when given.

use crate::bench_out::{emit, BenchCommonArgs};
use armgym_bench::kinematics::{run as bench, KinematicsOptions};
use std::io::Write;

/// Arguments of `armgym bench kinematics`.
#[derive(clap::Args, Debug)]
pub struct BenchKinematicsArgs {
    /// Random configurations per robot for the FK timings (thesis: 100 000).
    /// Default 100 000, or 500 with --quick.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Environment-step IK cases per robot and setting. Default 20 000, or 50 with --quick.
    #[arg(long)]
    pub ik_cases: Option<usize>,
    /// Timed passes over the FK samples per function (interleaved across the functions); the
    /// median pass is reported. Default 11, or 1 with --quick.
    #[arg(long)]
    pub repeats: Option<usize>,
    /// Seed, report file and robots directory.
    #[command(flatten)]
    pub common: BenchCommonArgs,
    /// Small sizes for smoke tests (500 samples, 50 IK cases, 1 pass); the timings are
    /// then only indicative.
    #[arg(long)]
    pub quick: bool,
}

/// Runs the benchmark, prints the report to `out` and writes it to `--out` when given.
pub fn run(args: &BenchKinematicsArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let report = bench(&KinematicsOptions {
        samples: args.samples,
        ik_cases: args.ik_cases,
        repeats: args.repeats,
        seed: args.common.seed,
        robots_dir: args.common.robots_dir(),
        quick: args.quick,
    });
    emit("kinematics", report, true, out, args.common.out.as_deref())
}
