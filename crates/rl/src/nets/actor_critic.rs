//! The networks every agent keeps: an actor, `n` critics, the critics' target copy, a target
//! actor (DDPG's and TD3's for their targets; SAC's averaged actor, for acting only, unless
//! `actor_average_tau = 0`), and one Adam optimizer per trained module; saved, loaded and
//! Polyak-averaged here for all three algorithms.

use std::path::Path;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;

use crate::error::{Result, RlError};
use crate::kernels::backward::{backward, param_grads, Wanted};
use crate::kernels::forward::{forward, sized};
use crate::kernels::grads::{sum_terms, MlpGrads};
use crate::kernels::scratch::{concat_columns, with_scratch};
use crate::kernels::view::MlpView;
use crate::nets::actor::Actor;
use crate::nets::adam::{step_in_place, FusedAdam};
use crate::nets::critic::Critic;
use crate::nets::mlp::{Mlp, NetArch};
use crate::nets::polyak::polyak_update;
use crate::parallel::halves;
use crate::parallel::warm_pool::for_each_mut;
use crate::record::{load_module, load_optimizer, save_module, save_optimizer};
use crate::rng::AgentRng;

/// Adam as PyTorch configures it by default (β = (0.9, 0.999), ε as given; PyTorch: 1e-8), in
/// one pass per parameter ([`FusedAdam`]; the same numbers as Burn's `AdamConfig`).
pub(crate) fn adam(epsilon: f64) -> ModuleOptimizer {
    FusedAdam::new(epsilon as f32).init()
}

/// Which weights act when a trained deterministic agent is evaluated or deployed.
///
/// `Default` is [`ActorWeights::Online`], the one every agent has; the actor a trained run
/// delivers (what loading a run acts with unless told otherwise) is
/// [`ActorWeights::delivered`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ActorWeights {
    /// The actor being trained: what SB3's `predict` uses, so the thesis's prediction tests.
    #[default]
    Online,
    /// The Polyak average `θ' ← τθ + (1 − τ)θ'` of the trained actor's recent weights, which
    /// smooths the updates' noise out of the weights: the target actor DDPG and TD3 keep for
    /// their targets (about the last `policy_delay / τ` updates: 400 at the thesis's
    /// settings), SAC's averaged actor (`actor_average_tau`, blended after every actor step:
    /// the last ~200 at 0.005), which no loss reads. Not what the thesis evaluated.
    Target,
}

