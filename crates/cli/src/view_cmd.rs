//! `armgym view RUN_DIR [--episodes N] [--seed S] [--actor auto|online|target]
//! [--sample] [--out FILE]` and `armgym view ROBOT.toml [--input Q.csv] [--task NAME]
//! [--out FILE]`: one self-contained HTML page (no server, no network: three.js is embedded in
//! the binary) that shows the arm in 3-D and animates episodes ([`armgym_view`]).
//!
//! * A run directory: the trained policy acts as in `armgym predict` (`--actor`,
//!   `--sample`) for N episodes (default 10); episode i goes to the first target of
//!   environment i of a batch seeded with S (default 12345), i.e. the targets of
//!   `armgym eval --targets N --seed S`. Each shows its trail (the achieved goal), its
//!   B-spline smoothing as `armgym predict` computes it, the target, its end reason and final
//!   distance. Default `--out`: `RUN_DIR/view.html`.
//! * A robot file: the configurations of `--input` (CSV `q1,…,qn`, one frame per row; values
//!   outside the joint limits are shown as given, as `armgym fk` evaluates them) or, without
//!   it, the task's home (all zeros without a task); the task (`--task`, default the file's
//!   first task in name order; none if the file has no tasks) gives the Search and Target boxes
//!   and the obstacle. Default `--out`: `<robot file stem>-view.html` in the current directory.
//!
//! JSON on stdout: the file, its size, the episodes' outcomes and the seconds taken.

use crate::error::InputError;
use crate::train_cmd::ActorArg;
use armgym_view::{page, smoothed_path, PageOptions, Scene, ViewEpisode};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `armgym view`.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A run directory written by `armgym train`, or a robot file (`.toml`).
    pub path: PathBuf,
    /// Episodes of a run's policy (default 10).
    #[arg(long)]
    pub episodes: Option<usize>,
    /// Seed of a run's targets: episode i goes to environment i's first target of a batch
    /// seeded with it, as `armgym eval --seed S` (default 12345).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Which actor of a run acts: `auto` (the run's policy), `online` or `target`.
    #[arg(long, value_enum)]
    pub actor: Option<ActorArg>,
    /// How a run's policy acts: its mean action, or with `--sample` as the thesis (SAC
    /// samples).
    #[command(flatten)]
    pub actions: crate::actions_arg::ActionsArg,
    /// Joint configurations to show with a robot file (CSV `q1,…,qn`, one frame per row).
    #[arg(long, value_name = "Q.csv")]
    pub input: Option<PathBuf>,
    /// Task of a robot file whose boxes and obstacle to show (default: its first task).
    #[arg(long)]
    pub task: Option<String>,
    /// Output file (default `RUN_DIR/view.html`, or `<robot>-view.html`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Default number of a run's episodes.
const DEFAULT_EPISODES: usize = 10;
/// Default seed of a run's targets (`armgym eval`'s).
pub const DEFAULT_SEED: u64 = 12345;

/// What was written.
pub(crate) struct Written {
    pub file: PathBuf,
    pub bytes: usize,
    pub json: serde_json::Value,
}

/// Writes the view of `n` episodes of the policy of `run_dir` (see the module docs) to `out`.
pub(crate) fn write_run_view(
    run_dir: &Path,
    n: usize,
    seed: u64,
    actor: ActorArg,
    deterministic: bool,
    out: &Path,
) -> anyhow::Result<Written> {
    if n == 0 {
        return Err(InputError("--episodes must be at least 1".into()).into());
    }
    let (mut agent, acting, spec) = crate::predict_cmd::load_acting(run_dir, actor)?;
    let recorded = armgym_rl::record_episodes(agent.as_mut(), &spec, seed, n, deterministic)?;
    let successes = recorded.iter().filter(|e| e.success).count();
    let episodes: Vec<ViewEpisode> = recorded
        .into_iter()
        .enumerate()
        .map(|(i, e)| ViewEpisode {
            label: format!("episode {i}"),
            smoothed: smoothed_path(&e.path),
            target: Some(armgym_env::Env::new(spec.clone(), seed, i as u64).goal()),
            success: Some(e.success),
            end_reason: e.end_reason.map(str::to_string),
            final_distance: Some(e.final_distance),
            reward: Some(e.reward),
            joints: e.joints,
            path: e.path,
        })
        .collect();
    let task = spec.task();
    let title = format!(
        "{} {} {} ({} actor): {n} episodes, seed {seed}, {successes} successes",
        spec.robot().name(),
        task.name,
        agent.name(),
        acting.name()
    );
    let html = page(
        spec.robot(),
        &Scene::of_env(&spec),
        &episodes,
        &PageOptions::titled(&title),
    )?;
    crate::files::write_atomic(out, html.as_bytes())?;
    let rows: Vec<serde_json::Value> = episodes
        .iter()
        .map(|e| {
            serde_json::json!({
                "target": e.target,
                "steps": e.joints.len() - 1,
                "success": e.success,
                "end_reason": e.end_reason,
                "final_distance": e.final_distance,
            })
        })
        .collect();
    let json = serde_json::json!({
        "run_dir": run_dir.display().to_string(),
        "algorithm": agent.name(),
        "actor": acting.name(),
        "robot": spec.robot().name(),
        "task": task.name,
        "seed": seed,
        "episodes": n,
        "successes": successes,
        "episode_rows": rows,
    });
    Ok(Written {
        file: out.to_path_buf(),
        bytes: html.len(),
        json,
    })
}

