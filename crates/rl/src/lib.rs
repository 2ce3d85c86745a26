//! Off-policy deep reinforcement learning for goal-conditioned reaching: DDPG, TD3 and SAC,
//! each optionally with hindsight experience replay, on Burn 0.22.1 (CPU backend Flex).
//!
//! - [`vec_env`]: the interface the agents need from an environment ([`VecEnv`]).
//! - Networks, one per file: [`mlp`], [`actor`] (deterministic tanh actor), [`critic`]
//!   (`n` Q-networks), [`gaussian`] (SAC's squashed Gaussian), [`temperature`] (SAC's α).
//! - Experience: [`replay`] (struct-of-arrays buffer, N interleaved environments) and [`her`]
//!   (goal relabelling at sample time).
//! - Algorithms, one update function each: [`ddpg`] (Eq. 4.24), [`td3`] (4.25–4.26), [`sac`]
//!   (4.27–4.31), behind the [`Agent`] and [`OffPolicyAlgorithm`] traits of [`algorithm`].
//! - [`polyak`], [`record`] (atomic `.bpk` files), [`rng`] (seeded, checkpointable), [`noise`].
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
//!   bias: Some(Param::from_data(..)) }` ourselves ([`mlp::init_linear`]). The weight is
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
//!   The agents use [`adam::FusedAdam`], an `Optimizer` with Burn's `AdamState` that does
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
//!   atomic ([`record::save_module`]; `Module::save_file` writes in place). Loading:
//!   `ModuleRecord::load(path)` then `module.try_load_record(record)`, which checks every shape
//!   and restores the saved `ParamId`s, so an optimizer state saved with
//!   `ModuleOptimizer::into_bytes()` and loaded with `optim.from_bytes(Bytes::from_bytes_vec(v))`
//!   matches the loaded parameters again.

#![warn(missing_docs)]

pub mod actor;
mod actor_critic;
pub mod adam;
pub mod algorithm;
pub mod critic;
pub mod ddpg;
pub mod denormals;
pub mod error;
pub mod gaussian;
mod halves;
pub mod her;
pub mod lr_schedule;
pub mod mlp;
pub mod noise;
#[cfg(test)]
mod numpy_reference;
pub mod polyak;
pub mod reach;
pub mod record;
pub mod replay;
pub mod rng;
pub mod run;
pub mod sac;
pub mod schema;
pub mod td3;
pub mod temperature;
pub mod tensorboard;
pub mod tensors;
pub mod trainer;
pub mod vec_env;
pub mod warm_pool;

pub use algorithm::{
    ActorWeights, Agent, AgentState, Losses, OffPolicyAlgorithm, Schedule, TrainFreq, UpdateTimes,
};
pub use ddpg::{Ddpg, DdpgConfig};
pub use error::{Result, RlError};
pub use her::{GoalSelection, HerConfig, HerSampler};
pub use lr_schedule::LrSchedule;
pub use mlp::{Activation, NetArch};
pub use polyak::polyak_update;
pub use replay::{Batch, ReplayBuffer};
pub use rng::{rng_from_seed, AgentRng, RngState};
pub use sac::{Sac, SacConfig};
pub use td3::{Td3, Td3Config};
pub use temperature::EntCoef;
pub use vec_env::{EnvSpec, GoalObs, StepBuffers, VecEnv};

/// Re-export of the Burn version this crate is built on.
pub use burn;

/// The default training device: Burn's pure-Rust CPU backend.
pub fn default_device() -> burn::tensor::Device {
    burn::tensor::Device::flex()
}
