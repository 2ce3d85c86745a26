//! `armgym`: command-line front end of the armgym framework.
//!
//! Commands live one per file; this file only parses the command line, dispatches, and turns
//! errors into exit codes: 0 success, 2 bad input (usage errors from clap, and
//! [`error::InputError`]: malformed CSV or robot files, bad option values), 1 anything else.

mod actions_arg;
mod bench_collision;
mod bench_env;
mod bench_kinematics;
mod bench_out;
mod bench_train;
mod check_cmd;
mod collision_cmd;
mod csv;
mod deliver_cmd;
mod error;
mod eval_cmd;
mod files;
mod fk_cmd;
mod ik_cmd;
mod malloc;
mod plot;
mod predict_cmd;
mod report_cmd;
mod rollout_cmd;
mod sweep_cmd;
mod task_cmd;
mod train_cmd;
mod urdf_cmd;
mod view_cmd;
mod workspace_cmd;

use clap::{Parser, Subcommand};
use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

/// Deep reinforcement learning for serial robot arms: kinematics tools and benchmarks.
#[derive(Parser, Debug)]
#[command(name = "armgym", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Forward kinematics: joint configurations (CSV) to end-effector poses (CSV).
    Fk(fk_cmd::FkArgs),
    /// Inverse kinematics: target poses (CSV) and start configurations (CSV) to solutions (CSV).
    Ik(ik_cmd::IkArgs),
    /// URDF tools: `urdf export ROBOT.toml` gives the URDF of a robot file (DH table and
    /// collision boxes; `urdf ROBOT.toml` is the older spelling), `urdf import ROBOT.urdf` a
    /// robot file from a URDF serial chain.
    Urdf(urdf_cmd::UrdfArgs),
    /// Monte Carlo reachable workspace: sampled end-effector positions (CSV), three projections
    /// (SVG), bounding box and voxel volume (JSON on stdout).
    Workspace(workspace_cmd::WorkspaceArgs),
    /// Collision-model tools: `collision reduce` finds the self-collision pair list.
    Collision {
        #[command(subcommand)]
        what: collision_cmd::CollisionCommand,
    },
    /// Reach-task tools: `task derive` derives E1/E2 tasks from the arm alone.
    Task {
        #[command(subcommand)]
        what: task_cmd::TaskCommand,
    },
    /// Self-collision, obstacle and singularity flags (CSV) per configuration (CSV).
    Check(check_cmd::CheckArgs),
    /// Episodes of an experiment's reach environment with a scripted policy (CSV: episode,
    /// return, length, success, end reason).
    Rollout(rollout_cmd::RolloutArgs),
    /// Train an agent on an experiment (default: UR3, E1, TD3) into a run directory.
    Train(train_cmd::TrainArgs),
    /// The thesis's prediction test on a trained run (JSON, then a Markdown row).
    Eval(eval_cmd::EvalArgs),
    /// Chooses the actor a trained run delivers (trained or averaged) on validation targets:
    /// RUN_DIR/policy/delivered.json (`train` does it at the end of every run).
    Deliver(deliver_cmd::DeliverArgs),
    /// One episode of a trained run towards one target (default: the thesis's static target):
    /// the end-effector path, its cubic B-spline smoothing (JSON), path.csv, bspline.csv and
    /// predict.svg.
    Predict(predict_cmd::PredictArgs),
    /// A 3-D view of a run's episodes (or a robot file's configurations) in one self-contained
    /// HTML page: arm, collision boxes, task boxes, trails, B-spline paths.
    View(view_cmd::ViewArgs),
    /// Learning curves of a run (success rate, reward, episode length): RUN_DIR/curves.svg.
    Plot(plot::PlotArgs),
    /// Runs a sweep file's runs (experiments × grid variants × seeds) on a local pool or as a
    /// Slurm job array; resumable, each run ending in its prediction test.
    Sweep(sweep_cmd::SweepArgs),
    /// Statistics of run directories grouped by experiment and variant (median, IQM, bootstrap
    /// intervals) beside the thesis's tables: report.md, report.csv, SVG plots.
    Report(report_cmd::ReportArgs),
    /// Benchmarks that reproduce the thesis's tables: a Markdown report on stdout, and in a file
    /// with --out.
    Bench {
        #[command(subcommand)]
        what: Bench,
    },
}

#[derive(Subcommand, Debug)]
enum Bench {
    /// FK timings (thesis Table 5.1), IK along a trajectory (Table 5.3), IK environment steps.
    Kinematics(bench_kinematics::BenchKinematicsArgs),
    /// Colliders and pair reduction (thesis Table 5.2) with the time per self-collision check.
    Collision(bench_collision::BenchCollisionArgs),
    /// Reach environments stepped in parallel with random actions: steps/s, episodes, end
    /// reasons (JSON per configuration), with where the time goes and the proportional
    /// controller's success on every robot.
    Env(bench_env::BenchEnvArgs),
    /// A short training run of an experiment: steps/s, updates/s and where a training step's
    /// time goes (acting, environment, replay, sampling, the update's parts).
    Train(bench_train::BenchTrainArgs),
}

fn main() -> ExitCode {
    malloc::keep_freed_blocks();
    let cli = Cli::parse();
    // Commands write CSV through one buffered, locked handle: row-by-row `println!` would lock
    // and flush per line.
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let result = match &cli.command {
        Command::Fk(args) => fk_cmd::run(args, &mut out),
        Command::Ik(args) => ik_cmd::run(args, &mut out),
        Command::Urdf(args) => urdf_cmd::run(args, &mut out),
        Command::Workspace(args) => workspace_cmd::run(args, &mut out),
        Command::Bench {
            what: Bench::Kinematics(args),
        } => bench_kinematics::run(args, &mut out),
        Command::Bench {
            what: Bench::Collision(args),
        } => bench_collision::run(args, &mut out),
        Command::Bench {
            what: Bench::Env(args),
        } => bench_env::run(args, &mut out),
        Command::Bench {
            what: Bench::Train(args),
        } => bench_train::run(args, &mut out),
        Command::Rollout(args) => rollout_cmd::run(args, &mut out),
        Command::Collision { what } => collision_cmd::run(what, &mut out),
        Command::Task { what } => task_cmd::run(what, &mut out),
        Command::Check(args) => check_cmd::run(args, &mut out),
        Command::Train(args) => train_cmd::run(args, &mut out),
        Command::Eval(args) => eval_cmd::run(args, &mut out),
        Command::Deliver(args) => deliver_cmd::run(args, &mut out),
        Command::Predict(args) => predict_cmd::run(args, &mut out),
        Command::View(args) => view_cmd::run(args, &mut out),
        Command::Plot(args) => plot::run(args, &mut out),
        Command::Sweep(args) => sweep_cmd::run(args, &mut out),
        Command::Report(args) => report_cmd::run(args, &mut out),
    }
    .and_then(|()| out.flush().map_err(anyhow::Error::from));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `armgym fk … | head` closing the pipe early is not a failure worth a message.
            let broken_pipe = e
                .chain()
                .filter_map(|c| c.downcast_ref::<io::Error>())
                .any(|io| io.kind() == io::ErrorKind::BrokenPipe);
            if broken_pipe {
                return ExitCode::SUCCESS;
            }
            eprintln!("armgym: error: {e:#}");
            if e.downcast_ref::<error::InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
