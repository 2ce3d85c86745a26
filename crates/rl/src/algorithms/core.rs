//! What every agent has besides its networks and its update rule ([`AgentCore`]: sizes, RNG,
//! counters, learning-rate schedule, training schedule, exploration, timings), its saved form
//! ([`AgentState`]), and the small helpers the updates share.

use std::path::Path;

use burn::tensor::{Device, Tensor};
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::algorithms::config::CommonSettings;
use crate::algorithms::lr_schedule::ScheduledRate;
use crate::algorithms::noise::{explore, fill_uniform};
use crate::algorithms::{Schedule, UpdateTimes};
use crate::buffers::replay::Batch;
use crate::error::{Result, RlError};
use crate::kernels::scratch::concat_columns;
use crate::nets::tensors::matrix;
use crate::record::write_atomic;
use crate::rng::{rng_from_seed, AgentRng, RngState};

/// What every agent has besides its networks and its update rule.
pub(crate) struct AgentCore {
    /// `"TD3"`, `"DDPG"`, `"SAC"`: names the algorithm in errors and checkpoints.
    pub name: &'static str,
    /// Length of a flat observation.
    pub obs_dim: usize,
    /// Length of an action.
    pub act_dim: usize,
    /// Every random draw of the agent: initialisation, exploration, the updates' noise.
    pub rng: AgentRng,
    /// Updates done.
    pub n_updates: u64,
    /// The learning rate of every optimizer, with its schedule.
    pub lr: ScheduledRate,
    /// What the trainer follows.
    pub schedule: Schedule,
    /// σ of the Gaussian exploration noise; `None` for none.
    pub action_noise: Option<f64>,
    /// Probability of a uniform random exploring action.
    pub random_action_prob: f64,
    /// Observations clipped to ±this before the networks.
    pub obs_clip: Option<f64>,
    /// Time spent in each part of the updates.
    pub times: UpdateTimes,
}

impl AgentCore {
    /// The core of a fresh agent `name` for observations of `obs_dim` and actions of `act_dim`,
    /// its RNG seeded with `seed` (the networks are drawn from it next).
    pub fn new(
        name: &'static str,
        common: &CommonSettings,
        obs_dim: usize,
        act_dim: usize,
        seed: u64,
    ) -> Self {
        Self {
            name,
            obs_dim,
            act_dim,
            rng: rng_from_seed(seed),
            n_updates: 0,
            lr: ScheduledRate::new(common.learning_rate, common.learning_rate_schedule),
            schedule: common.schedule,
            action_noise: common.action_noise,
            random_action_prob: common.random_action_prob,
            obs_clip: common.obs_clip,
            times: UpdateTimes::default(),
        }
    }

    /// The number of rows of `obs`, checked against `actions`: the sizes [`crate::Agent::act`]
    /// accepts.
    pub fn act_rows(&self, obs: &[f32], actions: &[f32]) -> Result<usize> {
        let rows = rows_of("act: observations", obs.len(), self.obs_dim)?;
        crate::error::check_len("act: actions", rows * self.act_dim, actions.len())?;
        Ok(rows)
    }

    /// Collection-time exploration on top of the policy's actions: the configured Gaussian
    /// action noise, then random actions with their probability, clipped.
    pub fn explore(&mut self, actions: &mut [f32]) {
        explore(
            &mut self.rng,
            actions,
            self.act_dim,
            self.action_noise,
            self.random_action_prob,
        );
    }

    /// Warm-up actions (SB3: `action_space.sample()` then the action noise): uniform in
    /// [−1, 1], then the configured action noise, clipped.
    pub fn act_random(&mut self, actions: &mut [f32]) {
        fill_uniform(&mut self.rng, actions);
        explore(&mut self.rng, actions, self.act_dim, self.action_noise, 0.0);
    }

    /// The update step about to be done (1 for the first).
    pub fn next_step(&self) -> u64 {
        self.n_updates + 1
    }

