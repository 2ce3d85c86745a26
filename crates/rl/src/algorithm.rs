//! What every off-policy agent shares (SB3's `BasePolicy` / `OffPolicyAlgorithm` layering, cut
//! down): the [`Agent`] that acts, the [`OffPolicyAlgorithm`] that learns from replayed
//! batches, the training schedule a trainer reads from it, and small helpers the updates use.

use std::path::Path;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError};
use crate::record::write_atomic;
use crate::replay::Batch;
use crate::rng::{AgentRng, RngState};
use crate::tensors::{column, matrix};

/// Something that maps observations to actions.
pub trait Agent {
    /// Length of a flat observation.
    fn obs_dim(&self) -> usize;

    /// Length of an action.
    fn act_dim(&self) -> usize;

    /// Actions for a batch of flat observations (`rows × obs_dim`, row-major) into
    /// `actions` (`rows × act_dim`). `deterministic`: the policy's mean action, no exploration
    /// (evaluation); otherwise the exploring action used for collecting experience (the
    /// algorithm's own noise, then the configured action noise and random actions).
    fn act(&mut self, obs: &[f32], deterministic: bool, actions: &mut [f32]) -> Result<()>;

    /// Actions as SB3's `predict(obs)` gives them by default (`deterministic=False`), which is
    /// how the thesis's prediction scripts acted (THESIS_CODE §2.3): a stochastic policy (SAC)
    /// samples from its distribution, with none of the collection-time action noise or random
    /// actions; a deterministic policy (DDPG, TD3) gives its action, as [`Agent::act`] with
    /// `deterministic` does (the default here).
    fn act_predict(&mut self, obs: &[f32], actions: &mut [f32]) -> Result<()> {
        self.act(obs, true, actions)
    }

    /// Warm-up actions, before learning starts (SB3: `action_space.sample()` then the action
    /// noise): uniform in [−1, 1], then the configured action noise, clipped.
    fn act_random(&mut self, actions: &mut [f32]);
}

/// Which weights act when a trained deterministic agent is evaluated or deployed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ActorWeights {
    /// The actor being trained: what SB3's `predict` uses, so the thesis's prediction tests.
    #[default]
    Online,
    /// The target actor that DDPG and TD3 keep for their targets: the Polyak average
    /// `θ' ← τθ + (1 − τ)θ'` of the trained actor's recent weights (about the last
    /// `policy_delay / τ` updates: 400 at the thesis's settings), which smooths the updates'
    /// noise out of the weights. Not what the thesis evaluated.
    Target,
}

impl ActorWeights {
    /// `"online"` or `"target"`, as the CLI and JSON outputs spell it.
    pub fn name(&self) -> &'static str {
        match self {
            ActorWeights::Online => "online",
            ActorWeights::Target => "target",
        }
    }

    /// The file of a policy folder or checkpoint that holds these weights.
    pub fn file(&self) -> &'static str {
        match self {
            ActorWeights::Online => "actor.bpk",
            ActorWeights::Target => "actor_target.bpk",
        }
    }
}

/// The losses of one update.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Losses {
    /// The critic loss (summed over critics).
    pub critic: f32,
    /// The actor loss, when the actor was updated in this step.
    pub actor: Option<f32>,
    /// SAC: the temperature α used in this update.
    pub ent_coef: Option<f32>,
    /// SAC with automatic α: the temperature loss.
    pub ent_coef_loss: Option<f32>,
}