impl ActorWeights {
    /// The actor a trained agent delivers as its policy before validation (a run's validation
    /// may choose the trained actor instead: [`crate::delivery`]): the averaged actor of an
    /// agent that keeps one (DDPG, TD3 and SAC by default), whose prediction-test position error stays at
    /// 1.6–2.3 mm over eleven UR3 E1 TD3 seeds against the trained actor's 2.7–7.3 mm
    /// (results/README.md; the thesis: 2.44 mm); else the only actor there is (SAC with
    /// `actor_average_tau = 0`: [`ActorWeights::Online`]).
    pub fn delivered(has_target_actor: bool) -> ActorWeights {
        if has_target_actor {
            ActorWeights::Target
        } else {
            ActorWeights::Online
        }
    }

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

/// The file of critic head `i`'s optimizer in a checkpoint directory.
fn critic_optimizer_file(dir: &Path, i: usize) -> std::path::PathBuf {
    dir.join(format!("critic_{i}_optimizer.bpk"))
}

/// An actor network type the set can hold: built like [`Actor::new`].
pub(crate) trait ActorNet: Module + Sync {
    /// A freshly initialised actor for flat observations of `obs_dim` and actions of `act_dim`.
    fn build(
        obs_dim: usize,
        act_dim: usize,
        arch: &NetArch,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self;
}

impl ActorNet for Actor {
    fn build(o: usize, a: usize, arch: &NetArch, device: &Device, rng: &mut AgentRng) -> Self {
        Actor::new(o, a, arch, device, rng)
    }
}

impl ActorNet for crate::nets::gaussian::GaussianActor {
    fn build(o: usize, a: usize, arch: &NetArch, device: &Device, rng: &mut AgentRng) -> Self {
        Self::new(o, a, arch, device, rng)
    }
}

/// Actor, critics, their targets and optimizers.
pub(crate) struct ActorCriticNets<A: ActorNet> {
    /// Autodiff device the trained modules live on.
    pub device: Device,
    /// The same device without autodiff: targets and acting.
    pub inner: Device,
    pub actor: A,
    /// DDPG's and TD3's target actor μ'; SAC's averaged actor (read by no loss); `None` for
    /// SAC with `actor_average_tau = 0`.
    pub actor_target: Option<A>,
    pub critic: Critic,
    pub critic_target: Critic,
    pub actor_optim: ModuleOptimizer,
    /// One optimizer per critic head ([`Critic::fit`]).
    pub critic_optims: Vec<ModuleOptimizer>,
}

impl<A: ActorNet> ActorCriticNets<A> {
    /// Fresh networks (targets equal to the online networks) on `device`, the actor drawn from
    /// `rng` first, then the critics; with a target actor when `target_actor`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        n_critics: usize,
        arch: &NetArch,
        adam_epsilon: f64,
        target_actor: bool,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let inner = device.clone().without_autodiff();
        let device = device.clone().autodiff();
        let actor = A::build(obs_dim, act_dim, arch, &device, rng);
        let critic = Critic::new(obs_dim, act_dim, n_critics, arch, &device, rng);
        Self {
            actor_target: target_actor.then(|| actor.valid()),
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
    pub fn set_networks(&mut self, actor: A, critic: Critic) {
        self.actor = actor.fork(&self.device);
        self.critic = critic.fork(&self.device);
        if self.actor_target.is_some() {
            self.actor_target = Some(self.actor.valid());
        }
        self.critic_target = self.critic.valid();
    }

    /// The soft target update `θ' ← τθ + (1 − τ)θ'` (SPEC Eq. 4.26's targets) of the critic
    /// heads alone, side by side on rayon's pool, each blended where it lies
    /// ([`polyak_update`]): the numbers of one blend of the whole critic. SAC's, which has no
    /// target actor; DDPG and TD3 blend critics and target actor in
    /// [`ActorCriticNets::step_actor_and_update_targets`], beside the actor's step.
    pub fn soft_update_critic_targets(&mut self, tau: f64) {
        let critic_target = std::mem::take(&mut self.critic_target);
        let mut pairs: Vec<(&Mlp, Mlp)> = self
            .critic
            .q_nets
            .iter()
            .zip(critic_target.q_nets)
            .collect();
        let q_nets = for_each_mut(&mut pairs, &|(online, target): &mut (&Mlp, Mlp)| {
            crate::parallel::denormals::flush_denormals();
            polyak_update(*online, std::mem::take(target), tau)
        });
        self.critic_target = Critic { q_nets };
    }

    /// Writes the networks and optimizers into `dir`: `actor.bpk`, `actor_target.bpk` (when
    /// kept), `critic.bpk`, `critic_target.bpk`, `actor_optimizer.bpk` and one
    /// `critic_<i>_optimizer.bpk` per head.
    pub fn save(&self, dir: &Path) -> Result<()> {
        save_module(&self.actor, &dir.join("actor.bpk"))?;
        if let Some(target) = &self.actor_target {
            save_module(target, &dir.join("actor_target.bpk"))?;
        }
        save_module(&self.critic, &dir.join("critic.bpk"))?;
        save_module(&self.critic_target, &dir.join("critic_target.bpk"))?;
        save_optimizer(&self.actor_optim, &dir.join("actor_optimizer.bpk"))?;
        for (i, optimizer) in self.critic_optims.iter().enumerate() {
            save_optimizer(optimizer, &critic_optimizer_file(dir, i))?;
        }
        Ok(())
    }

    /// Reads the files [`ActorCriticNets::save`] wrote.
    pub fn load(&mut self, dir: &Path) -> Result<()> {
        self.actor = load_module(self.actor.clone(), &dir.join("actor.bpk"))?;
        if let Some(target) = self.actor_target.take() {
            self.actor_target = Some(load_module(target, &dir.join("actor_target.bpk"))?);
        }
        self.critic = load_module(self.critic.clone(), &dir.join("critic.bpk"))?;
        self.critic_target =
            load_module(self.critic_target.clone(), &dir.join("critic_target.bpk"))?;
        self.actor_optim =
            load_optimizer(self.actor_optim.clone(), &dir.join("actor_optimizer.bpk"))?;
        for (i, optimizer) in self.critic_optims.iter_mut().enumerate() {
            *optimizer = load_optimizer(optimizer.clone(), &critic_optimizer_file(dir, i))?;
        }
        Ok(())
    }

    /// Writes the actors alone into `dir`: `actor.bpk` and, when kept, `actor_target.bpk`.
    pub fn save_policy(&self, dir: &Path) -> Result<()> {
        save_module(&self.actor, &dir.join(ActorWeights::Online.file()))?;
        if let Some(target) = &self.actor_target {
            save_module(target, &dir.join(ActorWeights::Target.file()))?;
        }
        Ok(())
    }

    /// Makes the chosen actor file of `dir` the acting actor; a target actor follows it.
    ///
    /// # Errors
    /// [`ActorWeights::Target`] without a target actor (`algorithm` names the agent), or a
    /// missing or mismatched file.
    pub fn load_policy(&mut self, dir: &Path, actor: ActorWeights, algorithm: &str) -> Result<()> {
        if actor == ActorWeights::Target && self.actor_target.is_none() {
            return Err(RlError::Config(format!(
                "{algorithm} has no target actor (only target critics): use the online actor"
            )));
        }
        self.actor = load_module(self.actor.clone(), &dir.join(actor.file()))?;
        if self.actor_target.is_some() {
            self.actor_target = Some(self.actor.valid());
        }
        Ok(())
    }
}

impl ActorCriticNets<Actor> {
    /// The target actor μ' of DDPG and TD3 (always kept for them).
    pub fn target_actor(&self) -> &Actor {
        self.actor_target
            .as_ref()
            .expect("DDPG and TD3 are built with a target actor")
    }

