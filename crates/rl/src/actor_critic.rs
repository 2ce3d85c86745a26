//! The networks DDPG and TD3 share: a deterministic actor and `n` critics, their target copies
//! and one Adam optimizer for each trained module.

use std::path::Path;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};

use crate::actor::Actor;
use crate::adam::FusedAdam;
use crate::algorithm::ActorWeights;
use crate::critic::Critic;
use crate::error::Result;
use crate::halves;
use crate::mlp::NetArch;
use crate::polyak::polyak_update;
use crate::record::{load_module, load_optimizer, save_module, save_optimizer};
use crate::rng::AgentRng;
use crate::tensors::{matrix, write_into};

/// Adam as PyTorch configures it by default (β = (0.9, 0.999), ε as given; PyTorch: 1e-8), in
/// one pass per parameter ([`FusedAdam`]; the same numbers as Burn's `AdamConfig`).
pub(crate) fn adam(epsilon: f64) -> ModuleOptimizer {
    FusedAdam::new(epsilon as f32).init()
}

/// The file of critic head `i`'s optimizer in a checkpoint directory.
fn critic_optimizer_file(dir: &Path, i: usize) -> std::path::PathBuf {
    dir.join(format!("critic_{i}_optimizer.bpk"))
}

/// Writes one `critic_<i>_optimizer.bpk` per critic head into `dir`.
pub(crate) fn save_critic_optimizers(optimizers: &[ModuleOptimizer], dir: &Path) -> Result<()> {
    for (i, optimizer) in optimizers.iter().enumerate() {
        save_optimizer(optimizer, &critic_optimizer_file(dir, i))?;
    }
    Ok(())
}

/// Reads the files [`save_critic_optimizers`] wrote, one per head of `optimizers`.
pub(crate) fn load_critic_optimizers(optimizers: &mut [ModuleOptimizer], dir: &Path) -> Result<()> {
    for (i, optimizer) in optimizers.iter_mut().enumerate() {
        *optimizer = load_optimizer(optimizer.clone(), &critic_optimizer_file(dir, i))?;
    }
    Ok(())
}

/// Actor, critics, their targets and optimizers.
pub(crate) struct DeterministicNets {
    /// Autodiff device the trained modules live on.
    pub device: Device,
    /// The same device without autodiff: targets and acting.
    pub inner: Device,
    pub actor: Actor,
    pub actor_target: Actor,
    pub critic: Critic,
    pub critic_target: Critic,
    pub actor_optim: ModuleOptimizer,
    /// One optimizer per critic head ([`Critic::fit`]).
    pub critic_optims: Vec<ModuleOptimizer>,
}

