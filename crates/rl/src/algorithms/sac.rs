//! SAC, soft actor-critic (Haarnoja et al. 2018; SPEC Eq. 4.27–4.31): a tanh-squashed Gaussian
//! actor trained by reparameterisation, clipped double Q with an entropy term in the target,
//! and automatic tuning of the temperature α. Follows SB3 2.2.1's `SAC.train`.

use std::path::Path;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

use crate::algorithms::config::{common_settings, require, AgentConfig, CommonSettings};
use crate::algorithms::core::{
    agent_from_core, algorithm_from_core, check_batch, finite_loss, finite_value, normal_matrix,
    AgentCore, BatchRows, BatchTensors, Lap,
};
use crate::algorithms::lr_schedule::LrSchedule;
use crate::algorithms::{ActorWeights, Agent, Losses, OffPolicyAlgorithm, TrainFreq};
use crate::buffers::replay::Batch;
use crate::error::Result;
use crate::nets::actor_critic::{adam, ActorCriticNets};
use crate::nets::critic::Critic;
use crate::nets::gaussian::GaussianActor;
use crate::nets::mlp::NetArch;
use crate::nets::temperature::{auto_target_entropy, EntCoef, Temperature};
use crate::nets::tensors::{matrix, write_into};
use crate::parallel::halves;
use crate::record::{load_module, load_optimizer, save_module, save_optimizer};

/// SAC hyperparameters. [`Default`] gives SB3 2.2.1's defaults; [`SacConfig::thesis`] the
/// published runs' settings (THESIS_CODE §2.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SacConfig {
    /// Adam learning rate of actor, critics and temperature. SB3: 3e-4; thesis 1e-3.
    pub learning_rate: f64,
    /// How the learning rate changes over the run: `"constant"` (SB3's default, the published
    /// runs) or `"linear"` (down to 0 at the last step, RL Zoo's `lin_`).
    pub learning_rate_schedule: LrSchedule,
    /// Adam ε. PyTorch's default 1e-8.
    pub adam_epsilon: f64,
    /// Replay capacity. SB3: 10⁶.
    pub buffer_size: usize,
    /// Environment steps with random actions before learning. SB3: 100.
    pub learning_starts: usize,
    /// Minibatch size. SB3: 256; thesis 256.
    pub batch_size: usize,
    /// Soft target update coefficient τ. SB3: 0.005.
    pub tau: f64,
    /// Discount γ. SB3: 0.99; thesis 0.95.
    pub gamma: f64,
    /// Training frequency. SB3: every step.
    pub train_freq: TrainFreq,
    /// Updates per training round, −1 for as many as steps collected. SB3: 1.
    pub gradient_steps: i64,
    /// α: `"auto"` (learned from 1), `"auto_<init>"` or a fixed number. SB3: `"auto"`.
    pub ent_coef: EntCoef,
    /// Target entropy of the automatic α; `None`: −dim(A) (SB3 `"auto"`).
    pub target_entropy: Option<f64>,
    /// Critic targets are updated every this many updates. SB3: 1.
    pub target_update_interval: u64,
    /// Number of critics (the target and the actor use their minimum). SB3: 2.
    pub n_critics: usize,
    /// Hidden layers of actor and critics. SB3: `[256, 256]` ReLU; thesis `[256, 256, 256]`.
    pub net_arch: NetArch,
    /// σ of Gaussian noise added to the sampled exploring action (SB3 applies a configured
    /// `action_noise` to SAC too); `None` for none. SB3: none; thesis 0.1.
    pub action_noise: Option<f64>,
    /// Probability of a uniform random exploring action. SB3: 0; Table B.1: 0.3.
    pub random_action_prob: f64,
    /// Observations clipped to ±this before the networks; `None`: not clipped (SB3, thesis).
    pub obs_clip: Option<f64>,
}

impl Default for SacConfig {
    fn default() -> Self {
        Self {
            learning_rate: 3e-4,
            learning_rate_schedule: LrSchedule::Constant,
            adam_epsilon: 1e-8,
            buffer_size: 1_000_000,
            learning_starts: 100,
            batch_size: 256,
            tau: 0.005,
            gamma: 0.99,
            train_freq: TrainFreq::Steps(1),
            gradient_steps: 1,
            ent_coef: EntCoef::default(),
            target_entropy: None,
            target_update_interval: 1,
            n_critics: 2,
            net_arch: NetArch::relu(&[256, 256]),
            action_noise: None,
            random_action_prob: 0.0,
            obs_clip: None,
        }
    }
}

