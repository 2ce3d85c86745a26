//! A training run from an experiment document: resolving the configuration, the run
//! directory (`<logging.dir>/<experiment>/<run-id>/` with the resolved `config.toml`),
//! building environments and agent, training, resuming, and loading a trained agent.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use armgym_env::{Experiment, RewardKind};

use crate::algorithms::{ActorWeights, OffPolicyAlgorithm};
use crate::error::TrainError;
use crate::goal_env::reach::ReachVecEnv;
use crate::goal_env::GoalVecEnv;
use crate::schema::RunConfig;
use crate::train::checkpoint::{latest_checkpoint, POLICY_DIR};
use crate::train::hooks::{NoHooks, TrainHooks};
use crate::train::summary::TrainSummary;
use crate::train::trainer::{Trainer, TrainerConfig};

/// A resolved experiment: the document (overrides applied), the robot and environment, and
/// the agents' sections.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The whole document as it will be written to `config.toml`.
    pub document: toml::Table,
    /// Robot and environment.
    pub experiment: Experiment,
    /// Agent, training, logging.
    pub run: RunConfig,
}

/// Resolves an experiment document read from `file` (which anchors a relative robot path).
///
/// The resolved document is the experiment written out in full: the robot file as found,
/// every key of `[environment]` (IK settings included; `reward` only when given, else it
/// follows the task), of `[agent]` (the algorithm's every setting, and `her` when configured)
/// and of `[training]` and `[logging]` — so a run's `config.toml` reads the same after a
/// default changes. Resolving a resolved document gives it back unchanged.
///
/// # Errors
/// A message naming the file and the bad key.
pub fn resolve(document: toml::Table, file: &Path) -> Result<Resolved, String> {
    let text = toml::to_string(&document).map_err(|e| e.to_string())?;
    let experiment = Experiment::parse(&text, file).map_err(|e| e.to_string())?;
    let run = RunConfig::from_sections(&experiment.agent_sections)
        .map_err(|e| format!("{}: {e}", file.display()))?;
    let preset = document
        .get("agent")
        .and_then(|a| a.get("preset"))
        .cloned()
        .unwrap_or_else(|| toml::Value::String("thesis".into()));
    let document = explicit_document(&experiment, &run, preset).map_err(|e| {
        format!(
            "{}: cannot write the resolved configuration: {e}",
            file.display()
        )
    })?;
    Ok(Resolved {
        document,
        experiment,
        run,
    })
}

fn table<T: serde::Serialize>(value: &T) -> Result<toml::Table, String> {
    match toml::Value::try_from(value).map_err(|e| e.to_string())? {
        toml::Value::Table(t) => Ok(t),
        other => Err(format!("expected a table, got {other}")),
    }
}

/// [`resolve`]'s document: every section written out from the parsed values.
fn explicit_document(
    experiment: &Experiment,
    run: &RunConfig,
    preset: toml::Value,
) -> Result<toml::Table, String> {
    use crate::schema::AlgorithmConfig;
    let mut agent = match &run.algorithm {
        AlgorithmConfig::Td3(c) => table(c)?,
        AlgorithmConfig::Ddpg(c) => table(c)?,
        AlgorithmConfig::Sac(c) => table(c)?,
    };
    agent.insert(
        "algorithm".into(),
        toml::Value::String(run.algorithm.name().into()),
    );
    agent.insert("preset".into(), preset);
    if let Some(her) = &run.her {
        agent.insert("her".into(), toml::Value::Table(table(her)?));
    }
    let mut robot = toml::Table::new();
    // The robot file as found, so `config.toml` in a run directory resolves it too.
    robot.insert(
        "file".into(),
        toml::Value::String(experiment.robot_file.display().to_string()),
    );
    let mut doc = toml::Table::new();
    doc.insert("robot".into(), toml::Value::Table(robot));
    // An inline task (one `armgym train` derived for a robot file without it) travels with
    // the run, so that `config.toml` rebuilds the same environment.
    if let Some(task) = &experiment.task {
        doc.insert("task".into(), toml::Value::Table(task.clone()));
    }
    doc.insert(
        "environment".into(),
        toml::Value::Table(table(&experiment.environment.explicit())?),
    );
    doc.insert("agent".into(), toml::Value::Table(agent));
    doc.insert("training".into(), toml::Value::Table(table(&run.training)?));
    doc.insert("logging".into(), toml::Value::Table(table(&run.logging)?));
    Ok(doc)
}

