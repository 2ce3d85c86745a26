//! The shared off-policy training loop (SB3 2.2.1 `OffPolicyAlgorithm.learn`): collect
//! `train_freq` steps or episodes from the vectorised environments (random actions before
//! `learning_starts`), store them with their final observations, then `gradient_steps`
//! updates (−1: as many as environment steps were collected), with HER sampling when
//! configured. Every `log_interval` finished episodes a row of SB3's quantities is logged
//! (means over the last 100 episodes); every `eval_every` steps the deterministic policy is
//! evaluated on fresh targets; every `checkpoint_every` steps (and at the end) a checkpoint is
//! written into a new folder and renamed into place. At the end, the thesis's summary
//! (THESIS_CODE §2.2).

use std::collections::VecDeque;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::algorithm::{Lap, OffPolicyAlgorithm, TrainFreq, UpdateTimes};
use crate::her::{HerConfig, HerSampler};
use crate::reach::ReachVecEnv;
use crate::replay::{Batch, ReplayBuffer};
use crate::rng::{rng_from_seed, AgentRng, RngState};
use crate::tensorboard::EventWriter;
use crate::vec_env::{GoalObs, StepBuffers, VecEnv};
use crate::RlError;

/// What can stop a training run.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// An update failed (a non-finite loss), at this environment time step.
    #[error("at time step {step}: {source}")]
    Update {
        /// The environment time step.
        step: u64,
        /// The agent's error.
        source: RlError,
    },
    /// Anything else of the agent crate (files, shapes).
    #[error(transparent)]
    Rl(#[from] RlError),
    /// A log or checkpoint file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |source| TrainError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An environment whose episodes can be scored in metres.
pub trait EpisodeEnv: VecEnv {
    /// Distance from achieved to desired goal (m) at copy `i`'s last step.
    fn last_distance(&self, i: usize) -> f64;
}

impl EpisodeEnv for ReachVecEnv {
    fn last_distance(&self, i: usize) -> f64 {
        self.last_info()[i].distance
    }
}

/// One evaluated episode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// `is_success` at the end.
    pub success: bool,
    /// Σ reward.
    pub reward: f64,
    /// Steps.
    pub length: u32,
    /// Distance to the target at the last step (m).
    pub distance: f64,
}

/// How [`evaluate`] acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalActions {
    /// The deterministic policy ([`crate::Agent::act`] with `deterministic`): SB3's
    /// `EvalCallback`, the periodic evaluation during training.
    Deterministic,
    /// SB3's `predict` default ([`crate::Agent::act_predict`]): what the thesis's prediction
    /// test did (THESIS_CODE §2.3). Differs from `Deterministic` only for SAC, which samples.
    Predict,
}

/// Runs one episode on every copy of `env` (reset with `seed`), acting as `how` says, and
/// returns the rows, copy order.
pub fn evaluate<E: EpisodeEnv + ?Sized>(
    agent: &mut dyn OffPolicyAlgorithm,
    env: &mut E,
    seed: u64,
    how: EvalActions,
) -> crate::Result<Vec<EpisodeRow>> {
    evaluate_with(env, seed, &mut |flat, actions| match how {
        EvalActions::Deterministic => agent.act(flat, true, actions),
        EvalActions::Predict => agent.act_predict(flat, actions),
    })
}

/// A policy as [`evaluate_with`] calls it: N flat observation rows in, N action rows out.
pub type PolicyFn<'a> = dyn FnMut(&[f32], &mut [f32]) -> crate::Result<()> + 'a;

/// [`evaluate`] with any policy: `act(flat_obs, actions)` gets the N flat observation rows
/// (observation, achieved goal, desired goal) of all copies — those already finished
/// included, whose actions are ignored — and writes N action rows. The first error of `act`
/// ends the evaluation. Scripted yardsticks (a straight-line controller) are scored on
/// exactly the targets a trained policy gets with the same `seed`.
pub fn evaluate_with<E: EpisodeEnv + ?Sized>(
    env: &mut E,
    seed: u64,
    act: &mut PolicyFn<'_>,
) -> crate::Result<Vec<EpisodeRow>> {
    let spec = env.spec();
    let n = spec.num_envs;
    let mut obs = GoalObs::for_spec(&spec);
    let mut out = StepBuffers::new(&spec);
    env.reset(Some(seed), &mut obs);
    let mut flat = vec![0.0; n * spec.flat_obs_dim()];
    let mut actions = vec![0.0; n * spec.act_dim];
    let mut rows: Vec<Option<EpisodeRow>> = vec![None; n];
    let mut ret = vec![0.0f64; n];
    let mut len = vec![0u32; n];
    while rows.iter().any(Option::is_none) {
        obs.flatten_into(&mut flat);
        act(&flat, &mut actions)?;
        env.step(&actions, &mut out);
        for i in 0..n {
            if rows[i].is_some() {
                continue;
            }
            ret[i] += f64::from(out.rewards[i]);
            len[i] += 1;
            if out.done(i) {
                rows[i] = Some(EpisodeRow {
                    success: out.is_success[i],
                    reward: ret[i],
                    length: len[i],
                    distance: env.last_distance(i),
                });
            }
        }
        obs.clone_from(&out.obs);
    }
    Ok(rows.into_iter().map(|r| r.expect("all done")).collect())
}

