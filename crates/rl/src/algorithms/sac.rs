//! SAC, soft actor-critic (Haarnoja et al. 2018; SPEC Eq. 4.27–4.31): a tanh-squashed Gaussian
//! actor trained by reparameterisation, clipped double Q with an entropy term in the target,
//! and automatic tuning of the temperature α. Follows SB3 2.2.1's `SAC.train`.

use std::path::Path;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::algorithms::config::{common_settings, require, AgentConfig, CommonSettings};
use crate::algorithms::core::{
    agent_from_core, algorithm_from_core, check_batch, finite_loss, finite_value, normal_matrix,
    normal_values, AgentCore, BatchRows, Lap,
};
use crate::algorithms::lr_schedule::LrSchedule;
use crate::algorithms::{ActorWeights, Agent, Losses, OffPolicyAlgorithm, TrainFreq};
use crate::buffers::replay::Batch;
use crate::error::Result;
use crate::kernels::scratch::concat_columns;
use crate::nets::actor_critic::{adam, ActorCriticNets};
use crate::nets::adam::step_in_place;
use crate::nets::gaussian::GaussianActor;
use crate::nets::gaussian_step;
use crate::nets::mlp::NetArch;
use crate::nets::polyak::polyak_update;
use crate::nets::temperature::{auto_target_entropy, EntCoef, Temperature};
use crate::nets::tensors::{column, matrix, write_into};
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
    /// τ of the averaged actor `θ̄ ← τθ + (1 − τ)θ̄`, blended after every actor step and kept
    /// for acting only (nothing in training reads it, so the trained networks and every loss
    /// are SB3's): the Polyak average of the last ~1/τ actors, which smooths the updates'
    /// noise out of the weights as DDPG's and TD3's target actor does. 0: no averaged actor
    /// (SB3, the thesis). Default 0.005.
    pub actor_average_tau: f64,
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
            actor_average_tau: 0.005,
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
        })?;
        let tau = self.actor_average_tau;
        require((0.0..=1.0).contains(&tau), || {
            format!("actor_average_tau must be in [0, 1] (0: no averaged actor), got {tau}")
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
    /// The squashed Gaussian actor and the critics; `actor_target` holds the averaged actor
    /// (acting only) when `actor_average_tau` is above 0.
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
            config.actor_average_tau > 0.0,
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
        let b = BatchRows::new(batch, c.obs_clip);
        let mut clock = Lap::start();

        // Eq. 4.29, reparameterised action a = tanh(μ(s) + σ(s) ⊙ ξ), ξ ~ N(0, I), and log π(a|s):
        // ξ drawn here, the action computed in the actor's step below (its parameters do not
        // change before it). Every pass here is the fused one (kernels/, gaussian_step.rs).
        let xi = normal_values(&mut core.rng, rows * m, 1.0);

        // Eq. 4.28, soft target: y = r + γ (1 − d) (min_i Q'_i(s', a') − α log π(a'|s')), a' ~ π(·|s').
        // (a' and log π(a'|s') on the batch's two halves side by side: rows are independent.)
        let xi_next = normal_values(&mut core.rng, rows * m, 1.0);
        let (next_actions, next_log_prob) =
            gaussian_step::sample_rows(&nets.actor, &b.next_obs, &xi_next, rows);
        let mut next_input = Vec::new();
        concat_columns(&mut next_input, &b.next_obs, core.obs_dim, &next_actions, m);
        let next_q = nets.critic_target.min_q_rows(&next_input, rows);
        let gamma = c.gamma as f32;
        let y: Vec<f32> = (0..rows)
            .map(|i| {
                let soft = next_q[i] - next_log_prob[i] * alpha;
                batch.rewards[i] + (1.0 - batch.terminated[i]) * (soft * gamma)
            })
            .collect();
        core.times.targets_s += clock.lap();

        // Eq. 4.27, critic loss J_Q = ½ Σ_i mean (Q_i(s, a) − y)².
        // (The heads step in parallel, each on its own term: Critic::fit.)
        let critic_value = nets.critic.fit(
            &mut nets.critic_optims,
            &b.critic_input,
            &y,
            0.5,
            lr,
            |loss| finite_value(loss, "SAC", "critic", step),
        )?;
        core.times.critic_s += clock.lap();

        // Eq. 4.30, actor loss J_π = mean(α log π(a|s) − min_i Q_i(s, a)) with the updated critics,
        // as two half-batch terms side by side, each a sum over its rows divided by the whole
        // batch size; log π(a|s) comes back, detached, for the temperature.
        let (value, grads, log_prob) =
            gaussian_step::actor_loss_gradient(&nets.actor, &nets.critic, &b.obs, &xi, rows, alpha);
        let actor_value = finite_value(value, "SAC", "actor", step)?;
        step_in_place(&mut nets.actor_optim, lr, &mut nets.actor, grads);
        // The averaged actor θ̄ ← τθ + (1 − τ)θ̄: read by no loss, delivered for acting.
        if let Some(average) = nets.actor_target.take() {
            nets.actor_target = Some(polyak_update(&nets.actor, average, c.actor_average_tau));
        }
        let log_prob = column(&log_prob, &nets.inner);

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
            nets.soft_update_critic_targets(c.tau);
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
        // A checkpoint from before averaged actors (no `actor_target.bpk`): the average starts
        // at the loaded actor and forgets that start as (1 − τ)ⁿ (e⁻⁵⁰ after 10 000 updates
        // at τ = 0.005).
        let average = self.nets.actor_target.take();
        self.nets.load(dir)?;
        if let Some(average) = average {
            let file = dir.join(ActorWeights::Target.file());
            self.nets.actor_target = Some(if file.is_file() {
                load_module(average, &file)?
            } else {
                self.nets.actor.valid()
            });
        }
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
        self.nets.actor_target.is_some()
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

    /// Every float parameter of a module, in traversal order.
    fn flat<M: Module>(module: &M) -> Vec<f32> {
        struct Flat(Vec<f32>);
        impl burn::module::ModuleVisitor for Flat {
            fn visit_float<const D: usize>(
                &mut self,
                param: &burn::module::Param<burn::tensor::Tensor<D>>,
            ) {
                self.0
                    .extend(crate::nets::tensors::to_vec(param.val().inner()));
            }
        }
        let mut f = Flat(Vec::new());
        module.visit(&mut f);
        f.0
    }

    fn averaged(tau: f64) -> Sac {
        let config = SacConfig {
            net_arch: NetArch::relu(&[8, 8]),
            learning_rate: 1e-2,
            actor_average_tau: tau,
            ..SacConfig::default()
        };
        Sac::new(config, 3, 2, 5, &Device::flex()).expect("valid")
    }

    #[test]
    fn without_an_averaged_actor_there_is_no_target_actor_to_load() {
        let mut agent = averaged(0.0);
        assert!(!agent.has_target_actor());
        let dir = std::env::temp_dir().join(format!("armgym-sac-policy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        agent.save_policy(&dir).unwrap();
        assert!(!dir.join("actor_target.bpk").exists());
        agent.load_policy(&dir, ActorWeights::Online).unwrap();
        let e = agent.load_policy(&dir, ActorWeights::Target).unwrap_err();
        assert!(e.to_string().contains("no target actor"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The averaged actor is the recurrence θ̄ₖ = τθₖ + (1 − τ)θ̄ₖ₋₁ from θ̄₀ = θ₀ over the
    /// actors after each update, recomputed here in f64 from the online weights; and it
    /// changes nothing in training: every loss equals an agent's without it, bit for bit.
    #[test]
    fn averaged_actor_is_the_polyak_recurrence_and_leaves_training_unchanged() {
        let b = batch();
        let tau = 0.2;
        let mut with = averaged(tau);
        let mut without = averaged(0.0);
        assert!(with.has_target_actor());
        let mut expected: Vec<f64> = flat(&with.nets.actor).into_iter().map(f64::from).collect();
        for _ in 0..12 {
            assert_eq!(with.update(&b).unwrap(), without.update(&b).unwrap());
            for (e, &o) in expected.iter_mut().zip(&flat(&with.nets.actor)) {
                *e = tau * f64::from(o) + (1.0 - tau) * *e;
            }
        }
        assert_eq!(flat(&with.nets.actor), flat(&without.nets.actor));
        let got = flat(with.nets.actor_target.as_ref().unwrap());
        let online = flat(&with.nets.actor);
        assert_eq!(got.len(), expected.len());
        let mut moved = 0;
        for ((g, e), o) in got.iter().zip(&expected).zip(&online) {
            assert!((f64::from(*g) - e).abs() < 1e-5, "{g} vs {e}");
            moved += usize::from(g != o);
        }
        assert!(moved > got.len() / 2, "the average is the online actor");
    }

    /// The delivered policy folder holds the averaged actor; loading it as the target actor
    /// acts with its mean action.
    #[test]
    fn averaged_actor_is_saved_and_acts_as_the_target_actor() {
        let b = batch();
        let mut agent = averaged(0.3);
        for _ in 0..5 {
            agent.update(&b).unwrap();
        }
        let dir = std::env::temp_dir().join(format!("armgym-sac-avg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        agent.save_policy(&dir).unwrap();
        let obs = [0.3, -0.2, 0.5, 0.1, 0.0, -0.4];
        let mut expected = vec![0.0; 4];
        let x = matrix(&obs, 2, 3, &agent.nets.inner);
        write_into(
            agent.nets.actor_target.as_ref().unwrap().deterministic(x),
            &mut expected,
        );
        let mut online = vec![0.0; 4];
        agent.act(&obs, true, &mut online).unwrap();
        let mut fresh = averaged(0.3);
        fresh.load_policy(&dir, ActorWeights::Target).unwrap();
        let mut got = vec![0.0; 4];
        fresh.act(&obs, true, &mut got).unwrap();
        assert_eq!(got, expected);
        assert_ne!(got, online);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A checkpoint written without an averaged actor resumes with the average starting at
    /// the loaded actor.
    #[test]
    fn checkpoint_without_averaged_actor_starts_the_average_at_the_actor() {
        let b = batch();
        let mut old = averaged(0.0);
        for _ in 0..3 {
            old.update(&b).unwrap();
        }
        let dir = std::env::temp_dir().join(format!("armgym-sac-old-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        old.save(&dir).unwrap();
        let mut resumed = averaged(0.005);
        resumed.load(&dir).unwrap();
        let average = flat(resumed.nets.actor_target.as_ref().unwrap());
        assert_eq!(average, flat(&old.nets.actor));
        assert_eq!(resumed.update(&b).unwrap(), old.update(&b).unwrap());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn actor_average_tau_outside_zero_one_is_an_error() {
        for tau in [-0.1, 1.5, f64::NAN] {
            let config = SacConfig {
                actor_average_tau: tau,
                ..SacConfig::default()
            };
            let e = config.validate().unwrap_err().to_string();
            assert!(e.contains("actor_average_tau"), "{tau}: {e}");
        }
    }

    /// SB3's `predict` default samples from the squashed Gaussian (THESIS_CODE §2.3): actions
    /// vary from call to call around the mean action and ignore the collection-time random
    /// actions (here every collected action would be uniform).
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
        let (a, r) = (&agent.nets.actor_target, &restored.nets.actor_target);
        assert_eq!(flat(a.as_ref().unwrap()), flat(r.as_ref().unwrap()));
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
