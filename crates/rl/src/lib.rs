//! Off-policy deep reinforcement learning for goal-conditioned reaching: DDPG, TD3 and SAC,
//! each optionally with hindsight experience replay, on Burn 0.22.1 (CPU backend Flex).
//!
//! # Map
//!
//! The folders are the design; every module is private and the public API is re-exported
//! here.
//!
//! - `goal_env/`: the interface the agents need from an environment ([`GoalVecEnv`], its sizes
//!   [`GoalEnvSpec`], the buffers [`GoalObs`] and [`StepBuffers`]) and its implementation for
//!   armgym-env's reach tasks ([`ReachVecEnv`]).
//! - `algorithms/`: the [`Agent`] and [`OffPolicyAlgorithm`] traits; `core.rs`, what every
//!   agent has (sizes, RNG, counters, schedules, exploration, timings); one update rule per
//!   file — `td3.rs` ([`Td3`], SPEC Eq. 4.25–4.26), `ddpg.rs` ([`Ddpg`], Eq. 4.24: a TD3 built
//!   from a [`DdpgConfig`]), `sac.rs` ([`Sac`], Eq. 4.27–4.31); `config.rs`, the settings the
//!   three configurations share ([`AgentConfig`]); exploration `noise.rs`, `lr_schedule.rs`,
//!   `schedule.rs` ([`TrainFreq`], [`Schedule`]).
//! - `nets/`: one network per file (`mlp.rs`, `actor.rs`, `critic.rs`, `gaussian.rs`,
//!   `temperature.rs`), `actor_critic.rs` (the one network set of all three agents: actor,
//!   critics, their targets — a target actor for DDPG and TD3 — and optimizers; saved, loaded
//!   and Polyak-averaged there), `polyak.rs`, the fused `adam.rs` step, `gaussian_step.rs`
//!   (SAC's sample, `log π` and actor step by the fused passes, the chain rule written out),
//!   `tensors.rs`.
//! - `kernels/`: the networks' passes written out — `forward.rs`, `backward.rs` (one `gemm`
//!   per layer and direction, `matmul.rs`, on the parameters where Burn keeps them, `view.rs`),
//!   `grads.rs` (the gradients handed to Burn's optimizers), `scratch.rs` (per-thread buffers
//!   kept from update to update). Every update's network arithmetic runs here; Burn holds the
//!   parameters, steps Adam and writes the records. Tested against Burn's autodiff graph.
//! - `buffers/`: `replay.rs` ([`ReplayBuffer`], struct of arrays, N interleaved environments)
//!   and `her.rs` ([`HerSampler`], goal relabelling at sample time, a sampling plug-in).
//! - `train/`: `trainer.rs` ([`Trainer`], the loop), `rollout.rs` (the collection step),
//!   `evaluation.rs` ([`evaluate`], [`Scores`], [`run_episode`], [`record_episodes`]), `checkpoint.rs`
//!   ([`latest_checkpoint`], save and resume), `stats.rs` (the 100-episode statistics),
//!   `summary.rs` ([`TrainSummary`], THESIS_CODE §2.2), `hooks.rs` ([`TrainHooks`]: a caller
//!   observes a run without editing the loop).
//! - `logging/`: [`RunLogger`] (`progress.csv`, `eval.csv`, TensorBoard) over `csv.rs` and
//!   `tensorboard.rs`.
//! - `parallel/`: performance plumbing, no numbers change with it: `warm_pool.rs`
//!   ([`with_warm_workers`]), `halves.rs` (a batch's two halves side by side), `denormals.rs`.
//! - [`schema`] (the experiment file's `[agent]`, `[training]`, `[logging]`) and [`run`] (an
//!   experiment resolved, trained, resumed or loaded): the two public modules, the front door
//!   the CLI uses.
//! - `rng.rs` ([`AgentRng`], seeded, checkpointable), `record.rs` (atomic files), `error.rs`.
//!
//! Everything random (initialisation, exploration, target smoothing, SAC's reparameterisation,
//! replay sampling) is drawn from [`AgentRng`]s seeded by the caller; Burn's device RNG is
//! never used, so a run is reproducible from its seeds.
//!
//! # Burn 0.22.1: how things are done here
//!
//! Established from the 0.22.1 sources (`burn-core`, `burn-nn`, `burn-optim`, `burn-tensor`)
//! and checked by running them; most examples on the web predate 0.22.
//!
//! - **Features.** `burn = { version = "=0.22.1", default-features = false, features =
//!   ["std", "flex", "autodiff", "optim"] }`. `flex` is the pure-Rust CPU backend (`ndarray` is
//!   deprecated); `optim` implies `autodiff`. Module records (burnpack) are in `burn-core`, so
//!   no `store` feature is needed. Burn 0.22 needs Rust 1.95.
//! - **No backend type parameter.** `Tensor<D>` is a float tensor of rank `D` (`Tensor<D, Int>`,
//!   `Tensor<D, Bool>`); modules are plain structs. Tensors and parameters carry a runtime
//!   `Device`: `Device::flex()`; `device.autodiff()` is the same device with gradient
//!   recording, `device.without_autodiff()` without. `t.autodiff()` / `t.inner()` move a tensor
//!   between the two; `t.detach()` cuts the graph but keeps autodiff.
//! - **A Linear/MLP on a device.** `#[derive(Module, Debug)] struct Mlp { layers: Vec<Linear>,
//!   #[module(skip)] activation: Activation }` (non-module fields need `#[module(skip)]`).
//!   `LinearConfig::new(d_in, d_out).init(&device)` initialises from Burn's global device RNG
//!   (Kaiming-uniform with gain 1/√3, i.e. U(±1/√fan_in), PyTorch's default); to control the
//!   seed we build `Linear { weight: Param::from_data(TensorData::new(w, [d_in, d_out]), &dev),
//!   bias: Some(Param::from_data(..)) }` ourselves (`nets/mlp.rs`, `init_linear`). The weight is
//!   stored `[d_in, d_out]`, the transpose of PyTorch's; `forward` computes `x·W + b`.
//! - **Forward and backward.** Build the module on the autodiff device, feed it tensors from
//!   `Tensor::from_data(TensorData::new(vec, [rows, cols]), &device)`; a reduction
//!   (`.mean()`) gives a `Tensor<1>` of one element, `loss.into_scalar::<f32>()` reads it.
//!   `let grads = loss.backward();` returns `Gradients`, and
//!   `GradientsParams::from_grads(grads, &module)` picks out that module's parameters only.
//!   Backward consumes the graph (no `retain_graph`): losses that share intermediates are
//!   summed first, or the forward is recomputed. A module used only as a constant inside a
//!   loss (the critic in the actor loss) is passed as `module.clone().no_grad()`, so backward
//!   skips its weight gradients.
//! - **Adam.** `AdamConfig::new().with_epsilon(1e-8).init()` gives a `ModuleOptimizer`
//!   (non-generic, state per `ParamId`); `module = optim.step(lr, module, grads)` consumes and
//!   returns the module (cloning a module is cheap: parameters are reference-counted tensors).
//!   Burn's default ε is 1e-5; PyTorch's (and so SB3's) is 1e-8, applied the same way (after
//!   bias correction). One optimizer per trained module: actor, critics, SAC's temperature.
//!   The agents use [`FusedAdam`], an `Optimizer` with Burn's `AdamState` that does
//!   Burn's Adam arithmetic in one pass over each parameter's values instead of a dozen
//!   whole-tensor operations (bit-identical, tested; timed in `examples/profile_parts.rs`).
//! - **Target networks.** `module.valid()` is a copy on the device without autodiff (same
//!   `ParamId`s; tensors are immutable, so the copy never aliases later updates). Polyak
//!   averaging maps over parameters: a `ModuleVisitor` (`visit_float`) collects the online
//!   parameters in traversal order (field order, deterministic), a `ModuleMapper`
//!   (`map_float`, `param.map(|t| …)`) replaces each target parameter by
//!   `τ·θ + (1 − τ)·θ'` ([`polyak_update`]).
//! - **Records (`.bpk`).** `module.clone().into_record().into_bytes()` gives the burnpack bytes
//!   (`Bytes` dereferences to `[u8]`); written to `path.tmp`, synced and renamed, the save is
//!   atomic (`record.rs`; `Module::save_file` writes in place). Loading:
//!   `ModuleRecord::load(path)` then `module.try_load_record(record)`, which checks every shape
//!   and restores the saved `ParamId`s, so an optimizer state saved with
//!   `ModuleOptimizer::into_bytes()` and loaded with `optim.from_bytes(Bytes::from_bytes_vec(v))`
//!   matches the loaded parameters again.