/// Writes the view of a robot file's configurations (see the module docs) to `out`.
fn write_robot_view(
    robot_file: &Path,
    input: Option<&Path>,
    task_name: Option<&str>,
    out: &Path,
) -> anyhow::Result<Written> {
    let (robot, model, tasks) =
        armgym_env::load_robot_with_tasks(robot_file).map_err(|e| InputError(e.to_string()))?;
    let task = match task_name {
        Some(name) => Some(tasks.iter().find(|t| t.name == name).ok_or_else(|| {
            let names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
            InputError(format!(
                "--task {name}: {} has no [tasks.{name}] (its tasks: {})",
                robot_file.display(),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        })?),
        None => tasks.first(),
    };
    let (label, frames) = match input {
        Some(csv) => {
            let table = crate::csv::read_joints(csv, &robot)?;
            if table.rows.is_empty() {
                return Err(InputError(format!(
                    "{}: no configurations (one row of q1,…,q{} per frame expected)",
                    csv.display(),
                    robot.dof()
                ))
                .into());
            }
            let frames: Vec<Vec<f64>> = table.rows.into_iter().map(|r| r.values).collect();
            (csv.display().to_string(), frames)
        }
        None => match task {
            Some(t) => (format!("home {}", t.home_name), vec![t.home.to_vec()]),
            None => ("all joints 0".to_string(), vec![vec![0.0; robot.dof()]]),
        },
    };
    let episode =
        ViewEpisode::trajectory(&robot, &label, frames).map_err(|e| InputError(e.to_string()))?;
    let title = format!(
        "{}{}: {}",
        robot.name(),
        task.map(|t| format!(" {}", t.name)).unwrap_or_default(),
        label
    );
    let html = page(
        &robot,
        &Scene::new(&robot, &model, task),
        std::slice::from_ref(&episode),
        &PageOptions::titled(&title),
    )?;
    crate::files::write_atomic(out, html.as_bytes())?;
    let json = serde_json::json!({
        "robot_file": robot_file.display().to_string(),
        "robot": robot.name(),
        "task": task.map(|t| t.name.clone()),
        "frames": episode.joints.len(),
        "last_position": episode.path.last(),
    });
    Ok(Written {
        file: out.to_path_buf(),
        bytes: html.len(),
        json,
    })
}

/// Runs the command.
pub fn run(args: &ViewArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let start = Instant::now();
    let p = &args.path;
    let written = if p.is_dir() {
        if args.input.is_some() || args.task.is_some() {
            return Err(InputError(format!(
                "{}: --input and --task are for a robot file; a run directory shows its \
                 policy's episodes on its own task",
                p.display()
            ))
            .into());
        }
        let file = args.out.clone().unwrap_or_else(|| p.join("view.html"));
        write_run_view(
            p,
            args.episodes.unwrap_or(DEFAULT_EPISODES),
            args.seed.unwrap_or(DEFAULT_SEED),
            args.actor.unwrap_or_default(),
            args.actions.how().is_deterministic(),
            &file,
        )?
    } else if p.is_file() {
        if args.episodes.is_some()
            || args.seed.is_some()
            || args.actor.is_some()
            || args.actions != crate::actions_arg::ActionsArg::default()
        {
            return Err(InputError(format!(
                "{}: --episodes, --seed, --actor and --sample are for a run directory; \
                 a robot file shows --input's configurations",
                p.display()
            ))
            .into());
        }
        let file = args.out.clone().unwrap_or_else(|| {
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "robot".into());
            PathBuf::from(format!("{stem}-view.html"))
        });
        write_robot_view(p, args.input.as_deref(), args.task.as_deref(), &file)?
    } else {
        return Err(InputError(format!(
            "{}: no such file or directory (expected a run directory written by armgym train \
             or a robot file)",
            p.display()
        ))
        .into());
    };
    let mut json = written.json;
    json["out"] = written.file.display().to_string().into();
    json["bytes"] = written.bytes.into();
    json["seconds"] = start.elapsed().as_secs_f64().into();
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    Ok(())
}