/// Settings of the loop (the `[training]` section and what the run adds).
#[derive(Clone, Debug, PartialEq)]
pub struct TrainerConfig {
    /// Environment steps in all.
    pub total_timesteps: u64,
    /// Seed of environments and replay sampling.
    pub seed: u64,
    /// Steps between evaluations (0: none).
    pub eval_every: u64,
    /// Steps between checkpoints (0: at the end only).
    pub checkpoint_every: u64,
    /// Episodes between logged rows.
    pub log_interval: u64,
    /// Success-rate criterion of the summary.
    pub criterion: f64,
    /// Hindsight relabelling.
    pub her: Option<HerConfig>,
    /// Replay buffer in checkpoints.
    pub save_replay: bool,
    /// Write CSV logs.
    pub csv: bool,
    /// Write TensorBoard events.
    pub tensorboard: bool,
    /// Show a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

/// A logged row (SB3 `progress.csv`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LogRow {
    /// `time/total_timesteps`.
    pub step: u64,
    /// `time/episodes`.
    pub episodes: u64,
    /// `rollout/ep_rew_mean`.
    pub ep_rew_mean: f64,
    /// `rollout/ep_len_mean`.
    pub ep_len_mean: f64,
    /// `rollout/success_rate`.
    pub success_rate: f64,
    /// `train/actor_loss` of the last training round.
    pub actor_loss: Option<f64>,
    /// `train/critic_loss`.
    pub critic_loss: Option<f64>,
    /// `train/ent_coef`.
    pub ent_coef: Option<f64>,
    /// `time/fps`.
    pub fps: f64,
}

/// The thesis's summary of a training log (THESIS_CODE §2.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainSummary {
    /// The criterion.
    pub criterion: f64,
    /// `total_timesteps` of the first row with success rate ≥ criterion.
    pub first_step_at_criterion: Option<u64>,
    /// Wall-clock seconds of training when that row was logged.
    pub first_time_at_criterion_s: Option<f64>,
    /// Fraction of rows with success rate ≥ criterion.
    pub fraction_at_criterion: f64,
    /// Mean `ep_rew_mean` from the first such row to the end.
    pub mean_reward_from_criterion: Option<f64>,
    /// Mean `ep_len_mean` from the first such row to the end.
    pub mean_length_from_criterion: Option<f64>,
    /// min |critic_loss| over rows.
    pub min_abs_critic_loss: Option<f64>,
    /// min |actor_loss| over rows.
    pub min_abs_actor_loss: Option<f64>,
    /// Rows logged.
    pub rows: usize,
    /// Success rate of the last row.
    pub final_success_rate: Option<f64>,
    /// Time steps done.
    pub total_timesteps: u64,
    /// Updates done.
    pub n_updates: u64,
    /// Wall-clock seconds of training (all sessions of a resumed run).
    pub elapsed_s: f64,
    /// Time steps per second.
    pub steps_per_s: f64,
    /// Where this session's wall time went (absent in summaries written before it existed).
    #[serde(default)]
    pub time_breakdown: Option<TimeBreakdown>,
}

/// Seconds of wall time one training session spent in each part of the loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeBreakdown {
    /// Choosing actions (the actor's forward pass, exploration noise).
    pub act_s: f64,
    /// Stepping the environments.
    pub env_s: f64,
    /// Writing transitions into the replay buffer.
    pub replay_add_s: f64,
    /// Sampling minibatches (with HER relabelling).
    pub sample_s: f64,
    /// The updates, in all.
    pub update_s: f64,
    /// The updates, part by part.
    pub update: UpdateTimes,
    /// Evaluations on fresh targets.
    pub eval_s: f64,
    /// Checkpoints.
    pub checkpoint_s: f64,
    /// The whole session (the parts above plus logging and bookkeeping).
    pub total_s: f64,
}