/// The environment definition of a resolved experiment.
///
/// # Errors
/// The environment crate's message.
pub fn env_spec(resolved: &Resolved) -> Result<Arc<armgym_env::EnvSpec>, String> {
    resolved
        .experiment
        .spec()
        .map(Arc::new)
        .map_err(|e| e.to_string())
}

/// The summary criterion: `training.criterion`, else 0.98 for E1 and 0.80 for E2.
pub fn criterion(resolved: &Resolved, spec: &armgym_env::EnvSpec) -> f64 {
    resolved
        .run
        .training
        .criterion
        .unwrap_or(match spec.reward_kind() {
            RewardKind::E1 => 0.98,
            RewardKind::E2 => 0.80,
        })
}

/// A fresh agent for a resolved experiment.
///
/// # Errors
/// Invalid agent settings.
pub fn build_agent(
    resolved: &Resolved,
    env: &ReachVecEnv,
) -> crate::Result<Box<dyn OffPolicyAlgorithm>> {
    let s = env.spec();
    resolved.run.algorithm.build(
        s.flat_obs_dim(),
        s.act_dim,
        resolved.run.training.seed,
        &crate::default_device(),
    )
}

/// Sets the size of rayon's global pool (environments and Burn's CPU backend) once, and makes
/// its workers and the calling thread flush subnormal floats to zero
/// ([`crate::parallel::denormals::flush_denormals`]: Adam's decaying moments would otherwise slow the
/// updates several times over). `threads = 0` keeps rayon's default size.
pub fn set_threads(threads: usize) {
    crate::parallel::denormals::flush_denormals();
    let mut pool = armgym_env::rayon::ThreadPoolBuilder::new()
        .start_handler(|_| crate::parallel::denormals::flush_denormals());
    if threads > 0 {
        pool = pool.num_threads(threads);
    }
    let _ = pool.build_global();
}

/// Trains a resolved experiment in `run_dir`, or resumes the run there when `resume`.
/// A fresh run writes `config.toml` first; a finished one ends by choosing the actor it
/// delivers on validation targets ([`crate::delivery::deliver`]: `policy/delivered.json`, and
/// the summary's `policy_actor`).
///
/// The whole loop runs on a thread of rayon's global pool ([`set_threads`] sizes it), not on
/// the caller's: each parallel section (the critic heads, the environments) is then split
/// among the pool's own threads instead of handed to them and waited for, which made a
/// one-thread TD3 update about 40 % slower (results/bench/train.md) — and the pool's other
/// workers poll for work instead of sleeping ([`crate::parallel::warm_pool`]).
///
/// # Errors
/// [`TrainError`] (a non-finite loss names the time step), or a configuration message.
pub fn train(
    resolved: &Resolved,
    run_dir: &Path,
    resume: bool,
    progress: bool,
) -> Result<TrainSummary, RunError> {
    train_with_hooks(resolved, run_dir, resume, progress, &mut NoHooks)
}

/// [`train`], telling `hooks` of every step, collection round, evaluation and checkpoint
/// ([`TrainHooks`]; they run on the training thread, hence `Send`).
///
/// # Errors
/// As [`train`].
pub fn train_with_hooks(
    resolved: &Resolved,
    run_dir: &Path,
    resume: bool,
    progress: bool,
    hooks: &mut (dyn TrainHooks + Send),
) -> Result<TrainSummary, RunError> {
    crate::parallel::warm_pool::with_warm_workers(|| {
        train_on_this_thread(resolved, run_dir, resume, progress, hooks)
    })
}

