//! `armgym bench env`: parses the options and runs [`armgym_bench::env::run`] (reach
//! environments stepped in parallel with random actions, where a step's time goes, the
//! proportional controller on every robot). One JSON object per configuration goes to stdout;
//! the Markdown report goes to `--out` when given, else to stdout after the JSON lines.
//!
//! Without `--preset` and `--swept` it runs the standard set: the thesis's IK settings and the
//! fast preset, each without and with swept collision checks (8 samples). With either option it
//! runs that one configuration. All draws are seeded.

use crate::bench_out::emit;
use armgym_bench::env::{run as bench, EnvOptions};
use armgym_env::IkPreset;
use std::io::Write;
use std::path::PathBuf;

/// Which IK preset.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresetArg {
    /// 5 waypoints, E < 1e-30 (the thesis).
    Thesis,
    /// 1 waypoint, E < 1e-20.
    Fast,
}

impl PresetArg {
    fn preset(self) -> IkPreset {
        match self {
            PresetArg::Thesis => IkPreset::Thesis,
            PresetArg::Fast => IkPreset::Fast,
        }
    }
}

/// Arguments of `armgym bench env`.
#[derive(clap::Args, Debug)]
pub struct BenchEnvArgs {
    /// Robot: a file stem in the robots directory (`ur3`, `irb120`, …) or a robot file path.
    #[arg(long, default_value = "ur3")]
    pub robot: String,
    /// Task of the robot file (`e1`, `e2`).
    #[arg(long = "env", default_value = "e1")]
    pub task: String,
    /// Environments stepped together.
    #[arg(long, default_value_t = 256)]
    pub envs: usize,
    /// Environment steps in all (rounded up to a multiple of --envs).
    #[arg(long, default_value_t = 1_000_000)]
    pub steps: usize,
    /// Threads (default: the machine's cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// IK preset of a single run (default: the standard set).
    #[arg(long, value_enum)]
    pub preset: Option<PresetArg>,
    /// Swept collision samples per step of a single run (0 = off; default: the standard set).
    #[arg(long)]
    pub swept: Option<usize>,
    /// Seed of the environments and the actions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Targets per robot for the proportional-controller table (0: skip it).
    #[arg(long, default_value_t = 200)]
    pub controller_episodes: usize,
    /// Write the Markdown report to this file (e.g. results/bench/env.md) instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Directory holding the robot files. Default: `./robots`, else the checkout's.
    #[arg(long)]
    pub robots_dir: Option<PathBuf>,
}

/// Runs the benchmark: JSON lines to `out`, the report to `--out` or after them.
pub fn run(args: &BenchEnvArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let opts = EnvOptions {
        robot: args.robot.clone(),
        task: args.task.clone(),
        envs: args.envs,
        steps: args.steps,
        threads: args.threads,
        preset: args.preset.map(PresetArg::preset),
        swept: args.swept,
        seed: args.seed,
        controller_episodes: args.controller_episodes,
        robots_dir: armgym_bench::robots_dir(args.robots_dir.as_deref()),
    };
    let report = bench(&opts, out);
    emit("env", report, args.out.is_none(), out, args.out.as_deref())
}
