//! `armgym train [EXPERIMENT.toml] [--set section.key=value]… [--resume RUN_DIR] [--steps N]`:
//! trains an agent on an experiment (default: the embedded UR3 / E1 / TD3 experiment,
//! `experiments/ur3_e1_td3.toml`) into `results/<experiment>/<run-id>/`, and prints the
//! thesis's training summary as JSON.

use crate::error::InputError;
use crate::task_cmd;
use armgym_env::derive::{output, TaskChoice, BOX_FRACTION};
use armgym_rl::run::{self, RunError};
use armgym_rl::schema::apply_override;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The experiment `armgym train` runs without a file.
pub const DEFAULT_EXPERIMENT: &str = include_str!("../../../experiments/ur3_e1_td3.toml");

/// Arguments of `armgym train`.
#[derive(clap::Args, Debug)]
pub struct TrainArgs {
    /// Experiment file; without it, the embedded UR3 / E1 / TD3 experiment.
    pub experiment: Option<PathBuf>,
    /// Override a value: `section.key=value` (value as TOML; recorded in config.toml).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Continue the run in this directory from its newest checkpoint.
    #[arg(long, value_name = "RUN_DIR", conflicts_with = "experiment")]
    pub resume: Option<PathBuf>,
    /// Total time steps (overrides training.total_timesteps).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Run directory (default `<logging.dir>/<experiment>/seed<S>-<unix time>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Bad input (exit code 2) with this message.
pub(crate) fn input(e: impl std::fmt::Display) -> anyhow::Error {
    InputError(e.to_string()).into()
}

/// An experiment file's table and path; without a file, the embedded default experiment
/// (with the path it has in the repository).
pub(crate) fn read_experiment(file: Option<&Path>) -> anyhow::Result<(toml::Table, PathBuf)> {
    let (text, file) = match file {
        Some(f) => (
            std::fs::read_to_string(f)
                .map_err(|e| input(format!("{}: cannot read: {e}", f.display())))?,
            f.to_path_buf(),
        ),
        None => (
            DEFAULT_EXPERIMENT.to_string(),
            PathBuf::from("experiments/ur3_e1_td3.toml"),
        ),
    };
    let doc = toml::from_str(&text).map_err(|e| input(format!("{}: {e}", file.display())))?;
    Ok((doc, file))
}

/// A run's failure: configuration problems are bad input (exit code 2).
pub(crate) fn run_error(e: RunError) -> anyhow::Error {
    match e {
        RunError::Config(m) => input(m),
        RunError::Train(t) => anyhow::Error::from(t),
    }
}

/// The inline task to train on when the robot file lacks the experiment's task (`e1` or
/// `e2`): derived as `armgym task derive` does with the experiment's environment settings
/// (seed 0, 1 000 verification targets), said on stderr, and returned for the run's
/// `config.toml`. `None` when the experiment has an inline task or the file has the task.
fn derive_missing_task(resolved: &run::Resolved) -> anyhow::Result<Option<toml::Table>> {
    let e = &resolved.experiment;
    if e.task.is_some() {
        return Ok(None);
    }
    let name = e.environment.task.as_str();
    let (_, _, tasks) =
        armgym_env::load_robot_with_tasks(&e.robot_file).map_err(|err| input(err.to_string()))?;
    if tasks.iter().any(|t| t.name == name) {
        return Ok(None);
    }
    let (choice, arg) = match name {
        "e1" => (TaskChoice::E1, "e1"),
        "e2" => (TaskChoice::E2, "e2"),
        other => {
            return Err(input(format!(
                "{}: no task `{other}` (key `tasks.{other}`), and only `e1` and `e2` can be \
                 derived",
                e.robot_file.display()
            )))
        }
    };
    let (seed, samples) = (0, 1000);
    eprintln!(
        "armgym train: {} has no task `{name}`: deriving it (`{}`) …",
        e.robot_file.display(),
        task_cmd::derive_command(&e.robot_file, arg, seed, samples, BOX_FRACTION)
    );
    let d = task_cmd::derive_file(
        &e.robot_file,
        choice,
        seed,
        samples,
        BOX_FRACTION,
        e.environment.clone(),
    )?;
    let command = task_cmd::derive_command(&e.robot_file, arg, seed, samples, BOX_FRACTION);
    let table = output::inline_task(&d, name, &command)
        .ok_or_else(|| anyhow::anyhow!("the derivation returned no task `{name}`"))?;
    if let Some(t) = d.tasks().find(|t| t.task.name == name) {
        let s = &t.summary;
        eprintln!(
            "armgym train: derived task `{name}`: home {:?}, target box centre {:?} size {:?}, \
             straight-line success {:.3} on {} targets{}; recorded as [task] in the run's \
             config.toml",
            d.home.q,
            s.target[0],
            s.target[1],
            s.straight_success,
            s.samples,
            match (s.obstacle, s.detour_success) {
                (Some((c, r)), Some(ds)) =>
                    format!(", obstacle centre {c:?} radius {r}, detour success {ds:.3}"),
                _ => String::new(),
            }
        );
    }
    Ok(Some(table))
}

/// Runs the command.
pub fn run(args: &TrainArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let (mut doc, file, name, run_dir): (toml::Table, PathBuf, String, Option<PathBuf>) =
        match &args.resume {
            Some(dir) => {
                let file = dir.join("config.toml");
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| input(format!("{}: cannot read: {e}", file.display())))?;
                let doc =
                    toml::from_str(&text).map_err(|e| input(format!("{}: {e}", file.display())))?;
                (doc, file, String::new(), Some(dir.clone()))
            }
            None => {
                let (doc, file) = read_experiment(args.experiment.as_deref())?;
                let name = file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "experiment".into());
                (doc, file, name, args.out.clone())
            }
        };
    for s in &args.set {
        apply_override(&mut doc, s).map_err(input)?;
    }
    if let Some(steps) = args.steps {
        apply_override(&mut doc, &format!("training.total_timesteps={steps}")).map_err(input)?;
    }
    let mut resolved = run::resolve(doc.clone(), &file).map_err(input)?;
    if args.resume.is_none() {
        if let Some(task) = derive_missing_task(&resolved)? {
            doc.insert("task".into(), toml::Value::Table(task));
            resolved = run::resolve(doc, &file).map_err(input)?;
        }
    }
    let run_dir = run_dir.unwrap_or_else(|| {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        let id = format!("seed{}-{secs}", resolved.run.training.seed);
        run::default_run_dir(&resolved, &name, &id)
    });
    run::set_threads(resolved.run.training.threads);
    if args.resume.is_some() && !(args.set.is_empty() && args.steps.is_none()) {
        // Record the overrides of the resumed session too.
        let text = toml::to_string(&resolved.document)?;
        crate::files::write_atomic(&run_dir.join("config.toml"), text.as_bytes())?;
    }
    eprintln!("armgym train: run directory {}", run_dir.display());
    if args.resume.is_some() {
        if let Some(c) = armgym_rl::latest_checkpoint(&run_dir) {
            if !c.join("replay.bin").is_file() {
                eprintln!(
                    "armgym train: note: {} holds no replay buffer (training.save_replay = false): \
                     the buffer starts empty and the environments start new episodes, so this \
                     is not the run an uninterrupted one would have been",
                    c.display()
                );
            }
        }
    }
    let summary =
        run::train(&resolved, &run_dir, args.resume.is_some(), true).map_err(run_error)?;
    let mut json = serde_json::to_value(&summary)?;
    json["run_dir"] = serde_json::Value::String(run_dir.display().to_string());
    // The learning curves beside the logs; a run without progress.csv (logging.csv = false)
    // has none, and a drawing problem must not lose the summary of a finished run.
    if run_dir.join("progress.csv").is_file() {
        match crate::plot::write_curves(&run_dir) {
            Ok(path) => json["curves"] = serde_json::Value::String(path.display().to_string()),
            Err(e) => eprintln!("armgym train: warning: no curves.svg: {e:#}"),
        }
    }
    // The view of the delivered policy's episodes (logging.view); like the curves, a problem
    // here must not lose the summary of a finished run.
    if resolved.run.logging.view {
        let file = run_dir.join("view.html");
        match crate::view_cmd::write_run_view(
            &run_dir,
            resolved.run.training.eval_episodes.max(1),
            crate::view_cmd::DEFAULT_SEED,
            ActorArg::Auto,
            true,
            &file,
        ) {
            Ok(w) => json["view"] = serde_json::Value::String(w.file.display().to_string()),
            Err(e) => eprintln!("armgym train: warning: no view.html: {e:#}"),
        }
    }
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    if let Some(actor) = &summary.policy_actor {
        eprintln!(
            "armgym train: the run's policy is its {actor} actor ({}/policy; `armgym eval` and \
             `armgym predict` act with it by default, `--actor online|target` chooses)",
            run_dir.display()
        );
    }
    Ok(())
}