/// [`train`] on the calling thread.
fn train_on_this_thread(
    resolved: &Resolved,
    run_dir: &Path,
    resume: bool,
    progress: bool,
    hooks: &mut dyn TrainHooks,
) -> Result<TrainSummary, RunError> {
    let spec = env_spec(resolved).map_err(RunError::Config)?;
    let t = &resolved.run.training;
    let checkpoint = if resume {
        Some(latest_checkpoint(run_dir).ok_or_else(|| {
            RunError::Config(format!(
                "{}: no checkpoint to resume from (checkpoints/step_*)",
                run_dir.display()
            ))
        })?)
    } else {
        std::fs::create_dir_all(run_dir)
            .map_err(|e| RunError::Config(format!("{}: cannot create: {e}", run_dir.display())))?;
        let text = toml::to_string(&resolved.document).expect("a TOML table serialises");
        crate::record::write_atomic(&run_dir.join("config.toml"), text.as_bytes())
            .map_err(|e| RunError::Train(e.into()))?;
        None
    };
    let mut env = ReachVecEnv::new(spec.clone(), t.n_envs, t.seed);
    let mut eval_env =
        (t.eval_every > 0).then(|| ReachVecEnv::new(spec.clone(), t.eval_episodes, t.seed));
    let mut agent = build_agent(resolved, &env).map_err(|e| RunError::Config(e.to_string()))?;
    let config = TrainerConfig {
        total_timesteps: t.total_timesteps,
        seed: t.seed,
        eval_every: t.eval_every,
        checkpoint_every: t.checkpoint_every,
        log_interval: t.log_interval,
        criterion: criterion(resolved, &spec),
        her: resolved.run.her,
        save_replay: t.save_replay,
        stop_at_criterion: t.stop_at_criterion,
        csv: resolved.run.logging.csv,
        tensorboard: resolved.run.logging.tensorboard,
        progress,
    };
    let mut trainer = Trainer::new(
        config,
        run_dir,
        agent.as_mut(),
        &mut env,
        eval_env.as_mut(),
        checkpoint.as_deref(),
    )?;
    let mut summary = trainer.train_with_hooks(hooks)?;
    drop(trainer);
    // Which of its actors the run delivers, chosen on held-out validation targets
    // (crate::delivery); the summary the trainer wrote said the averaged one.
    if let Some(delivery) = crate::delivery::deliver(run_dir)? {
        summary.policy_actor = Some(delivery.actor.clone());
        let json = serde_json::to_vec_pretty(&summary).expect("summary serialises");
        crate::record::write_atomic(&run_dir.join("summary.json"), &json)
            .map_err(|e| RunError::Train(e.into()))?;
    }
    Ok(summary)
}

/// A run directory's configuration: its `config.toml` (the resolved experiment `train`
/// wrote), resolved again — no agent built, no weights read.
///
/// # Errors
/// A message naming `config.toml` when it cannot be read, parsed or resolved.
pub fn read_run_config(run_dir: &Path) -> Result<Resolved, RunError> {
    let config = run_dir.join("config.toml");
    let text = std::fs::read_to_string(&config)
        .map_err(|e| RunError::Config(format!("{}: cannot read: {e}", config.display())))?;
    let doc: toml::Table = toml::from_str(&text)
        .map_err(|e| RunError::Config(format!("{}: {e}", config.display())))?;
    resolve(doc, &config).map_err(RunError::Config)
}

/// Loads the newest checkpoint's agent of a run directory, with its resolved experiment; a run
/// without checkpoints (a committed result keeps only its final policy) loads
/// `policy/actor.bpk`, enough to act and evaluate. With [`ActorWeights::Target`] the target
/// actor's weights (`actor_target.bpk` of the checkpoint or policy folder) act instead.
///
/// # Errors
/// A message naming what is missing or invalid (a policy folder from before target actors were
/// kept has no `actor_target.bpk`; SAC with `actor_average_tau = 0` has no target actor).
///
/// The actor is always chosen here; [`load_policy_run`] loads the one the run delivers
/// (the Polyak-averaged actor: DDPG's/TD3's target actor, SAC's averaged actor) when the
/// caller has no preference.
pub fn load_run(
    run_dir: &Path,
    actor: ActorWeights,
) -> Result<(Resolved, Box<dyn OffPolicyAlgorithm>), RunError> {
    let resolved = read_run_config(run_dir)?;
    let spec = env_spec(&resolved).map_err(RunError::Config)?;
    let env = ReachVecEnv::new(spec, 1, 0);
    let mut agent = build_agent(&resolved, &env).map_err(|e| RunError::Config(e.to_string()))?;
    if actor == ActorWeights::Target && !agent.has_target_actor() {
        return Err(RunError::Config(format!(
            "{}: {} keeps no target actor (only target critics; SAC with \
             agent.actor_average_tau = 0): evaluate its online actor",
            run_dir.display(),
            agent.name()
        )));
    }
    // A run's newest checkpoint; else the final policy alone (a committed run keeps only that).
    let checkpoint = latest_checkpoint(run_dir);
    let dir = if let Some(ckpt) = &checkpoint {
        let dir = ckpt.join("agent");
        agent.load(&dir).map_err(|e| RunError::Train(e.into()))?;
        if actor == ActorWeights::Online {
            return Ok((resolved, agent));
        }
        dir
    } else {
        run_dir.join(POLICY_DIR)
    };
    let file = dir.join(actor.file());
    if !file.is_file() {
        let why = if checkpoint.is_some() {
            format!("the newest checkpoint has no {} actor", actor.name())
        } else {
            format!(
                "no checkpoint (checkpoints/step_*) and no {} policy",
                actor.name()
            )
        };
        return Err(RunError::Config(format!(
            "{}: {why} ({})",
            run_dir.display(),
            file.display()
        )));
    }
    agent
        .load_policy(&dir, actor)
        .map_err(|e| RunError::Train(e.into()))?;
    Ok((resolved, agent))
}