impl AgentConfig for SacConfig {
    /// The published SAC runs (THESIS_CODE §2.1): learning rate 1e-3, γ = 0.95, batch 256,
    /// `[256, 256, 256]`, action noise σ = 0.1 on top of the sampled action.
    fn thesis() -> Self {
        Self {
            learning_rate: 1e-3,
            gamma: 0.95,
            batch_size: 256,
            net_arch: NetArch::relu(&[256, 256, 256]),
            action_noise: Some(0.1),
            ..Self::default()
        }
    }

    fn common(&self) -> CommonSettings {
        common_settings!(self)
    }

    fn validate_own(&self) -> Result<()> {
        require(self.target_update_interval >= 1, || {
            "target_update_interval must be at least 1".into()
        })
    }
}

impl SacConfig {
    /// [`AgentConfig::thesis`].
    pub fn thesis() -> Self {
        <Self as AgentConfig>::thesis()
    }

    /// [`AgentConfig::validate`].
    pub fn validate(&self) -> Result<()> {
        <Self as AgentConfig>::validate(self)
    }
}

/// The temperature: learned (a module with its own optimizer) or fixed.
enum Alpha {
    Learned {
        temperature: Temperature,
        optimizer: ModuleOptimizer,
        target_entropy: f64,
    },
    Fixed(f32),
}

/// A SAC agent.
pub struct Sac {
    config: SacConfig,
    core: AgentCore,
    /// The squashed Gaussian actor and the critics; no target actor.
    nets: ActorCriticNets<GaussianActor>,
    alpha: Alpha,
}

impl Sac {
    /// A fresh agent for flat observations of `obs_dim` and actions of `act_dim` on `device`,
    /// everything random drawn from `seed`.
    pub fn new(
        config: SacConfig,
        obs_dim: usize,
        act_dim: usize,
        seed: u64,
        device: &Device,
    ) -> Result<Self> {
        config.validate()?;
        let common = config.common();
        let mut core = AgentCore::new("SAC", &common, obs_dim, act_dim, seed);
        let nets = ActorCriticNets::new(
            obs_dim,
            act_dim,
            common.n_critics,
            &common.net_arch,
            common.adam_epsilon,
            false,
            device,
            &mut core.rng,
        );
        let alpha = match config.ent_coef {
            EntCoef::Auto { init } => Alpha::Learned {
                temperature: Temperature::new(init, &nets.device),
                optimizer: adam(config.adam_epsilon),
                target_entropy: config
                    .target_entropy
                    .unwrap_or_else(|| auto_target_entropy(act_dim)),
            },
            EntCoef::Fixed(alpha) => Alpha::Fixed(alpha as f32),
        };
        Ok(Self {
            config,
            core,
            nets,
            alpha,
        })
    }

    /// The policy's actions for a batch of flat observations: samples `tanh(μ + σ ⊙ ξ)` when
    /// `sample`, else the mean action `tanh(μ)`.
    fn policy_actions(&mut self, obs: &[f32], sample: bool, actions: &mut [f32]) -> Result<()> {
        let rows = self.core.act_rows(obs, actions)?;
        let inner = &self.nets.inner;
        let mut x = matrix(obs, rows, self.core.obs_dim, inner);
        if let Some(c) = self.core.obs_clip {
            x = x.clamp(-c as f32, c as f32);
        }
        let actor = self.nets.actor.valid();
        if sample {
            let noise = normal_matrix(&mut self.core.rng, rows, self.core.act_dim, 1.0, inner);
            write_into(actor.sample(x, noise).0, actions);
        } else {
            write_into(actor.deterministic(x), actions);
        }
        Ok(())
    }

    /// The configuration.
    pub fn config(&self) -> &SacConfig {
        &self.config
    }

    /// The actor.
    pub fn actor(&self) -> &GaussianActor {
        &self.nets.actor
    }

    /// The current temperature α.
    pub fn alpha(&self) -> f32 {
        match &self.alpha {
            Alpha::Learned { temperature, .. } => temperature.alpha(),
            Alpha::Fixed(a) => *a,
        }
    }
}