/// THESIS_CODE §2.2 from logged rows (with wall times per row).
pub fn summarize(rows: &[LogRow], times: &[f64], criterion: f64) -> TrainSummary {
    let first = rows.iter().position(|r| r.success_rate >= criterion);
    let hits = rows.iter().filter(|r| r.success_rate >= criterion).count();
    let mean = |f: fn(&LogRow) -> f64| {
        first.map(|i| rows[i..].iter().map(f).sum::<f64>() / (rows.len() - i) as f64)
    };
    let min_abs = |f: fn(&LogRow) -> Option<f64>| {
        rows.iter()
            .filter_map(f)
            .map(f64::abs)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))))
    };
    TrainSummary {
        criterion,
        first_step_at_criterion: first.map(|i| rows[i].step),
        first_time_at_criterion_s: first.and_then(|i| times.get(i).copied()),
        fraction_at_criterion: if rows.is_empty() {
            0.0
        } else {
            hits as f64 / rows.len() as f64
        },
        mean_reward_from_criterion: mean(|r| r.ep_rew_mean),
        mean_length_from_criterion: mean(|r| r.ep_len_mean),
        min_abs_critic_loss: min_abs(|r| r.critic_loss),
        min_abs_actor_loss: min_abs(|r| r.actor_loss),
        rows: rows.len(),
        final_success_rate: rows.last().map(|r| r.success_rate),
        total_timesteps: 0,
        n_updates: 0,
        elapsed_s: 0.0,
        steps_per_s: 0.0,
        time_breakdown: None,
    }
}

/// Everything besides the agent and the replay buffer that a checkpoint holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrainerState {
    /// Environment time steps done.
    pub num_timesteps: u64,
    /// Episodes finished.
    pub episodes: u64,
    /// Last 100 episode returns, lengths and successes.
    pub ep_rewards: VecDeque<f64>,
    /// See `ep_rewards`.
    pub ep_lengths: VecDeque<f64>,
    /// See `ep_rewards`.
    pub ep_success: VecDeque<bool>,
    /// Replay-sampling RNG.
    pub rng: RngState,
    /// Number of sessions before this one (a resumed run reseeds its environments with it).
    pub session: u64,
    /// Next evaluation and checkpoint steps.
    pub next_eval: u64,
    /// See `next_eval`.
    pub next_checkpoint: u64,
    /// Evaluations done.
    pub evaluations: u64,
    /// Rows logged so far, with the wall time of each.
    pub rows: Vec<LogRow>,
    /// See `rows`.
    pub row_times: Vec<f64>,
    /// Wall-clock seconds of previous sessions.
    pub elapsed_before_s: f64,
    /// Burn version.
    pub burn_version: String,
    /// armgym version.
    pub armgym_version: String,
    /// Agent algorithm.
    pub algorithm: String,
    /// Updates done by the agent.
    pub n_updates: u64,
    /// The mean losses of the last training round (actor, critic, entropy coefficient), which
    /// the next log rows repeat until the next round (absent in checkpoints written before
    /// it was kept).
    #[serde(default)]
    pub last_losses: (Option<f64>, Option<f64>, Option<f64>),
}

/// The episodes running at a checkpoint (`env_state.json`, written with the replay buffer):
/// the environment's own state and each copy's return and length so far. With both, a resumed
/// run goes on exactly as the uninterrupted one would have.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunningEpisodes {
    env: serde_json::Value,
    returns: Vec<f64>,
    lengths: Vec<u64>,
}

/// Reads `env_state.json` when the checkpoint has one, checking it holds `n` environments'
/// returns and lengths (the environment's own part is checked when it is restored).
fn read_running_episodes(path: &Path, n: usize) -> Result<Option<RunningEpisodes>, TrainError> {
    if !path.is_file() {
        return Ok(None);
    }
    let bad = |message: String| RlError::Record {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let e: RunningEpisodes = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if e.returns.len() != n || e.lengths.len() != n {
        return Err(bad(format!(
            "{} returns and {} lengths for {n} environments",
            e.returns.len(),
            e.lengths.len()
        ))
        .into());
    }
    Ok(Some(e))
}

/// File names in a checkpoint folder.
const TRAINER_STATE_FILE: &str = "trainer_state.json";
const REPLAY_FILE: &str = "replay.bin";
const ENV_STATE_FILE: &str = "env_state.json";

/// The Burn version this crate is built against.
pub const BURN_VERSION: &str = "0.22.1";

/// Names of checkpoint folders: `step_<9 digits>`.
fn checkpoint_name(step: u64) -> String {
    format!("step_{step:09}")
}

/// The folder of a run directory that holds the final actor alone (`actor.bpk`), written at
/// the end of training.
pub const POLICY_DIR: &str = "policy";

/// The newest checkpoint folder of a run, if any.
pub fn latest_checkpoint(run_dir: &Path) -> Option<PathBuf> {
    let dir = run_dir.join("checkpoints");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("step_") && dir.join(n).join("trainer_state.json").is_file())
        .collect();
    names.sort();
    names.pop().map(|n| dir.join(n))
}

