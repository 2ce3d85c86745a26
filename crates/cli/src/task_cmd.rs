//! `armgym task derive ROBOT.toml [--task e1|e2|both] [--samples N] [--seed S] [--write]`:
//! reach tasks derived from the arm alone (`armgym_env::derive`), printed as robot-file TOML
//! followed by a one-line JSON summary, and with `--write` added to the robot file (comments
//! and layout kept, as `collision reduce --write` does).

use crate::error::InputError;
use crate::files::write_atomic;
use armgym_env::derive::{
    derive_tasks, output, Derivation, DeriveOptions, TaskChoice, BOX_FRACTION,
};
use armgym_env::{load_robot_with_tasks, EnvConfig};
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `armgym task …` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum TaskCommand {
    /// Derives a home, Target and Search boxes (E1) and an obstacle sphere (E2) from the arm
    /// alone — FK, IK, limits and the collision model (a reduced pair list too when the file
    /// stores none) — each verified by stepping the environment from the home; prints the
    /// TOML and a JSON summary (reachable share, straight-line and detour success, volumes).
    Derive(DeriveArgs),
}

/// Which tasks `--task` derives.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskArg {
    /// E1 (no obstacle).
    E1,
    /// E2 (obstacle).
    E2,
    /// Both.
    Both,
}

impl TaskArg {
    fn choice(self) -> TaskChoice {
        match self {
            TaskArg::E1 => TaskChoice::E1,
            TaskArg::E2 => TaskChoice::E2,
            TaskArg::Both => TaskChoice::Both,
        }
    }
    fn name(self) -> &'static str {
        match self {
            TaskArg::E1 => "e1",
            TaskArg::E2 => "e2",
            TaskArg::Both => "both",
        }
    }
}

/// Arguments of `armgym task derive`.
#[derive(clap::Args, Debug)]
pub struct DeriveArgs {
    /// Robot file (TOML): a DH table, limits, optionally colliders and pairs.
    pub robot: PathBuf,
    /// Which tasks to derive.
    #[arg(long, value_enum, default_value_t = TaskArg::Both)]
    pub task: TaskArg,
    /// Random targets each task is verified on.
    #[arg(long, default_value_t = 1000)]
    pub samples: usize,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Add `[homes] derived`, the `[tasks.*]` (and `[collision] pairs` when derived) to the
    /// robot file.
    #[arg(long)]
    pub write: bool,
    /// With --write: replace tasks and a `derived` home the file already has (else an error).
    #[arg(long, requires = "write")]
    pub replace: bool,
    /// Edge of the grid the Target box is chosen from, as a fraction of the arm's reach (the
    /// default gives boxes of the thesis's size relative to the arm).
    #[arg(long, default_value_t = BOX_FRACTION)]
    pub box_fraction: f64,
    /// Appended to the task names (`e1`, `e2`): `--suffix _derived` writes `[tasks.e1_derived]`
    /// beside a file's own `[tasks.e1]`, for an experiment's `environment.task`.
    #[arg(long, default_value = "")]
    pub suffix: String,
}

/// Runs a task subcommand.
pub fn run(cmd: &TaskCommand, out: &mut dyn Write) -> anyhow::Result<()> {
    match cmd {
        TaskCommand::Derive(args) => derive(args, out),
    }
}

/// The command line that reproduces a derivation (recorded in `source` keys).
pub fn derive_command(
    robot: &Path,
    task: &str,
    seed: u64,
    samples: usize,
    box_fraction: f64,
) -> String {
    format!(
        "armgym task derive {} --task {task} --seed {seed} --samples {samples} --box-fraction \
         {box_fraction}",
        robot.display()
    )
}

/// Derives the tasks of a robot file with the given environment settings; every failure is
/// bad input (exit code 2) naming the file.
pub fn derive_file(
    robot_file: &Path,
    tasks: TaskChoice,
    seed: u64,
    samples: usize,
    box_fraction: f64,
    config: EnvConfig,
) -> anyhow::Result<Derivation> {
    let (robot, model, _) =
        load_robot_with_tasks(robot_file).map_err(|e| InputError(e.to_string()))?;
    let options = DeriveOptions {
        seed,
        samples,
        box_fraction,
        tasks,
        config,
        ..DeriveOptions::default()
    };
    derive_tasks(&robot, &model, robot_file, &options).map_err(|e| InputError(e.to_string()).into())
}