/// SAC's actor loss `J_π = mean(α log π(a|s) − min_i Q_i(s, a))` (SPEC Eq. 4.30) with
/// `a = tanh(μ(s) + σ(s) ⊙ ξ)` for the batch's observations `obs` and noise `xi` (both without
/// autodiff): its value, its gradient with respect to the actor (the critics held constant),
/// and `log π(a|s)` (`B × 1`, detached, for the temperature's step). Computed as two
/// half-batch terms side by side, each a sum over its rows divided by the whole batch size
/// ([`halves::loss_gradient_with`]); `log π` is that of one whole-batch call, bit for bit.
fn actor_loss_gradient(
    actor: &GaussianActor,
    critic: &Critic,
    obs: Tensor<2>,
    xi: Tensor<2>,
    alpha: f32,
    device: &Device,
) -> (f32, GradientsParams, Tensor<2>) {
    let critic = critic.clone().no_grad();
    let obs_dim = obs.dims()[1];
    let (value, grads, log_probs) = halves::loss_gradient_with(
        actor,
        Tensor::cat(vec![obs, xi], 1).autodiff(),
        device,
        |actor, x, batch| {
            let (s, noise) = split_columns(x, obs_dim);
            let (a, log_prob) = actor.sample(s.clone(), noise);
            let loss = (log_prob.clone().mul_scalar(alpha) - critic.min_q_in_turn(s, a))
                .sum()
                .div_scalar(batch);
            (loss, log_prob.detach().inner())
        },
    );
    (value, grads, Tensor::cat(log_probs, 0))
}

/// Columns `[0, at)` and `[at, n)` of a `B × n` matrix: the two inputs (or outputs) of the
/// sampling step stacked side by side so that one row split serves both.
fn split_columns(x: Tensor<2>, at: usize) -> (Tensor<2>, Tensor<2>) {
    let [rows, cols] = x.dims();
    (
        x.clone().slice([0..rows, 0..at]),
        x.slice([0..rows, at..cols]),
    )
}

impl Agent for Sac {
    agent_from_core!();

    fn act(&mut self, obs: &[f32], deterministic: bool, actions: &mut [f32]) -> Result<()> {
        self.policy_actions(obs, !deterministic, actions)?;
        if !deterministic {
            self.core.explore(actions);
        }
        Ok(())
    }

    fn act_predict(&mut self, obs: &[f32], actions: &mut [f32]) -> Result<()> {
        self.policy_actions(obs, true, actions)
    }
}

impl OffPolicyAlgorithm for Sac {
    algorithm_from_core!();