/// Why an actor acts in a run loaded by [`load_policy_run`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActorChoice {
    /// The caller named it.
    Asked,
    /// The run's `policy/delivered.json` names it: chosen on validation targets when training
    /// ended ([`crate::delivery`]).
    Validated,
    /// No recorded delivery: the Polyak-averaged actor (DDPG's/TD3's target actor, SAC's
    /// averaged actor), [`ActorWeights::delivered`].
    Averaged,
    /// No recorded delivery and no averaged actor in the weights (a checkpoint or policy folder
    /// from before it was kept: no `actor_target.bpk`): the trained actor.
    NoAveragedCopy,
    /// The agent keeps one actor only (SAC with `agent.actor_average_tau = 0`).
    OnlyActor,
}

/// A run loaded to act ([`load_policy_run`]): its configuration, its agent with `actor`
/// acting, and why that actor.
pub struct LoadedPolicy {
    /// The run's resolved configuration (`config.toml`).
    pub resolved: Resolved,
    /// The agent, its acting actor's weights loaded.
    pub agent: Box<dyn OffPolicyAlgorithm>,
    /// Which actor acts.
    pub actor: ActorWeights,
    /// Why it does.
    pub choice: ActorChoice,
}

/// Loads a run's agent as [`load_run`] does, with `actor` acting, or without one (`None`) the
/// actor the run delivers: the one its `policy/delivered.json` names (chosen on validation
/// targets when training ended, [`crate::delivery`]), else [`ActorWeights::delivered`]
/// (DDPG's and TD3's target actor, SAC's averaged actor). A run whose checkpoint or policy
/// folder predates the averaged actor (no `actor_target.bpk`) delivers its trained actor;
/// [`LoadedPolicy::choice`] says which case it was. An explicit `Some(actor)` is exactly
/// [`load_run`].
///
/// # Errors
/// As [`load_run`], and a `policy/delivered.json` that cannot be read
/// ([`crate::delivery::read_delivery`]).
pub fn load_policy_run(
    run_dir: &Path,
    actor: Option<ActorWeights>,
) -> Result<LoadedPolicy, RunError> {
    let loaded = |(resolved, agent), actor, choice| LoadedPolicy {
        resolved,
        agent,
        actor,
        choice,
    };
    if let Some(actor) = actor {
        return Ok(loaded(load_run(run_dir, actor)?, actor, ActorChoice::Asked));
    }
    if let Some(delivery) = crate::delivery::read_delivery(run_dir)? {
        let actor = delivery.weights().map_err(RunError::Config)?;
        return Ok(loaded(
            load_run(run_dir, actor)?,
            actor,
            ActorChoice::Validated,
        ));
    }
    // Else it depends on the algorithm and on what its newest weights hold.
    let (resolved, mut agent) = load_run(run_dir, ActorWeights::Online)?;
    if !agent.has_target_actor() {
        return Ok(loaded(
            (resolved, agent),
            ActorWeights::Online,
            ActorChoice::OnlyActor,
        ));
    }
    let dir = match latest_checkpoint(run_dir) {
        Some(ckpt) => ckpt.join("agent"),
        None => run_dir.join(POLICY_DIR),
    };
    if !dir.join(ActorWeights::Target.file()).is_file() {
        let choice = ActorChoice::NoAveragedCopy;
        return Ok(loaded((resolved, agent), ActorWeights::Online, choice));
    }
    // The averaged actor's weights over the loaded ones: what load_run(Target) loads.
    agent
        .load_policy(&dir, ActorWeights::Target)
        .map_err(|e| RunError::Train(e.into()))?;
    Ok(loaded(
        (resolved, agent),
        ActorWeights::Target,
        ActorChoice::Averaged,
    ))
}

/// The default run directory `<logging.dir>/<name>/<run-id>`.
pub fn default_run_dir(resolved: &Resolved, name: &str, run_id: &str) -> PathBuf {
    resolved.run.logging.dir.join(name).join(run_id)
}

/// What a run can fail with: bad input (exit code 2 in the CLI) or a failure while training.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The configuration or a path the user gave.
    #[error("{0}")]
    Config(String),
    /// Training failed.
    #[error(transparent)]
    Train(#[from] TrainError),
}