/// The training loop over one agent and its environments.
pub struct Trainer<'a, E: EpisodeEnv> {
    config: TrainerConfig,
    run_dir: PathBuf,
    agent: &'a mut dyn OffPolicyAlgorithm,
    env: &'a mut E,
    eval_env: Option<&'a mut E>,
    replay: ReplayBuffer,
    her: Option<HerSampler>,
    state: TrainerState,
    rng: AgentRng,
    csv: Option<std::fs::File>,
    eval_csv: Option<std::fs::File>,
    tb: Option<EventWriter>,
    times: TimeBreakdown,
    /// Return and length so far of each copy's running episode.
    ep_ret: Vec<f64>,
    ep_len: Vec<u64>,
    /// The running episodes of the checkpoint resumed from, restored when training starts.
    resumed_episodes: Option<(PathBuf, RunningEpisodes)>,
}

const CSV_HEADER: &str = "time/total_timesteps,time/episodes,time/fps,time/time_elapsed,\
rollout/ep_rew_mean,rollout/ep_len_mean,rollout/success_rate,train/actor_loss,\
train/critic_loss,train/ent_coef,train/n_updates";
const EVAL_HEADER: &str =
    "time/total_timesteps,eval/success_rate,eval/mean_reward,eval/mean_ep_length,eval/mean_distance";

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// Keeps the header and the complete rows whose first field is at most `step`. A row is
/// complete when it ends in a newline and has the header's number of fields: a run killed
/// while appending leaves at most one row that is not.
fn truncate_csv(path: &Path, step: u64) -> Result<(), TrainError> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let mut out = String::new();
    let mut fields = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let Some(line) = line.strip_suffix('\n') else {
            continue;
        };
        let n = line.split(',').count();
        let keep = if i == 0 {
            fields = n;
            true
        } else {
            n == fields
                && line
                    .split(',')
                    .next()
                    .and_then(|s| s.parse::<u64>().ok())
                    .is_some_and(|s| s <= step)
        };
        if keep {
            out.push_str(line);
            out.push('\n');
        }
    }
    crate::record::write_atomic(path, out.as_bytes())?;
    Ok(())
}