    fn update(&mut self, batch: &Batch) -> Result<Losses> {
        check_batch(batch, self.core.obs_dim, self.core.act_dim)?;
        let alpha = self.alpha();
        let (c, core, nets) = (&self.config, &mut self.core, &mut self.nets);
        let (step, lr) = (core.next_step(), core.lr.rate());
        let (rows, m) = (batch.len, core.act_dim);
        let b = BatchTensors::new(batch, c.obs_clip, &nets.inner);
        let mut clock = Lap::start();

        // Eq. 4.29, reparameterised action a = tanh(μ(s) + σ(s) ⊙ ξ), ξ ~ N(0, I), and log π(a|s):
        // ξ drawn here, the action computed in the actor's step below (its parameters do not
        // change before it).
        let xi = normal_matrix(&mut core.rng, rows, m, 1.0, &nets.inner);
        let obs_dim = core.obs_dim;

        // Eq. 4.28, soft target: y = r + γ (1 − d) (min_i Q'_i(s', a') − α log π(a'|s')), a' ~ π(·|s').
        // (a' and log π(a'|s') on the batch's two halves side by side, as one `[s', ξ']` matrix:
        // rows are independent, so the numbers are those of one call.)
        let xi_next = normal_matrix(&mut core.rng, rows, m, 1.0, &nets.inner);
        let actor = nets.actor.valid();
        let next = halves::map_rows(Tensor::cat(vec![b.next_obs.clone(), xi_next], 1), |x| {
            let (s, noise) = split_columns(x, obs_dim);
            let (a, log_prob) = actor.sample(s, noise);
            Tensor::cat(vec![a, log_prob], 1)
        });
        let (next_actions, next_log_prob) = split_columns(next, m);
        let next_q =
            nets.critic_target.min_q(b.next_obs, next_actions) - next_log_prob.mul_scalar(alpha);
        let y = b.rewards + b.not_terminated * next_q.mul_scalar(c.gamma);
        core.times.targets_s += clock.lap();

        // Eq. 4.27, critic loss J_Q = ½ Σ_i mean (Q_i(s, a) − y)².
        // (The heads step in parallel, each on its own term: Critic::fit.)
        let mut y_values = vec![0.0f32; rows];
        write_into(y, &mut y_values);
        let critic_value = nets.critic.fit(
            &mut nets.critic_optims,
            &BatchRows::new(batch, c.obs_clip).critic_input,
            &y_values,
            0.5,
            lr,
            |loss| finite_value(loss, "SAC", "critic", step),
        )?;
        core.times.critic_s += clock.lap();

        // Eq. 4.30, actor loss J_π = mean(α log π(a|s) − min_i Q_i(s, a)) with the updated critics,
        // as two half-batch terms side by side (halves.rs), each a sum over its rows divided by
        // the whole batch size; each half returns its log π(a|s), detached, for the temperature.
        let (value, grads, log_prob) =
            actor_loss_gradient(&nets.actor, &nets.critic, b.obs, xi, alpha, &nets.device);
        let actor_value = finite_value(value, "SAC", "actor", step)?;
        nets.actor = nets.actor_optim.step(lr, nets.actor.clone(), grads);

        // Eq. 4.31, temperature: J(α) = −mean(log α · (log π(a|s) + H̄)); α was read before the
        // update, and nothing else depends on this step, so it may come last.
        let mut ent_coef_loss = None;
        if let Alpha::Learned {
            temperature,
            optimizer,
            target_entropy,
        } = &mut self.alpha
        {
            let gap = log_prob.autodiff().add_scalar(*target_entropy);
            let loss = (temperature.log_alpha().unsqueeze::<2>() * gap)
                .mean()
                .neg();
            ent_coef_loss = Some(finite_loss(&loss, "SAC", "entropy coefficient", step)?);
            let grads = GradientsParams::from_grads(loss.backward(), &*temperature);
            *temperature = optimizer.step(lr, temperature.clone(), grads);
        }
        core.times.actor_s += clock.lap();

        // Soft target update of the critics θ' ← τθ + (1 − τ)θ' (no target actor).
        if step.is_multiple_of(c.target_update_interval) {
            nets.soft_update_targets(c.tau);
        }
        core.times.polyak_s += clock.lap();

        core.n_updates = step;
        Ok(Losses {
            critic: critic_value,
            actor: Some(actor_value),
            ent_coef: Some(alpha),
            ent_coef_loss,
        })
    }

    fn save(&self, dir: &Path) -> Result<()> {
        self.nets.save(dir)?;
        if let Alpha::Learned {
            temperature,
            optimizer,
            ..
        } = &self.alpha
        {
            save_module(temperature, &dir.join("temperature.bpk"))?;
            save_optimizer(optimizer, &dir.join("temperature_optimizer.bpk"))?;
        }
        self.core.save(dir)
    }

    fn load(&mut self, dir: &Path) -> Result<()> {
        self.nets.load(dir)?;
        if let Alpha::Learned {
            temperature,
            optimizer,
            ..
        } = &mut self.alpha
        {
            *temperature = load_module(temperature.clone(), &dir.join("temperature.bpk"))?;
            *optimizer = load_optimizer(optimizer.clone(), &dir.join("temperature_optimizer.bpk"))?;
        }
        self.core.load(dir)
    }

    fn save_policy(&self, dir: &Path) -> Result<()> {
        self.nets.save_policy(dir)
    }

    fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()> {
        self.nets.load_policy(dir, actor, self.core.name)
    }