impl DeterministicNets {
    /// Fresh networks (targets equal to the online networks) on `device`.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        n_critics: usize,
        arch: &NetArch,
        adam_epsilon: f64,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let inner = device.clone().without_autodiff();
        let device = device.clone().autodiff();
        let actor = Actor::new(obs_dim, act_dim, arch, &device, rng);
        let critic = Critic::new(obs_dim, act_dim, n_critics, arch, &device, rng);
        Self {
            actor_target: actor.valid(),
            critic_target: critic.valid(),
            actor,
            critic,
            actor_optim: adam(adam_epsilon),
            critic_optims: (0..n_critics).map(|_| adam(adam_epsilon)).collect(),
            device,
            inner,
        }
    }

    /// Replaces actor and critics (moved to the autodiff device); the targets become copies
    /// of them. Optimizer states are kept.
    pub fn set_networks(&mut self, actor: Actor, critic: Critic) {
        self.actor = actor.fork(&self.device);
        self.critic = critic.fork(&self.device);
        self.actor_target = self.actor.valid();
        self.critic_target = self.critic.valid();
    }

    /// The deterministic policy gradient's actor loss `−mean Q_1(s, μ(s)) (+ λ·mean μ(s)²)`
    /// (DDPG and TD3, SB3's `actor_loss`) for the batch's observations `obs` (on the autodiff
    /// device), its value and its gradient with respect to the actor, the critic held constant.
    /// Computed as two half-batch terms side by side, each batch mean a sum divided by the
    /// whole batch size ([`halves::loss_gradient`]). `action_l2` is λ; 0 leaves the term out.
    pub fn actor_loss_gradient(&self, obs: Tensor<2>, action_l2: f64) -> (f32, GradientsParams) {
        let critic = self.critic.clone().no_grad();
        halves::loss_gradient(&self.actor, obs, &self.device, |actor, s, batch| {
            let pi = actor.forward(s.clone());
            let mut loss = critic.q1(s, pi.clone()).sum().div_scalar(batch).neg();
            if action_l2 > 0.0 {
                let per_action = batch * pi.dims()[1] as f32;
                loss = loss
                    + pi.square()
                        .sum()
                        .div_scalar(per_action)
                        .mul_scalar(action_l2);
            }
            loss
        })
    }

    /// The soft target updates `θ' ← τθ + (1 − τ)θ'` of critics and actor, side by side on
    /// rayon's pool, each target blended where it lies ([`polyak_update`]).
    pub fn soft_update_targets(&mut self, tau: f64) {
        let critic_target = std::mem::take(&mut self.critic_target);
        let actor_target = std::mem::take(&mut self.actor_target);
        (self.critic_target, self.actor_target) = crate::warm_pool::join(
            || {
                crate::denormals::flush_denormals();
                polyak_update(&self.critic, critic_target, tau)
            },
            || {
                crate::denormals::flush_denormals();
                polyak_update(&self.actor, actor_target, tau)
            },
        );
    }

    /// `μ(s)` for a batch of flat observations, without autodiff, into `out`.
    pub fn act(
        &self,
        obs: &[f32],
        rows: usize,
        obs_dim: usize,
        clip: Option<f64>,
        out: &mut [f32],
    ) {
        let mut x = matrix(obs, rows, obs_dim, &self.inner);
        if let Some(c) = clip {
            x = x.clamp(-c as f32, c as f32);
        }
        write_into(self.actor.valid().forward(x), out);
    }

    /// Writes the six `.bpk` files into `dir`.
    pub fn save(&self, dir: &Path) -> Result<()> {
        save_module(&self.actor, &dir.join("actor.bpk"))?;
        save_module(&self.actor_target, &dir.join("actor_target.bpk"))?;
        save_module(&self.critic, &dir.join("critic.bpk"))?;
        save_module(&self.critic_target, &dir.join("critic_target.bpk"))?;
        save_optimizer(&self.actor_optim, &dir.join("actor_optimizer.bpk"))?;
        save_critic_optimizers(&self.critic_optims, dir)
    }

    /// Reads the files [`DeterministicNets::save`] wrote.
    pub fn load(&mut self, dir: &Path) -> Result<()> {
        self.actor = load_module(self.actor.clone(), &dir.join("actor.bpk"))?;
        self.actor_target = load_module(self.actor_target.clone(), &dir.join("actor_target.bpk"))?;
        self.critic = load_module(self.critic.clone(), &dir.join("critic.bpk"))?;
        self.critic_target =
            load_module(self.critic_target.clone(), &dir.join("critic_target.bpk"))?;
        self.actor_optim =
            load_optimizer(self.actor_optim.clone(), &dir.join("actor_optimizer.bpk"))?;
        load_critic_optimizers(&mut self.critic_optims, dir)
    }

    /// Writes the two actors alone into `dir`: `actor.bpk` and `actor_target.bpk`.
    pub fn save_policy(&self, dir: &Path) -> Result<()> {
        save_module(&self.actor, &dir.join(ActorWeights::Online.file()))?;
        save_module(&self.actor_target, &dir.join(ActorWeights::Target.file()))
    }

    /// Makes the chosen actor file of `dir` the acting actor; the target copy follows it.
    pub fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()> {
        self.actor = load_module(self.actor.clone(), &dir.join(actor.file()))?;
        self.actor_target = self.actor.valid();
        Ok(())
    }
}