impl<'a, E: EpisodeEnv> Trainer<'a, E> {
    /// A fresh run writing into `run_dir` (created), or with `resume`, a run continuing from
    /// the checkpoint folder `resume` (agent, counters, RNG, logs cut back to its step).
    ///
    /// A checkpoint written with `save_replay` also holds the replay buffer and the running
    /// episodes, and the resumed run is then the uninterrupted one: same transitions, same
    /// updates, same logs (but for wall times). Without them the replay buffer starts empty
    /// and the environments are reseeded (new episodes, a stream that depends on the number
    /// of sessions).
    pub fn new(
        config: TrainerConfig,
        run_dir: &Path,
        agent: &'a mut dyn OffPolicyAlgorithm,
        env: &'a mut E,
        eval_env: Option<&'a mut E>,
        resume: Option<&Path>,
    ) -> Result<Self, TrainError> {
        std::fs::create_dir_all(run_dir).map_err(io_err(run_dir))?;
        let spec = env.spec();
        let schedule = agent.schedule();
        let (replay, state, resumed_episodes) = match resume {
            None => (
                ReplayBuffer::new(spec, schedule.buffer_size)?,
                TrainerState {
                    num_timesteps: 0,
                    episodes: 0,
                    ep_rewards: VecDeque::new(),
                    ep_lengths: VecDeque::new(),
                    ep_success: VecDeque::new(),
                    rng: RngState::of(&rng_from_seed(config.seed ^ 0x7261_6e64_5f72_706c)),
                    session: 0,
                    next_eval: config.eval_every,
                    next_checkpoint: config.checkpoint_every,
                    evaluations: 0,
                    rows: Vec::new(),
                    row_times: Vec::new(),
                    elapsed_before_s: 0.0,
                    burn_version: BURN_VERSION.into(),
                    armgym_version: env!("CARGO_PKG_VERSION").into(),
                    algorithm: agent.name().into(),
                    n_updates: 0,
                    last_losses: (None, None, None),
                },
                None,
            ),
            Some(ckpt) => {
                let path = ckpt.join(TRAINER_STATE_FILE);
                let text = std::fs::read_to_string(&path).map_err(io_err(&path))?;
                let mut state: TrainerState =
                    serde_json::from_str(&text).map_err(|e| RlError::Record {
                        path: path.clone(),
                        message: e.to_string(),
                    })?;
                agent.load(&ckpt.join("agent"))?;
                let replay_path = ckpt.join(REPLAY_FILE);
                let episodes_path = ckpt.join(ENV_STATE_FILE);
                let (replay, episodes) = if replay_path.is_file() {
                    let replay = ReplayBuffer::load(&replay_path)?;
                    if replay.spec() != spec {
                        return Err(RlError::Record {
                            path: replay_path,
                            message: format!(
                                "the buffer is for environments {:?}, the run has {spec:?}",
                                replay.spec()
                            ),
                        }
                        .into());
                    }
                    let episodes = read_running_episodes(&episodes_path, spec.num_envs)?
                        .map(|e| (episodes_path, e));
                    (replay, episodes)
                } else {
                    (ReplayBuffer::new(spec, schedule.buffer_size)?, None)
                };
                state.session += 1;
                for f in ["progress.csv", "eval.csv"] {
                    truncate_csv(&run_dir.join(f), state.num_timesteps)?;
                }
                (replay, state, episodes)
            }
        };
        let open = |name: &str, header: &str| -> Result<std::fs::File, TrainError> {
            let path = run_dir.join(name);
            let exists = path.is_file();
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&path)
                .map_err(io_err(&path))?;
            if !exists {
                writeln!(f, "{header}").map_err(io_err(&path))?;
            }
            Ok(f)
        };
        let csv = if config.csv {
            Some(open("progress.csv", CSV_HEADER)?)
        } else {
            None
        };
        let eval_csv = if config.csv && eval_env.is_some() && config.eval_every > 0 {
            Some(open("eval.csv", EVAL_HEADER)?)
        } else {
            None
        };
        let tb = if config.tensorboard {
            let dir = run_dir.join("tensorboard");
            Some(EventWriter::create(&dir).map_err(io_err(&dir))?)
        } else {
            None
        };
        Ok(Self {
            her: config.her.map(HerSampler::new),
            rng: state.rng.restore(),
            config,
            run_dir: run_dir.to_path_buf(),
            agent,
            env,
            eval_env,
            replay,
            csv,
            eval_csv,
            tb,
            state,
            times: TimeBreakdown::default(),
            ep_ret: vec![0.0; spec.num_envs],
            ep_len: vec![0; spec.num_envs],
            resumed_episodes,
        })
    }

    /// The counters and logs so far.
    pub fn state(&self) -> &TrainerState {
        &self.state
    }

    fn scalar(&mut self, tag: &str, step: u64, v: Option<f64>) -> Result<(), TrainError> {
        if let (Some(tb), Some(v)) = (self.tb.as_mut(), v) {
            let path = tb.path().to_path_buf();
            tb.scalar(tag, step, v).map_err(io_err(&path))?;
        }
        Ok(())
    }

    fn log_row(&mut self, elapsed: f64, fps: f64) -> Result<(), TrainError> {
        let s = &self.state;
        let n = s.ep_rewards.len().max(1) as f64;
        let row = LogRow {
            step: s.num_timesteps,
            episodes: s.episodes,
            ep_rew_mean: s.ep_rewards.iter().sum::<f64>() / n,
            ep_len_mean: s.ep_lengths.iter().sum::<f64>() / n,
            success_rate: s.ep_success.iter().filter(|&&b| b).count() as f64 / n,
            actor_loss: s.last_losses.0,
            critic_loss: s.last_losses.1,
            ent_coef: s.last_losses.2,
            fps,
        };
        if let Some(f) = self.csv.as_mut() {
            // One write per row: a run killed mid-row leaves one partial row at most.
            let line = format!(
                "{},{},{},{},{},{},{},{},{},{},{}\n",
                row.step,
                row.episodes,
                fps,
                elapsed,
                row.ep_rew_mean,
                row.ep_len_mean,
                row.success_rate,
                opt(row.actor_loss),
                opt(row.critic_loss),
                opt(row.ent_coef),
                self.agent.n_updates()
            );
            f.write_all(line.as_bytes())
                .map_err(io_err(&self.run_dir.join("progress.csv")))?;
        }
        let t = row.step;
        self.scalar("rollout/ep_rew_mean", t, Some(row.ep_rew_mean))?;
        self.scalar("rollout/ep_len_mean", t, Some(row.ep_len_mean))?;
        self.scalar("rollout/success_rate", t, Some(row.success_rate))?;
        self.scalar("train/actor_loss", t, row.actor_loss)?;
        self.scalar("train/critic_loss", t, row.critic_loss)?;
        self.scalar("train/ent_coef", t, row.ent_coef)?;
        let lr = self.agent.learning_rate();
        self.scalar("train/learning_rate", t, Some(lr))?;
        self.scalar("time/fps", t, Some(fps))?;
        self.state.rows.push(row);
        self.state.row_times.push(elapsed);
        Ok(())
    }

    fn run_eval(&mut self) -> Result<(), TrainError> {
        let Some(env) = self.eval_env.as_deref_mut() else {
            return Ok(());
        };
        let seed = self.config.seed.wrapping_add(0x0e7a_1000) ^ (self.state.evaluations << 20);
        let rows = evaluate(self.agent, env, seed, EvalActions::Deterministic)?;
        self.state.evaluations += 1;
        let n = rows.len() as f64;
        let sr = rows.iter().filter(|r| r.success).count() as f64 / n;
        let rew = rows.iter().map(|r| r.reward).sum::<f64>() / n;
        let len = rows.iter().map(|r| f64::from(r.length)).sum::<f64>() / n;
        let dist = rows.iter().map(|r| r.distance).sum::<f64>() / n;
        let t = self.state.num_timesteps;
        if let Some(f) = self.eval_csv.as_mut() {
            f.write_all(format!("{t},{sr},{rew},{len},{dist}\n").as_bytes())
                .map_err(io_err(&self.run_dir.join("eval.csv")))?;
        }
        self.scalar("eval/success_rate", t, Some(sr))?;
        self.scalar("eval/mean_reward", t, Some(rew))?;
        self.scalar("eval/mean_ep_length", t, Some(len))?;
        Ok(())
    }

    /// Writes a checkpoint folder `checkpoints/step_<N>` (built as `.partial-…`, then renamed)
    /// and keeps the newest two.
    pub fn checkpoint(&mut self, elapsed_now: f64) -> Result<PathBuf, TrainError> {
        for f in [self.csv.as_mut(), self.eval_csv.as_mut()]
            .into_iter()
            .flatten()
        {
            f.sync_data().map_err(io_err(&self.run_dir))?;
        }
        if let Some(tb) = self.tb.as_mut() {
            let p = tb.path().to_path_buf();
            tb.flush().map_err(io_err(&p))?;
        }
        let root = self.run_dir.join("checkpoints");
        let name = checkpoint_name(self.state.num_timesteps);
        let tmp = root.join(format!(".partial-{name}"));
        let fin = root.join(&name);
        let _ = std::fs::remove_dir_all(&tmp);
        let agent_dir = tmp.join("agent");
        std::fs::create_dir_all(&agent_dir).map_err(io_err(&agent_dir))?;
        self.agent.save(&agent_dir)?;
        if self.config.save_replay {
            self.replay.save(&tmp.join(REPLAY_FILE))?;
            if let Some(env) = self.env.save_state() {
                let episodes = RunningEpisodes {
                    env,
                    returns: self.ep_ret.clone(),
                    lengths: self.ep_len.clone(),
                };
                let json = serde_json::to_vec(&episodes).expect("episodes serialise");
                crate::record::write_atomic(&tmp.join(ENV_STATE_FILE), &json)?;
            }
        }
        let mut state = self.state.clone();
        state.rng = RngState::of(&self.rng);
        state.n_updates = self.agent.n_updates();
        state.elapsed_before_s = elapsed_now;
        let json = serde_json::to_vec_pretty(&state).expect("state serialises");
        crate::record::write_atomic(&tmp.join(TRAINER_STATE_FILE), &json)?;
        let _ = std::fs::remove_dir_all(&fin);
        std::fs::rename(&tmp, &fin).map_err(io_err(&fin))?;
        if let Ok(d) = std::fs::File::open(&root) {
            let _ = d.sync_all();
        }
        let mut names: Vec<String> = std::fs::read_dir(&root)
            .map_err(io_err(&root))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("step_"))
            .collect();
        names.sort();
        let keep = names.len().saturating_sub(2);
        for old in &names[..keep] {
            let _ = std::fs::remove_dir_all(root.join(old));
        }
        Ok(fin)
    }

    /// Runs until `total_timesteps` and returns the summary (also written to
    /// `summary.json`).
    pub fn train(&mut self) -> Result<TrainSummary, TrainError> {
        // The loop's own thread runs the updates (see `denormals`).
        crate::denormals::flush_denormals();
        let spec = self.env.spec();
        let n = spec.num_envs;
        let schedule = self.agent.schedule();
        let mut obs = GoalObs::for_spec(&spec);
        let mut out = StepBuffers::new(&spec);
        let env_seed = self
            .config
            .seed
            .wrapping_add(self.state.session.wrapping_mul(0x9e37_79b9));
        self.env.reset(Some(env_seed), &mut obs);
        match self.resumed_episodes.take() {
            Some((path, e)) => {
                self.env
                    .restore_state(&e.env, &mut obs)
                    .map_err(|err| RlError::Record {
                        path,
                        message: err.to_string(),
                    })?;
                self.ep_ret = e.returns;
                self.ep_len = e.lengths;
            }
            None => {
                self.ep_ret.iter_mut().for_each(|r| *r = 0.0);
                self.ep_len.iter_mut().for_each(|l| *l = 0);
            }
        }
        let mut flat = vec![0.0; n * spec.flat_obs_dim()];
        let mut actions = vec![0.0; n * spec.act_dim];
        let mut batch = Batch::new(schedule.batch_size, spec.flat_obs_dim(), spec.act_dim);
        let start = Instant::now();
        let start_steps = self.state.num_timesteps;
        let before = self.state.elapsed_before_s;
        let total = self.config.total_timesteps;
        let bar = if self.config.progress && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:30} {pos}/{len} steps {msg} [{elapsed_precise}<{eta_precise}]",
                )
                .expect("valid template"),
            );
            b.set_position(self.state.num_timesteps);
            b
        } else {
            indicatif::ProgressBar::hidden()
        };

        let updates_before = self.agent.update_times();
        while self.state.num_timesteps < total {
            let (mut steps, mut episodes) = (0u64, 0u64);
            loop {
                let mut clock = Lap::start();
                if (self.state.num_timesteps as usize) < schedule.learning_starts {
                    self.agent.act_random(&mut actions);
                } else {
                    obs.flatten_into(&mut flat);
                    self.agent.act(&flat, false, &mut actions)?;
                }
                self.times.act_s += clock.lap();
                self.env.step(&actions, &mut out);
                self.times.env_s += clock.lap();
                self.state.num_timesteps += n as u64;
                self.replay.add(&obs, &actions, &out)?;
                self.times.replay_add_s += clock.lap();
                steps += 1;
                let elapsed = start.elapsed().as_secs_f64();
                for i in 0..n {
                    self.ep_ret[i] += f64::from(out.rewards[i]);
                    self.ep_len[i] += 1;
                    if out.done(i) {
                        episodes += 1;
                        let s = &mut self.state;
                        s.episodes += 1;
                        for (q, v) in [
                            (&mut s.ep_rewards, self.ep_ret[i]),
                            (&mut s.ep_lengths, self.ep_len[i] as f64),
                        ] {
                            q.push_back(v);
                            if q.len() > 100 {
                                q.pop_front();
                            }
                        }
                        s.ep_success.push_back(out.is_success[i]);
                        if s.ep_success.len() > 100 {
                            s.ep_success.pop_front();
                        }
                        self.ep_ret[i] = 0.0;
                        self.ep_len[i] = 0;
                        if s.episodes.is_multiple_of(self.config.log_interval) {
                            let fps = (s.num_timesteps - start_steps) as f64 / elapsed.max(1e-9);
                            self.log_row(before + elapsed, fps)?;
                            if let Some(r) = self.state.rows.last() {
                                bar.set_message(format!(
                                    "{:.0} steps/s, success {:.2}",
                                    r.fps, r.success_rate
                                ));
                            }
                        }
                    }
                }
                obs.clone_from(&out.obs);
                bar.set_position(self.state.num_timesteps);
                if self.config.eval_every > 0 && self.state.num_timesteps >= self.state.next_eval {
                    let mut clock = Lap::start();
                    self.run_eval()?;
                    self.times.eval_s += clock.lap();
                    self.state.next_eval += self.config.eval_every;
                }
                let done = match schedule.train_freq {
                    TrainFreq::Steps(k) => steps >= k as u64,
                    TrainFreq::Episodes(k) => episodes >= k as u64,
                };
                if done {
                    break;
                }
            }
            if self.state.num_timesteps as usize > schedule.learning_starts {
                let gradient_steps = if schedule.gradient_steps >= 0 {
                    schedule.gradient_steps as u64
                } else {
                    steps * n as u64
                };
                self.agent.set_progress_remaining(
                    1.0 - self.state.num_timesteps as f64 / total.max(1) as f64,
                );
                self.train_round(gradient_steps, schedule.batch_size, &mut batch)?;
            }
            if self.config.checkpoint_every > 0
                && self.state.num_timesteps >= self.state.next_checkpoint
                && self.state.num_timesteps < total
            {
                let mut clock = Lap::start();
                self.checkpoint(before + start.elapsed().as_secs_f64())?;
                self.times.checkpoint_s += clock.lap();
                while self.state.next_checkpoint <= self.state.num_timesteps {
                    self.state.next_checkpoint += self.config.checkpoint_every;
                }
            }
        }
        bar.finish_and_clear();
        let elapsed = before + start.elapsed().as_secs_f64();
        self.checkpoint(elapsed)?;
        // The final actor alone, small enough to keep with a run's logs when its checkpoints go.
        let policy = self.run_dir.join(POLICY_DIR);
        std::fs::create_dir_all(&policy).map_err(io_err(&policy))?;
        self.agent.save_policy(&policy)?;
        let mut summary = summarize(
            &self.state.rows,
            &self.state.row_times,
            self.config.criterion,
        );
        summary.total_timesteps = self.state.num_timesteps;
        summary.n_updates = self.agent.n_updates();
        summary.elapsed_s = elapsed;
        summary.steps_per_s =
            (self.state.num_timesteps - start_steps) as f64 / start.elapsed().as_secs_f64();
        let (now, then) = (self.agent.update_times(), updates_before);
        self.times.update = UpdateTimes {
            targets_s: now.targets_s - then.targets_s,
            critic_s: now.critic_s - then.critic_s,
            actor_s: now.actor_s - then.actor_s,
            polyak_s: now.polyak_s - then.polyak_s,
        };
        self.times.total_s = start.elapsed().as_secs_f64();
        summary.time_breakdown = Some(self.times);
        let json = serde_json::to_vec_pretty(&summary).expect("summary serialises");
        crate::record::write_atomic(&self.run_dir.join("summary.json"), &json)?;
        Ok(summary)
    }

    fn train_round(
        &mut self,
        gradient_steps: u64,
        batch_size: usize,
        batch: &mut Batch,
    ) -> Result<(), TrainError> {
        let (mut critic, mut actor, mut ent) = (0.0f64, 0.0f64, 0.0f64);
        let (mut nc, mut na, mut ne) = (0u64, 0u64, 0u64);
        for _ in 0..gradient_steps {
            let mut clock = Lap::start();
            let sampled = match self.her.as_mut() {
                Some(her) => {
                    let env = &*self.env;
                    her.sample(
                        &self.replay,
                        batch_size,
                        &mut self.rng,
                        |a, d, o| env.compute_reward(a, d, o),
                        batch,
                    )
                }
                None => self.replay.sample(batch_size, &mut self.rng, batch),
            };
            self.times.sample_s += clock.lap();
            match sampled {
                Ok(()) => {}
                Err(RlError::EmptyBuffer(_)) => return Ok(()),
                Err(e) => return Err(e.into()),
            }
            let losses = self
                .agent
                .update(batch)
                .map_err(|source| TrainError::Update {
                    step: self.state.num_timesteps,
                    source,
                })?;
            self.times.update_s += clock.lap();
            critic += f64::from(losses.critic);
            nc += 1;
            if let Some(a) = losses.actor {
                actor += f64::from(a);
                na += 1;
            }
            if let Some(e) = losses.ent_coef {
                ent += f64::from(e);
                ne += 1;
            }
        }
        let mean = |s: f64, k: u64| (k > 0).then(|| s / k as f64);
        let last = &mut self.state.last_losses;
        *last = (
            mean(actor, na).or(last.0),
            mean(critic, nc).or(last.1),
            mean(ent, ne).or(last.2),
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncation_keeps_complete_rows_up_to_the_step() {
        let path = std::env::temp_dir().join(format!("armgym-trunc-{}.csv", std::process::id()));
        // Rows after the checkpoint at 20, a wrong-width row, and a row cut by a kill whose
        // first field ("1" of "100") would otherwise read as an early step.
        std::fs::write(&path, "step,a,b\n10,1,2\n20,3,4\n30,5,6\n15,7\n1").unwrap();
        truncate_csv(&path, 20).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,a,b\n10,1,2\n20,3,4\n"
        );
        std::fs::write(&path, "step,a,b\n10,1,2\n20,3").unwrap();
        truncate_csv(&path, 20).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,a,b\n10,1,2\n"
        );
        std::fs::remove_file(&path).ok();
    }

    fn row(step: u64, sr: f64, rew: f64, len: f64) -> LogRow {
        LogRow {
            step,
            episodes: 0,
            ep_rew_mean: rew,
            ep_len_mean: len,
            success_rate: sr,
            actor_loss: Some(-(step as f64)),
            critic_loss: Some(step as f64 * 0.1),
            ent_coef: None,
            fps: 0.0,
        }
    }

    #[test]
    fn summary_is_the_thesis_computation() {
        let rows = [
            row(100, 0.5, -2.0, 10.0),
            row(200, 0.99, -1.0, 6.0),
            row(300, 0.97, -0.5, 5.0),
            row(400, 1.0, -0.3, 4.0),
        ];
        let s = summarize(&rows, &[1.0, 2.0, 3.0, 4.0], 0.98);
        assert_eq!(s.first_step_at_criterion, Some(200));
        assert_eq!(s.first_time_at_criterion_s, Some(2.0));
        assert_eq!(s.fraction_at_criterion, 0.5);
        assert!((s.mean_reward_from_criterion.unwrap() - (-1.8 / 3.0)).abs() < 1e-12);
        assert!((s.mean_length_from_criterion.unwrap() - 5.0).abs() < 1e-12);
        assert_eq!(s.min_abs_critic_loss, Some(10.0));
        assert_eq!(s.min_abs_actor_loss, Some(100.0));
        let none = summarize(&rows, &[], 1.5);
        assert_eq!(none.first_step_at_criterion, None);
        assert_eq!(none.fraction_at_criterion, 0.0);
    }
}