/// How often to train: every `n` environment steps or every `n` finished episodes (SB3
/// `train_freq`). In a configuration file: `train_freq = 1` (steps) or
/// `train_freq = [1, "episode"]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "TrainFreqRepr", into = "TrainFreqRepr")]
pub enum TrainFreq {
    /// Train after every `n` vectorised steps.
    Steps(usize),
    /// Train after every `n` finished episodes (of any environment copy).
    Episodes(usize),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum TrainFreqRepr {
    Steps(usize),
    WithUnit(usize, String),
}

impl TryFrom<TrainFreqRepr> for TrainFreq {
    type Error = String;
    fn try_from(value: TrainFreqRepr) -> std::result::Result<Self, Self::Error> {
        let freq = match value {
            TrainFreqRepr::Steps(n) => TrainFreq::Steps(n),
            TrainFreqRepr::WithUnit(n, unit) => match unit.as_str() {
                "step" | "steps" => TrainFreq::Steps(n),
                "episode" | "episodes" => TrainFreq::Episodes(n),
                other => {
                    return Err(format!(
                        "train_freq: unit must be \"step\" or \"episode\", got \"{other}\""
                    ))
                }
            },
        };
        match freq {
            TrainFreq::Steps(0) | TrainFreq::Episodes(0) => {
                Err("train_freq: the frequency must be at least 1".into())
            }
            _ => Ok(freq),
        }
    }
}

impl From<TrainFreq> for TrainFreqRepr {
    fn from(value: TrainFreq) -> Self {
        match value {
            TrainFreq::Steps(n) => TrainFreqRepr::Steps(n),
            TrainFreq::Episodes(n) => TrainFreqRepr::WithUnit(n, "episode".into()),
        }
    }
}

/// The parts of a configuration a trainer needs to drive an algorithm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Replay capacity in transitions.
    pub buffer_size: usize,
    /// Environment steps (summed over copies) with random actions before learning starts.
    pub learning_starts: usize,
    /// Minibatch size.
    pub batch_size: usize,
    /// How often to train.
    pub train_freq: TrainFreq,
    /// Updates per training round; `-1`: as many as environment steps were collected since the
    /// last round (SB3 `gradient_steps = -1`).
    pub gradient_steps: i64,
}

/// An off-policy actor-critic algorithm: learns from replayed batches, one update at a time.
pub trait OffPolicyAlgorithm: Agent {
    /// The algorithm's name (`"TD3"`, …).
    fn name(&self) -> &'static str;

    /// The schedule the trainer follows.
    fn schedule(&self) -> Schedule;

    /// One gradient step on `batch` (critic, then, when due, actor and targets). A non-finite
    /// loss is an error naming the update step; the offending step is not applied.
    fn update(&mut self, batch: &Batch) -> Result<Losses>;

    /// Number of updates done so far.
    fn n_updates(&self) -> u64;

    /// Tells the agent how much of the run is left (SB3's `progress_remaining`: 1 at the
    /// start, 0 at the end), which its learning-rate schedule reads; the trainer calls it
    /// before each round of updates.
    fn set_progress_remaining(&mut self, progress_remaining: f64);

    /// The learning rate the next update uses (SB3's `train/learning_rate`).
    fn learning_rate(&self) -> f64;

    /// Writes every learnable piece into the folder `dir` (which must exist): each network and
    /// target network as a `.bpk` burnpack file, each optimizer's state as a `.bpk`, and the
    /// update counter and RNG position in `agent_state.bin`; each file atomically.
    fn save(&self, dir: &Path) -> Result<()>;

    /// Restores what [`OffPolicyAlgorithm::save`] wrote, into an agent built with the same
    /// configuration and sizes.
    fn load(&mut self, dir: &Path) -> Result<()>;

    /// Writes only what acting needs — the actor as `actor.bpk` and, for an agent with a target
    /// actor (DDPG, TD3), that too as `actor_target.bpk` — into the folder `dir` (which must
    /// exist), each atomically: the small files a finished run keeps for evaluation.
    fn save_policy(&self, dir: &Path) -> Result<()>;

    /// Makes the actor in `dir` (as [`OffPolicyAlgorithm::save_policy`] or
    /// [`OffPolicyAlgorithm::save`] wrote it) the one that acts: the trained actor, or with
    /// [`ActorWeights::Target`] the target actor's weights. Critics and optimizers keep their
    /// values: enough to act and evaluate, not to resume training.
    ///
    /// # Errors
    /// A missing or mismatched file (naming it); [`ActorWeights::Target`] for an agent without
    /// a target actor (SAC).
    fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()>;

    /// Whether the agent keeps a target actor ([`ActorWeights::Target`] can act): DDPG and TD3
    /// do, SAC does not.
    fn has_target_actor(&self) -> bool;