    fn has_target_actor(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::noise::fill_uniform;
    use crate::error::RlError;
    use crate::rng::rng_from_seed;

    fn small(ent_coef: EntCoef, target_entropy: Option<f64>) -> Sac {
        let config = SacConfig {
            net_arch: NetArch::relu(&[8, 8]),
            ent_coef,
            target_entropy,
            learning_rate: 1e-2,
            ..SacConfig::default()
        };
        Sac::new(config, 3, 2, 5, &Device::flex()).expect("valid")
    }

    fn batch() -> Batch {
        let mut b = Batch::new(32, 3, 2);
        let mut rng = rng_from_seed(2);
        fill_uniform(&mut rng, &mut b.obs);
        fill_uniform(&mut rng, &mut b.next_obs);
        fill_uniform(&mut rng, &mut b.actions);
        fill_uniform(&mut rng, &mut b.rewards);
        b
    }

    /// The actor's step on two half-batch terms (on a one- and a two-thread pool) gives the
    /// loss, the gradient and `log π` of the plain whole-batch Burn graph: the gradient to f32
    /// rounding (the batch sums are added in another order), `log π` bit for bit. Odd batch.
    #[test]
    fn actor_halves_equal_the_whole_batch_graph() {
        use crate::nets::tensors::to_vec;
        use burn::tensor::Distribution;
        let agent = small(EntCoef::default(), None);
        let nets = &agent.nets;
        let obs = Tensor::<2>::random([33, 3], Distribution::Uniform(-1.0, 1.0), &nets.inner);
        let xi = Tensor::<2>::random([33, 2], Distribution::Normal(0.0, 1.0), &nets.inner);
        let alpha = 0.3;

        let (a, log_prob) = nets
            .actor
            .sample(obs.clone().autodiff(), xi.clone().autodiff());
        let critic = nets.critic.clone().no_grad();
        let whole = (log_prob.clone().mul_scalar(alpha)
            - critic.min_q_in_turn(obs.clone().autodiff(), a))
        .mean();
        let whole_value = whole.clone().into_scalar::<f32>();
        let whole_grads = GradientsParams::from_grads(whole.backward(), &nets.actor);
        let whole_log_prob = to_vec(log_prob.inner());

        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (value, grads, log_prob) = pool.install(|| {
                actor_loss_gradient(
                    &nets.actor,
                    &nets.critic,
                    obs.clone(),
                    xi.clone(),
                    alpha,
                    &nets.device,
                )
            });
            assert!((value - whole_value).abs() <= 1e-6 * whole_value.abs().max(1.0));
            assert_eq!(to_vec(log_prob), whole_log_prob);
            let mut compared = 0;
            let layers = nets
                .actor
                .latent
                .layers
                .iter()
                .chain([&nets.actor.mu, &nets.actor.log_std]);
            for layer in layers {
                let w = layer.weight.id;
                let b = layer.bias.as_ref().unwrap().id;
                let pairs = [
                    (
                        to_vec(grads.get::<2>(w).unwrap()),
                        to_vec(whole_grads.get::<2>(w).unwrap()),
                    ),
                    (
                        to_vec(grads.get::<1>(b).unwrap()),
                        to_vec(whole_grads.get::<1>(b).unwrap()),
                    ),
                ];
                for (got, want) in pairs {
                    assert_eq!(got.len(), want.len());
                    assert!(
                        want.iter().any(|g| *g != 0.0),
                        "a zero gradient proves nothing"
                    );
                    for (g, w) in got.iter().zip(&want) {
                        assert!((g - w).abs() <= 1e-6 * (1.0 + w.abs()), "{g} vs {w}");
                    }
                    compared += 1;
                }
            }
            assert_eq!(compared, 8);
        }
    }

    #[test]
    fn alpha_rises_when_entropy_is_below_target_and_falls_when_above() {
        let b = batch();
        // A 2-D squashed Gaussian has entropy far below +10 and far above −50.
        let mut wants_more = small(EntCoef::Auto { init: 1.0 }, Some(10.0));
        let mut wants_less = small(EntCoef::Auto { init: 1.0 }, Some(-50.0));
        for _ in 0..20 {
            wants_more.update(&b).expect("finite");
            wants_less.update(&b).expect("finite");
        }
        assert!(wants_more.alpha() > 1.1, "α = {}", wants_more.alpha());
        assert!(wants_less.alpha() < 0.9, "α = {}", wants_less.alpha());
        // Adam moves log α by about the learning rate per step.
        assert!(wants_more.alpha() < (20.0f32 * 1.1e-2).exp());
    }

