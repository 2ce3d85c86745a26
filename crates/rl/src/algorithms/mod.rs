//! The algorithms (SB3's `BasePolicy` / `OffPolicyAlgorithm` layering, cut down): the
//! [`Agent`] that acts and the [`OffPolicyAlgorithm`] that learns from replayed batches, the
//! training schedule a trainer reads from it; the [`core`] every agent is built on; one file per
//! update rule — [`td3`] (with [`ddpg`] as a TD3 configuration) and [`sac`] — and the
//! exploration [`noise`] and [`lr_schedule`] they share.

pub(crate) mod config;
pub(crate) mod core;
pub(crate) mod ddpg;
pub(crate) mod lr_schedule;
pub(crate) mod noise;
pub(crate) mod sac;
pub(crate) mod schedule;
pub(crate) mod td3;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::buffers::replay::Batch;
use crate::error::Result;
pub use crate::nets::actor_critic::ActorWeights;
pub use schedule::{Schedule, TrainFreq};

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
    /// a target actor (SAC with `actor_average_tau = 0`).
    fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()>;

    /// Whether the agent keeps a Polyak-averaged actor ([`ActorWeights::Target`] can act):
    /// DDPG and TD3 do (their target actor), SAC does unless `actor_average_tau = 0` (its
    /// averaged actor, used only for acting).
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