    /// Time the updates so far spent in each part (since this agent was built or loaded).
    fn update_times(&self) -> UpdateTimes;
}

/// Seconds of wall time the updates so far spent in each part of an update, for the
/// per-part breakdown of a training step (`results/bench/train.md`). Burn's Flex backend runs
/// each operation when it is called, so the split is where the arithmetic happened. Not saved
/// in checkpoints: a resumed run counts from zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UpdateTimes {
    /// Target values `y` (target actor and critics, no autodiff).
    pub targets_s: f64,
    /// Critic forward, backward and Adam step.
    pub critic_s: f64,
    /// Actor forward through the critic, backward and Adam step (SAC: with the policy sample
    /// and the temperature's step).
    pub actor_s: f64,
    /// Polyak updates of the target networks.
    pub polyak_s: f64,
}

/// A stopwatch handing out the time since its last lap.
pub(crate) struct Lap(std::time::Instant);

impl Lap {
    pub fn start() -> Self {
        Self(std::time::Instant::now())
    }

    /// Seconds since the start or the previous lap.
    pub fn lap(&mut self) -> f64 {
        let now = std::time::Instant::now();
        let dt = now.duration_since(self.0).as_secs_f64();
        self.0 = now;
        dt
    }
}

/// The counters and RNG position of an agent, saved beside its networks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct AgentState {
    /// Updates done.
    pub n_updates: u64,
    /// Where the agent's RNG stands.
    pub rng: RngState,
}

const AGENT_STATE_MAGIC: &[u8; 8] = b"ARMGYMA1";
/// File name of the [`AgentState`] inside a saved agent's folder.
pub const AGENT_STATE_FILE: &str = "agent_state.bin";

impl AgentState {
    /// The state of an agent with `n_updates` updates and generator `rng`.
    pub fn of(n_updates: u64, rng: &AgentRng) -> Self {
        Self {
            n_updates,
            rng: RngState::of(rng),
        }
    }

    /// Fixed little-endian encoding: magic, updates, seed, stream, word position.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(8 + 8 + 32 + 8 + 16);
        out.extend_from_slice(AGENT_STATE_MAGIC);
        out.extend_from_slice(&self.n_updates.to_le_bytes());
        out.extend_from_slice(&self.rng.seed);
        out.extend_from_slice(&self.rng.stream.to_le_bytes());
        out.extend_from_slice(&self.rng.word_pos_hi.to_le_bytes());
        out.extend_from_slice(&self.rng.word_pos_lo.to_le_bytes());
        out
    }

    /// Decodes [`AgentState::to_bytes`]; `None` if the bytes are not such an encoding.
    pub fn from_bytes(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != 8 + 8 + 32 + 8 + 16 || &bytes[..8] != AGENT_STATE_MAGIC {
            return None;
        }
        let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().expect("8 bytes"));
        let mut seed = [0u8; 32];
        seed.copy_from_slice(&bytes[16..48]);
        Some(Self {
            n_updates: u64_at(8),
            rng: RngState {
                seed,
                stream: u64_at(48),
                word_pos_hi: u64_at(56),
                word_pos_lo: u64_at(64),
            },
        })
    }

    /// Writes the state to `dir/agent_state.bin`, atomically.
    pub fn save(&self, dir: &Path) -> Result<()> {
        write_atomic(&dir.join(AGENT_STATE_FILE), &self.to_bytes())
    }

    /// Reads `dir/agent_state.bin`.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join(AGENT_STATE_FILE);
        let bytes = std::fs::read(&path).map_err(|source| RlError::Io {
            path: path.clone(),
            source,
        })?;
        Self::from_bytes(&bytes).ok_or_else(|| RlError::Record {
            path,
            message: "not an agent state file".into(),
        })
    }
}

/// A batch as tensors on one device: `s`, `a`, `r` (`B × 1`), `s'`, `1 − terminated`
/// (`B × 1`).
pub(crate) struct BatchTensors {
    pub obs: Tensor<2>,
    pub actions: Tensor<2>,
    pub rewards: Tensor<2>,
    pub next_obs: Tensor<2>,
    pub not_terminated: Tensor<2>,
}