fn derive(args: &DeriveArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.samples == 0 {
        return Err(InputError("--samples: expected at least 1".into()).into());
    }
    if !(args.box_fraction.is_finite() && args.box_fraction > 0.0 && args.box_fraction <= 2.0) {
        return Err(InputError(format!(
            "--box-fraction: expected a fraction of the reach in (0, 2], got {}",
            args.box_fraction
        ))
        .into());
    }
    if !args
        .suffix
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(InputError(format!(
            "--suffix: expected letters, digits, `_` or `-` (part of a TOML key), got `{}`",
            args.suffix
        ))
        .into());
    }
    let start = Instant::now();
    let mut d = derive_file(
        &args.robot,
        args.task.choice(),
        args.seed,
        args.samples,
        args.box_fraction,
        EnvConfig::default(),
    )?;
    let seconds = start.elapsed().as_secs_f64();
    for t in d.e1.iter_mut().chain(d.e2.iter_mut()) {
        t.task.name.push_str(&args.suffix);
        t.summary.name.push_str(&args.suffix);
    }
    let mut command = derive_command(
        &args.robot,
        args.task.name(),
        args.seed,
        args.samples,
        args.box_fraction,
    );
    if !args.suffix.is_empty() {
        command.push_str(&format!(" --suffix {}", args.suffix));
    }
    let text = output::robot_toml(&d, &command);
    let written = if args.write {
        write_into(&args.robot, &text, args.replace)?;
        true
    } else {
        false
    };
    write!(out, "{text}")?;
    let tasks: Vec<_> = d.tasks().map(|t| &t.summary).collect();
    let summary = json!({
        "file": args.robot.display().to_string(),
        "seed": args.seed,
        "samples": args.samples,
        "box_fraction": args.box_fraction,
        "seconds": seconds,
        "threads": armgym_env::rayon::current_num_threads(),
        "reach": d.reach,
        "home": d.home,
        "pairs": d.pairs,
        "grid_reachable_share": d.grid_reachable_share,
        "tasks": tasks,
        "e2_error": d.e2_error,
        "written": written,
    });
    writeln!(out, "{}", serde_json::to_string(&summary)?)?;
    if let Some(e) = &d.e2_error {
        out.flush()?;
        let done = if written { "written" } else { "printed" };
        return Err(InputError(format!("{e} (E1 was derived and {done})")).into());
    }
    Ok(())
}

/// The largest document position of any table in `table` (recursively), 0 when none.
fn last_position(table: &toml_edit::Table) -> isize {
    let mut last = table.position().unwrap_or(0);
    for (_, item) in table.iter() {
        match item {
            toml_edit::Item::Table(t) => last = last.max(last_position(t)),
            toml_edit::Item::ArrayOfTables(a) => {
                for t in a.iter() {
                    last = last.max(last_position(t));
                }
            }
            _ => {}
        }
    }
    last
}

/// Merges the derived sections into the robot file (atomically), then reads it back.
fn write_into(file: &Path, fragment: &str, replace: bool) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", file.display())))?;
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e| InputError(format!("{}: {e}", file.display())))?;
    let frag: toml_edit::DocumentMut = fragment.parse()?;
    // New tables go after everything the file has (their positions in the fragment would
    // interleave them with the file's own, e.g. between two `[[joints]]`).
    let mut next = last_position(doc.as_table()) + 1;
    let table_of =
        |doc: &mut toml_edit::DocumentMut, key: &str, next: &mut isize| -> anyhow::Result<()> {
            let item = doc.entry(key).or_insert_with(|| {
                let mut t = toml_edit::Table::new();
                t.set_position(Some(*next));
                *next += 1;
                toml_edit::Item::Table(t)
            });
            if item.as_table().is_none() {
                return Err(InputError(format!(
                    "{}: key `{key}`: expected a table [{key}]",
                    file.display()
                ))
                .into());
            }
            Ok(())
        };
    for (section, body) in frag.iter() {
        let Some(body) = body.as_table() else {
            continue;
        };
        table_of(&mut doc, section, &mut next)?;
        let target = doc[section]
            .as_table_mut()
            .ok_or_else(|| anyhow::anyhow!("[{section}] is a table"))?;
        if section == "tasks" {
            target.set_implicit(true);
        }
        for (key, value) in body.iter() {
            // `[collision]` keys (pairs, offset, source) are replaced as `collision reduce`
            // does; an existing home or task is only replaced when asked.
            let guarded = section == "homes" || section == "tasks";
            if guarded && target.contains_key(key) && !replace {
                return Err(InputError(format!(
                    "{}: key `{section}.{key}` exists: --write does not replace it (add \
                     --replace, or remove it first)",
                    file.display()
                ))
                .into());
            }
            let mut value = value.clone();
            if let Some(t) = value.as_table_mut() {
                t.set_position(Some(next));
                next += 1;
            }
            target.insert(key, value);
        }
    }
    write_atomic(file, doc.to_string().as_bytes())?;
    // What was written must read back as a valid robot file with these tasks.
    load_robot_with_tasks(file).map_err(|e| {
        anyhow::anyhow!(
            "{}: the written file does not read back: {e}",
            file.display()
        )
    })?;
    Ok(())
}