    /// One Adam step of the actor on `grads`, then the soft target updates `θ' ← τθ + (1 − τ)θ'`
    /// of critics and target actor: the critics' blend side by side with the actor's step and
    /// blend (it needs neither), each blended where it lies ([`polyak_update`]); the numbers of
    /// the step followed by one blend of each whole module.
    pub fn step_actor_and_update_targets(
        &mut self,
        learning_rate: f64,
        grads: GradientsParams,
        tau: f64,
    ) {
        let critic_target = std::mem::take(&mut self.critic_target);
        let actor_target = self
            .actor_target
            .take()
            .expect("DDPG and TD3 are built with a target actor");
        let (actor, optimizer, critic) = (&mut self.actor, &mut self.actor_optim, &self.critic);
        let (critic_target, actor_target) = crate::parallel::warm_pool::join(
            || {
                crate::parallel::denormals::flush_denormals();
                polyak_update(critic, critic_target, tau)
            },
            || {
                crate::parallel::denormals::flush_denormals();
                step_in_place(optimizer, learning_rate, actor, grads);
                polyak_update(&*actor, actor_target, tau)
            },
        );
        self.critic_target = critic_target;
        self.actor_target = Some(actor_target);
    }

    /// `μ'(s)` of the target actor for the `rows` rows of `obs` (`rows × act_dim`), by the fused
    /// forward pass ([`crate::kernels`]) on the batch's two halves side by side (rows are
    /// independent: the numbers of one call, whatever the thread count).
    pub fn target_actions(&self, obs: &[f32], rows: usize) -> Vec<f32> {
        let view = MlpView::of(&self.target_actor().net);
        halves::map_row_slices(obs, rows, |x, n| {
            with_scratch(|s| {
                forward(&view, x, n, &mut s.actor)
                    .iter()
                    .map(|v| v.tanh())
                    .collect()
            })
        })
    }