impl BatchTensors {
    /// Copies `batch` to `device`, clipping observations to `±obs_clip` when set.
    pub fn new(batch: &Batch, obs_clip: Option<f64>, device: &Device) -> Self {
        let (b, o, a) = (batch.len, batch.obs_dim, batch.act_dim);
        let clip = |t: Tensor<2>| match obs_clip {
            Some(c) => t.clamp(-c as f32, c as f32),
            None => t,
        };
        let not_terminated: Vec<f32> = batch.terminated.iter().map(|d| 1.0 - d).collect();
        Self {
            obs: clip(matrix(&batch.obs, b, o, device)),
            actions: matrix(&batch.actions, b, a, device),
            rewards: column(&batch.rewards, device),
            next_obs: clip(matrix(&batch.next_obs, b, o, device)),
            not_terminated: column(&not_terminated, device),
        }
    }
}

/// `*module = optimizer.step(learning_rate, module, grads)` with the module moved into the step,
/// not cloned: each parameter's buffer then has one owner, which [`crate::adam::FusedAdam`]
/// updates where it lies instead of copying it first. `M::default()` is an empty placeholder
/// (no parameters), left behind only if the step panics.
pub(crate) fn step_in_place<M: Module + Default>(
    optimizer: &mut ModuleOptimizer,
    learning_rate: f64,
    module: &mut M,
    grads: GradientsParams,
) {
    let owned = std::mem::take(module);
    *module = optimizer.step(learning_rate, owned, grads);
}

/// Checks that the batch has the agent's sizes and at least one transition.
pub(crate) fn check_batch(batch: &Batch, obs_dim: usize, act_dim: usize) -> Result<()> {
    if batch.len == 0 {
        return Err(RlError::EmptyBuffer("an update needs a non-empty batch"));
    }
    crate::error::check_len("batch obs_dim", obs_dim, batch.obs_dim)?;
    crate::error::check_len("batch act_dim", act_dim, batch.act_dim)?;
    crate::error::check_len("batch obs", batch.len * obs_dim, batch.obs.len())?;
    crate::error::check_len("batch next_obs", batch.len * obs_dim, batch.next_obs.len())?;
    crate::error::check_len("batch actions", batch.len * act_dim, batch.actions.len())?;
    crate::error::check_len("batch rewards", batch.len, batch.rewards.len())?;
    crate::error::check_len("batch terminated", batch.len, batch.terminated.len())
}

/// The value of a scalar loss, or the error naming the update step if it is not finite.
pub(crate) fn finite_loss(
    loss: &Tensor<1>,
    algorithm: &'static str,
    name: &'static str,
    step: u64,
) -> Result<f32> {
    finite_value(loss.clone().into_scalar::<f32>(), algorithm, name, step)
}

/// `value` if it is finite, or the error naming the update step (see [`finite_loss`]).
pub(crate) fn finite_value(
    value: f32,
    algorithm: &'static str,
    name: &'static str,
    step: u64,
) -> Result<f32> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RlError::NonFiniteLoss {
            algorithm,
            loss: name,
            step,
            value,
        })
    }
}

/// A `rows × cols` matrix of independent `N(0, σ²)` samples from `rng` on `device`.
pub(crate) fn normal_matrix(
    rng: &mut AgentRng,
    rows: usize,
    cols: usize,
    sigma: f64,
    device: &Device,
) -> Tensor<2> {
    use rand::Rng;
    let values: Vec<f32> = (0..rows * cols)
        .map(|_| sigma as f32 * rng.sample::<f32, _>(StandardNormal))
        .collect();
    matrix(&values, rows, cols, device)
}

/// Number of rows of a row-major buffer of `len` values with `dim` per row, checked.
pub(crate) fn rows_of(what: &'static str, len: usize, dim: usize) -> Result<usize> {
    if dim == 0 || !len.is_multiple_of(dim) {
        return Err(RlError::Shape {
            what,
            expected: dim * (len / dim.max(1)),
            got: len,
        });
    }
    Ok(len / dim)
}

/// Checks a configuration value, naming it.
pub(crate) fn require(ok: bool, message: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(RlError::Config(message()))
    }
}