    /// Writes the counters and RNG position (`agent_state.bin`) into `dir`.
    pub fn save(&self, dir: &Path) -> Result<()> {
        AgentState::of(self.n_updates, &self.rng).save(dir)
    }

    /// Restores what [`AgentCore::save`] wrote.
    pub fn load(&mut self, dir: &Path) -> Result<()> {
        let state = AgentState::load(dir)?;
        self.n_updates = state.n_updates;
        self.rng = state.rng.restore();
        Ok(())
    }
}

/// The [`crate::Agent`] methods every agent answers from its `core: AgentCore` field: sizes
/// and warm-up actions.
macro_rules! agent_from_core {
    () => {
        fn obs_dim(&self) -> usize {
            self.core.obs_dim
        }

        fn act_dim(&self) -> usize {
            self.core.act_dim
        }

        fn act_random(&mut self, actions: &mut [f32]) {
            self.core.act_random(actions);
        }
    };
}
pub(crate) use agent_from_core;

/// The [`crate::OffPolicyAlgorithm`] methods every agent answers from its `core: AgentCore`
/// field: name, schedules, counters, timings.
macro_rules! algorithm_from_core {
    () => {
        fn name(&self) -> &'static str {
            self.core.name
        }

        fn schedule(&self) -> $crate::algorithms::Schedule {
            self.core.schedule
        }

        fn set_progress_remaining(&mut self, progress_remaining: f64) {
            self.core.lr.set_progress_remaining(progress_remaining);
        }

        fn learning_rate(&self) -> f64 {
            self.core.lr.rate()
        }

        fn n_updates(&self) -> u64 {
            self.core.n_updates
        }

        fn update_times(&self) -> $crate::algorithms::UpdateTimes {
            self.core.times
        }
    };
}
pub(crate) use algorithm_from_core;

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

/// A minibatch's network inputs on the host, for the fused passes ([`crate::kernels`]):
/// observations clipped to `±obs_clip` when it is set, and the critics' input `[s, a]`.
pub(crate) struct BatchRows {
    /// `s`, `B × obs_dim`.
    pub obs: Vec<f32>,
    /// `s'`, `B × obs_dim`.
    pub next_obs: Vec<f32>,
    /// `[s, a]`, `B × (obs_dim + act_dim)`.
    pub critic_input: Vec<f32>,
}

impl BatchRows {
    /// `batch`'s rows, observations clipped to `±obs_clip` when set.
    pub fn new(batch: &Batch, obs_clip: Option<f64>) -> Self {
        let clip = |values: &[f32]| -> Vec<f32> {
            match obs_clip {
                Some(c) => {
                    let c = c as f32;
                    values.iter().map(|v| v.clamp(-c, c)).collect()
                }
                None => values.to_vec(),
            }
        };
        let obs = clip(&batch.obs);
        let mut critic_input = Vec::new();
        concat_columns(
            &mut critic_input,
            &obs,
            batch.obs_dim,
            &batch.actions,
            batch.act_dim,
        );
        Self {
            next_obs: clip(&batch.next_obs),
            obs,
            critic_input,
        }
    }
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

/// A `rows × cols` matrix of independent `N(0, σ²)` samples from `rng` on `device`: the
/// values of [`normal_values`].
pub(crate) fn normal_matrix(
    rng: &mut AgentRng,
    rows: usize,
    cols: usize,
    sigma: f64,
    device: &Device,
) -> Tensor<2> {
    matrix(&normal_values(rng, rows * cols, sigma), rows, cols, device)
}

/// `n` independent `N(0, σ²)` samples from `rng`, in the order they are drawn.
pub(crate) fn normal_values(rng: &mut AgentRng, n: usize, sigma: f64) -> Vec<f32> {
    use rand::Rng;
    (0..n)
        .map(|_| sigma as f32 * rng.sample::<f32, _>(StandardNormal))
        .collect()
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