/// `--actor`: which of a trained agent's actors acts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ActorArg {
    /// The actor the run delivers: the one its validation chose (policy/delivered.json,
    /// `armgym deliver`), else the Polyak-averaged actor (DDPG's/TD3's target actor, SAC's
    /// averaged actor); a policy folder from before it was kept acts with its trained actor.
    #[default]
    Auto,
    /// The trained actor, as SB3's `predict` and the thesis's prediction tests.
    Online,
    /// The Polyak average of the trained actor's recent weights: DDPG/TD3's target actor,
    /// SAC's averaged actor (`agent.actor_average_tau`).
    Target,
}

impl ActorArg {
    /// The actor asked for; `None` for [`ActorArg::Auto`] (the run's delivered actor).
    pub fn weights(self) -> Option<armgym_rl::ActorWeights> {
        match self {
            ActorArg::Auto => None,
            ActorArg::Online => Some(armgym_rl::ActorWeights::Online),
            ActorArg::Target => Some(armgym_rl::ActorWeights::Target),
        }
    }
}

/// Reads `RUN_DIR` for the other commands, with the chosen actor acting; returns which actor
/// acts (`--actor auto` resolved per algorithm, said on stderr).
pub fn load(
    run_dir: &Path,
    actor: ActorArg,
) -> anyhow::Result<(
    run::Resolved,
    Box<dyn armgym_rl::OffPolicyAlgorithm>,
    armgym_rl::ActorWeights,
)> {
    let run::LoadedPolicy {
        resolved,
        agent,
        actor: acting,
        choice,
    } = run::load_policy_run(run_dir, actor.weights()).map_err(run_error)?;
    let why = match (choice, acting) {
        (run::ActorChoice::Asked, _) => None,
        (run::ActorChoice::Validated, armgym_rl::ActorWeights::Target) => {
            Some("its Polyak-averaged actor, chosen on validation targets")
        }
        (run::ActorChoice::Validated, armgym_rl::ActorWeights::Online) => {
            Some("its trained actor, chosen on validation targets over the averaged one")
        }
        (run::ActorChoice::Averaged, _) => Some("its Polyak-averaged actor"),
        (run::ActorChoice::NoAveragedCopy, _) => {
            Some("its trained actor: the policy folder has no actor_target.bpk")
        }
        (run::ActorChoice::OnlyActor, _) => Some("its only actor"),
    };
    if let Some(why) = why {
        eprintln!(
            "armgym: {} acts with the {} actor ({why}; --actor online|target chooses)",
            agent.name(),
            acting.name()
        );
    }
    Ok((resolved, agent, acting))
}