#![warn(missing_docs)]

mod algorithms;
mod buffers;
pub mod delivery;
mod error;
mod goal_env;
mod kernels;
mod logging;
mod nets;
#[cfg(test)]
mod numpy_reference;
mod parallel;
mod record;
mod rng;
pub mod run;
pub mod schema;
mod train;

pub use algorithms::config::{AgentConfig, CommonSettings};
pub use algorithms::core::{AgentState, AGENT_STATE_FILE};
pub use algorithms::ddpg::{Ddpg, DdpgConfig};
pub use algorithms::lr_schedule::LrSchedule;
pub use algorithms::noise::{explore, fill_normal, fill_uniform};
pub use algorithms::sac::{Sac, SacConfig};
pub use algorithms::td3::{Td3, Td3Config, Td3Variant};
pub use algorithms::{
    ActorWeights, Agent, Losses, OffPolicyAlgorithm, Schedule, TrainFreq, UpdateTimes,
};
pub use buffers::her::{GoalSelection, HerConfig, HerSampler};
pub use buffers::replay::{Batch, ReplayBuffer};
pub use error::TrainError;
pub use error::{Result, RlError};
pub use goal_env::reach::ReachVecEnv;
pub use goal_env::{GoalEnvSpec, GoalObs, GoalVecEnv, StepBuffers};
pub use logging::tensorboard::{read_scalars as read_tensorboard_scalars, EventWriter};
pub use logging::{LogRow, RunLogger};
pub use nets::actor::Actor;
pub use nets::adam::FusedAdam;
pub use nets::critic::Critic;
pub use nets::gaussian::GaussianActor;
pub use nets::mlp::{Activation, Mlp, NetArch};
pub use nets::polyak::polyak_update;
pub use nets::temperature::EntCoef;
pub use parallel::denormals::{flush_denormals, flushes_denormals};
pub use parallel::warm_pool::with_warm_workers;
pub use record::write_atomic;
pub use rng::{rng_from_seed, AgentRng, RngState};
pub use train::checkpoint::{
    latest_checkpoint, Checkpointer, TrainerState, BURN_VERSION, POLICY_DIR,
};
pub use train::evaluation::{
    evaluate, evaluate_with, record_episodes, run_episode, Episode, EpisodeEnv, EpisodeRow,
    EvalActions, PolicyFn, Scores,
};
pub use train::hooks::{EvalEvent, NoHooks, RolloutEvent, StepEvent, TrainHooks};
pub use train::stats::EpisodeStats;
pub use train::summary::{summarize, TimeBreakdown, TrainSummary};
pub use train::trainer::{Trainer, TrainerConfig};

/// Re-export of the Burn version this crate is built on.
pub use burn;

/// The default training device: Burn's pure-Rust CPU backend.
pub fn default_device() -> burn::tensor::Device {
    burn::tensor::Device::flex()
}