    /// SB3's `predict` default samples from the squashed Gaussian (THESIS_CODE §2.3): actions
    /// vary from call to call around the mean action and ignore the collection-time random
    /// actions (here every collected action would be uniform).
    #[test]
    fn has_no_target_actor_to_load() {
        let mut agent = Sac::new(
            SacConfig {
                net_arch: NetArch::relu(&[8, 8]),
                ..SacConfig::default()
            },
            3,
            2,
            5,
            &Device::flex(),
        )
        .expect("valid");
        let dir = std::env::temp_dir().join(format!("armgym-sac-policy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        agent.save_policy(&dir).unwrap();
        assert!(!dir.join("actor_target.bpk").exists());
        agent.load_policy(&dir, ActorWeights::Online).unwrap();
        let e = agent.load_policy(&dir, ActorWeights::Target).unwrap_err();
        assert!(e.to_string().contains("no target actor"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn predict_actions_sample_the_policy_without_exploration() {
        let mut agent = Sac::new(
            SacConfig {
                net_arch: NetArch::relu(&[8, 8]),
                random_action_prob: 1.0,
                ..SacConfig::default()
            },
            3,
            2,
            5,
            &Device::flex(),
        )
        .expect("valid");
        let n = 4000;
        let obs: Vec<f32> = (0..n).flat_map(|_| [0.3, -0.2, 0.5]).collect();
        let mut mean = vec![0.0; 2 * n];
        agent.act(&obs, true, &mut mean).unwrap();
        let mut a = vec![0.0; 2 * n];
        agent.act_predict(&obs, &mut a).unwrap();
        // The pre-tanh samples u = atanh(a) are N(μ, σ²) with μ = atanh(mean action); the
        // initial policy's σ is about 1, so their average is within 4.5 σ/√n of μ.
        for j in 0..2 {
            let u: Vec<f64> = (0..n).map(|i| f64::from(a[2 * i + j]).atanh()).collect();
            let avg = u.iter().sum::<f64>() / n as f64;
            let sd = (u.iter().map(|x| (x - avg).powi(2)).sum::<f64>() / n as f64).sqrt();
            let mu = f64::from(mean[j]).atanh();
            assert!(sd > 0.3 && sd < 3.0, "axis {j}: spread {sd}");
            assert!(
                (avg - mu).abs() < 4.5 * sd / (n as f64).sqrt(),
                "axis {j}: {avg} vs {mu}"
            );
        }
        // Exactly one policy sample from the agent's stream, nothing after it (with
        // `random_action_prob = 1`, collection would replace every action by a uniform one).
        let mut rng = agent.core.rng.clone();
        let x = matrix(&obs, n, 3, &agent.nets.inner);
        let xi = normal_matrix(&mut rng, n, 2, 1.0, &agent.nets.inner);
        let mut expected = vec![0.0; 2 * n];
        write_into(agent.nets.actor.valid().sample(x, xi).0, &mut expected);
        let mut b = vec![0.0; 2 * n];
        agent.act_predict(&obs, &mut b).unwrap();
        assert_eq!(b, expected);
        assert!(a != b, "two calls drew the same sample");
    }

    #[test]
    fn fixed_alpha_stays_and_is_reported() {
        let b = batch();
        let mut agent = small(EntCoef::Fixed(0.3), None);
        let losses = agent.update(&b).expect("finite");
        assert_eq!(losses.ent_coef, Some(0.3));
        assert_eq!(losses.ent_coef_loss, None);
        assert_eq!(agent.alpha(), 0.3);
    }

    #[test]
    fn saved_agent_continues_identically() {
        let b = batch();
        let mut agent = small(EntCoef::default(), None);
        for _ in 0..3 {
            agent.update(&b).expect("finite");
        }
        let dir = std::env::temp_dir().join(format!("armgym-rl-sac-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        agent.save(&dir).expect("saved");
        let continued: Vec<Losses> = (0..3).map(|_| agent.update(&b).expect("finite")).collect();
        let mut restored = small(EntCoef::default(), None);
        // A different seed: everything must come from the files.
        restored.core.rng = rng_from_seed(77);
        restored.load(&dir).expect("loaded");
        let resumed: Vec<Losses> = (0..3)
            .map(|_| restored.update(&b).expect("finite"))
            .collect();
        assert_eq!(continued, resumed);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_non_finite_loss_names_the_update_step() {
        let mut b = batch();
        b.obs[0] = f32::INFINITY;
        let mut agent = small(EntCoef::Fixed(0.1), None);
        let err = agent.update(&b).unwrap_err();
        assert!(
            matches!(
                err,
                RlError::NonFiniteLoss {
                    algorithm: "SAC",
                    step: 1,
                    ..
                }
            ),
            "{err}"
        );
    }
}