    /// The deterministic policy gradient's actor loss `−mean Q_1(s, μ(s))`, plus
    /// `λ·mean μ(s)²` and `λ_u·mean u(s)²` with `μ = tanh(u)` (DDPG and TD3, SB3's
    /// `actor_loss`) for the batch's observations `obs` (`rows × obs_dim`), its value and its gradient with respect to the actor, the critic held
    /// constant (its parameters get no gradient). Computed by the fused passes
    /// ([`crate::kernels`]) as two half-batch terms side by side, each batch mean a sum divided
    /// by the whole batch size, the gradients summed first half + second half
    /// ([`halves::map_halves`]). `action_l2` is λ and `preactivation_l2` λ_u; 0 leaves a term
    /// out.
    pub fn actor_loss_gradient(
        &self,
        obs: &[f32],
        rows: usize,
        action_l2: f64,
        preactivation_l2: f64,
    ) -> (f32, GradientsParams) {
        let (actor, q1) = (
            MlpView::of(&self.actor.net),
            MlpView::of(&self.critic.q_nets[0]),
        );
        let obs_dim = actor.d_in();
        let terms = halves::map_halves(rows, |range| {
            let s = &obs[range.start * obs_dim..range.end * obs_dim];
            let penalties = [action_l2 as f32, preactivation_l2 as f32];
            actor_term(&actor, &q1, s, range.len(), rows, penalties)
        });
        drop((actor, q1));
        let (value, grads) = sum_terms(terms);
        (value, grads.into_params(&self.actor.net))
    }
}

/// The term of `−mean Q_1(s, μ(s)) + λ·mean μ(s)² + λ_u·mean u(s)²` for `n` rows `s` of a batch
/// of `batch` rows (`[λ, λ_u] = penalties`), and its gradient with respect to the actor's
/// parameters: `μ = tanh(u)`, `u = actor(s)`, the critic's input gradient at `[s, μ]` carried
/// back through tanh into the actor.
fn actor_term(
    actor: &MlpView,
    q1: &MlpView,
    s: &[f32],
    n: usize,
    batch: usize,
    penalties: [f32; 2],
) -> (f32, MlpGrads) {
    let [action_l2, preactivation_l2] = penalties;
    let (obs_dim, act_dim) = (actor.d_in(), actor.d_out());
    with_scratch(|scratch| {
        let pre = forward(actor, s, n, &mut scratch.actor);
        let pi: Vec<f32> = pre.iter().map(|v| v.tanh()).collect();
        // The pre-activations outlive the actor scratch's reuse below only when penalised.
        let u: Vec<f32> = if preactivation_l2 > 0.0 {
            pre.to_vec()
        } else {
            Vec::new()
        };
        concat_columns(&mut scratch.input, s, obs_dim, &pi, act_dim);
        let q = forward(q1, &scratch.input, n, &mut scratch.critic);
        let b = batch as f32;
        let mut value = -(q.iter().sum::<f32>() / b);
        scratch.critic.output_grad(1).fill(-1.0 / b);
        backward(
            q1,
            &scratch.input,
            &mut scratch.critic,
            Wanted::INPUT,
            &mut scratch.input_grad,
        );
        let width = obs_dim + act_dim;
        let per_action = b * act_dim as f32;
        if action_l2 > 0.0 {
            value += pi.iter().map(|p| p * p).sum::<f32>() / per_action * action_l2;
        }
        if preactivation_l2 > 0.0 {
            value += u.iter().map(|u| u * u).sum::<f32>() / per_action * preactivation_l2;
        }
        let d_pre = sized(&mut scratch.actor.deltas[0], n * act_dim);
        for r in 0..n {
            for j in 0..act_dim {
                let p = pi[r * act_dim + j];
                let mut d = scratch.input_grad[r * width + obs_dim + j];
                if action_l2 > 0.0 {
                    d += 2.0 * p / per_action * action_l2;
                }
                let mut du = d * (1.0 - p * p);
                if preactivation_l2 > 0.0 {
                    du += 2.0 * u[r * act_dim + j] / per_action * preactivation_l2;
                }
                d_pre[r * act_dim + j] = du;
            }
        }
        let grads = param_grads(actor, s, &mut scratch.actor, &mut scratch.input_grad);
        (value, grads)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::gaussian::GaussianActor;
    use crate::nets::tensors::to_vec;
    use crate::rng::rng_from_seed;

    fn params(critic: &Critic) -> Vec<f32> {
        critic
            .q_nets
            .iter()
            .flat_map(|q| &q.layers)
            .flat_map(|l| {
                let mut v = to_vec(l.weight.val());
                v.extend(to_vec(l.bias.as_ref().expect("bias").val()));
                v
            })
            .collect()
    }

    /// The fused actor step's loss and gradient equal Burn's graph of the same loss
    /// `−mean Q_1(s, μ(s)) + λ·mean μ(s)²` on the whole batch (odd, so the halves differ in
    /// size) to f32 rounding, on one thread and on two (bit-identical between them); the target
    /// actor's fused forward pass equals Burn's `Actor::forward`.
    #[test]
    fn fused_actor_step_equals_burns_graph() {
        let arch = NetArch::relu(&[24, 16]);
        let mut rng = rng_from_seed(8);
        let nets =
            ActorCriticNets::<Actor>::new(5, 3, 2, &arch, 1e-8, true, &Device::flex(), &mut rng);
        let rows = 13;
        let obs = crate::kernels::seeded_values(rows * 5, 14, false);
        let s = crate::nets::tensors::matrix(&obs, rows, 5, &nets.inner);
        let (action_l2, preactivation_l2) = (0.7, 0.3);

        let critic = nets.critic.clone().no_grad();
        let pi = nets.actor.forward(s.clone().autodiff());
        let u = nets.actor.net.forward(s.clone().autodiff());
        let loss = critic.q1(s.clone().autodiff(), pi.clone()).mean().neg()
            + pi.square().mean().mul_scalar(action_l2)
            + u.square().mean().mul_scalar(preactivation_l2);
        let want_value = loss.clone().into_scalar::<f32>();
        let want = GradientsParams::from_grads(loss.backward(), &nets.actor);

        let mut got = Vec::new();
        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (value, grads) =
                pool.install(|| nets.actor_loss_gradient(&obs, rows, action_l2, preactivation_l2));
            assert!(
                (value - want_value).abs() <= 1e-6 * want_value.abs().max(1.0),
                "{value} vs {want_value}"
            );
            let mut all = vec![value];
            for layer in &nets.actor.net.layers {
                let (w, b) = (layer.weight.id, layer.bias.as_ref().unwrap().id);
                let (gw, ww) = (
                    to_vec(grads.get::<2>(w).unwrap()),
                    to_vec(want.get::<2>(w).unwrap()),
                );
                let (gb, wb) = (
                    to_vec(grads.get::<1>(b).unwrap()),
                    to_vec(want.get::<1>(b).unwrap()),
                );
                let scale = ww.iter().chain(&wb).fold(1e-3f32, |m, v| m.max(v.abs()));
                for (g, w) in gw.iter().chain(&gb).zip(ww.iter().chain(&wb)) {
                    assert!((g - w).abs() <= 1e-5 * scale, "gradient {g} vs Burn {w}");
                }
                all.extend(gw);
                all.extend(gb);
            }
            got.push(all);
        }
        assert_eq!(got[0], got[1], "one thread and two give the same numbers");

        let want_mu = to_vec(nets.target_actor().forward(s));
        let mu = nets.target_actions(&obs, rows);
        for (a, b) in mu.iter().zip(&want_mu) {
            assert!((a - b).abs() <= 1e-6, "target action {a} vs Burn {b}");
        }
    }

    /// DDPG/TD3's actor step beside the critics' blend gives the numbers of the three one after
    /// another (the actor's Adam step, then one blend of the whole critic and of the whole
    /// actor), bit for bit, on one thread and on two.
    #[test]
    fn actor_step_beside_the_blend_equals_them_in_turn() {
        let arch = NetArch::relu(&[6, 5]);
        let device = Device::flex();
        let (rows, tau, lr) = (7, 0.3, 1e-2);
        let obs = crate::kernels::seeded_values(rows * 3, 5, false);
        let build = || {
            let mut rng = rng_from_seed(4);
            let mut nets =
                ActorCriticNets::<Actor>::new(3, 2, 2, &arch, 1e-8, true, &device, &mut rng);
            // Targets unlike the online nets, so that a missed blend shows.
            nets.critic_target = Critic::new(3, 2, 2, &arch, &nets.inner, &mut rng_from_seed(9));
            nets.actor_target = Some(Actor::new(3, 2, &arch, &nets.inner, &mut rng_from_seed(10)));
            nets
        };
        let actor_params = |actor: &Actor| -> Vec<f32> {
            actor
                .net
                .layers
                .iter()
                .flat_map(|l| {
                    let mut v = to_vec(l.weight.val());
                    v.extend(to_vec(l.bias.as_ref().expect("bias").val()));
                    v
                })
                .collect()
        };

        let mut want = build();
        let (_, grads) = want.actor_loss_gradient(&obs, rows, 0.0, 0.0);
        step_in_place(&mut want.actor_optim, lr, &mut want.actor, grads);
        let critic_target =
            polyak_update(&want.critic, std::mem::take(&mut want.critic_target), tau);
        let actor_target = polyak_update(&want.actor, want.actor_target.take().unwrap(), tau);
        let (want_critic, want_actor, want_target) = (
            params(&critic_target),
            actor_params(&want.actor),
            actor_params(&actor_target),
        );
        assert_ne!(want_target, actor_params(build().target_actor()));

        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut nets = build();
            pool.install(|| {
                let (_, grads) = nets.actor_loss_gradient(&obs, rows, 0.0, 0.0);
                nets.step_actor_and_update_targets(lr, grads, tau);
            });
            assert_eq!(
                params(&nets.critic_target),
                want_critic,
                "{threads} threads"
            );
            assert_eq!(actor_params(&nets.actor), want_actor, "{threads} threads");
            assert_eq!(
                actor_params(nets.target_actor()),
                want_target,
                "{threads} threads"
            );
        }
    }

    /// Without a target actor (SAC) the critic heads are blended side by side: the numbers of
    /// one blend of the whole critic, bit for bit, on one thread and on two.
    #[test]
    fn heads_blended_side_by_side_equal_one_blend() {
        let arch = NetArch::relu(&[6, 5]);
        let device = Device::flex();
        for threads in [1, 2] {
            let mut rng = rng_from_seed(3);
            let mut nets = ActorCriticNets::<GaussianActor>::new(
                3, 2, 2, &arch, 1e-8, false, &device, &mut rng,
            );
            let other = Critic::new(3, 2, 2, &arch, &nets.inner, &mut rng_from_seed(9));
            nets.critic_target = other.clone();
            let want = params(&polyak_update(&nets.critic, other, 0.3));
            assert_ne!(want, params(&nets.critic_target));
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| nets.soft_update_critic_targets(0.3));
            assert_eq!(params(&nets.critic_target), want, "{threads} threads");
        }
    }
}
