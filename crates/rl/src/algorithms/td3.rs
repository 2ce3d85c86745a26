//! TD3, twin delayed DDPG (Fujimoto et al. 2018; SPEC Eq. 4.25–4.26): target policy smoothing
//! with clipped noise, clipped double Q, and actor and target updates every `policy_delay`
//! critic updates. Follows SB3 2.2.1's `TD3.train`. DDPG is this update with its own
//! configuration ([`crate::DdpgConfig`], `ddpg.rs`), as SB3 writes `class DDPG(TD3)`.

use std::path::Path;

use burn::module::Module;
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::algorithms::config::{common_settings, require, AgentConfig, CommonSettings};
use crate::algorithms::core::{
    agent_from_core, algorithm_from_core, check_batch, finite_value, normal_values, AgentCore,
    BatchRows, Lap,
};
use crate::algorithms::lr_schedule::LrSchedule;
use crate::algorithms::{ActorWeights, Agent, Losses, OffPolicyAlgorithm, TrainFreq};
use crate::buffers::replay::Batch;
use crate::error::Result;
use crate::kernels::scratch::concat_columns;
use crate::nets::actor::Actor;
use crate::nets::actor_critic::ActorCriticNets;
use crate::nets::critic::Critic;
use crate::nets::mlp::NetArch;
use crate::nets::tensors::{matrix, write_into};

/// TD3 hyperparameters. [`Default`] gives SB3 2.2.1's defaults; [`Td3Config::thesis`] the
/// published runs' settings (THESIS_CODE §2.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Td3Config {
    /// Adam learning rate of actor and critics. SB3: 1e-3; thesis 1e-3.
    pub learning_rate: f64,
    /// How the learning rate changes over the run: `"constant"` (SB3's default, the published
    /// runs) or `"linear"` (down to 0 at the last step, RL Zoo's `lin_`).
    pub learning_rate_schedule: LrSchedule,
    /// Adam ε. PyTorch's default 1e-8 (Burn's own default is 1e-5).
    pub adam_epsilon: f64,
    /// Replay capacity. SB3: 10⁶.
    pub buffer_size: usize,
    /// Environment steps with random actions before learning. SB3: 100.
    pub learning_starts: usize,
    /// Minibatch size. SB3 2.2.1: 100; thesis 256.
    pub batch_size: usize,
    /// Soft target update coefficient τ (θ' ← τθ + (1−τ)θ'). SB3: 0.005.
    pub tau: f64,
    /// Discount γ. SB3: 0.99; thesis 0.95.
    pub gamma: f64,
    /// Training frequency. SB3 2.2.1: once per episode.
    pub train_freq: TrainFreq,
    /// Updates per training round, −1 for as many as steps collected. SB3 2.2.1: −1.
    pub gradient_steps: i64,
    /// Actor and targets are updated once per `policy_delay` critic updates. SB3: 2.
    pub policy_delay: u64,
    /// Standard deviation of the target policy smoothing noise. SB3: 0.2.
    pub target_policy_noise: f64,
    /// The smoothing noise is clipped to ±this. SB3: 0.5.
    pub target_noise_clip: f64,
    /// Number of critics (the target takes their minimum). SB3: 2.
    pub n_critics: usize,
    /// Hidden layers of actor and critics. SB3: `[400, 300]` ReLU; thesis `[256, 256, 256]`.
    pub net_arch: NetArch,
    /// σ of the Gaussian exploration noise added to the actor's action (SB3
    /// `NormalActionNoise`); `None` for none. SB3: none; thesis 0.1 (Table B.1 says 0.2).
    pub action_noise: Option<f64>,
    /// Probability of replacing an exploring action by a uniform random one. SB3: 0;
    /// Table B.1: 0.3.
    pub random_action_prob: f64,
    /// Weight λ of the action penalty `λ·mean(μ(s)²)` added to the actor loss. SB3: 0;
    /// Table B.1: 1.0.
    pub action_l2: f64,
    /// Weight λ_u of the pre-activation penalty `λ_u·mean(u(s)²)` added to the actor loss, `u`
    /// the actor's output before its tanh (rlkit's `policy_pre_activation_weight`). A
    /// saturated tanh passes almost no gradient, so an actor pinned at a corner of the action
    /// box stays there; this term pulls `u` back without limiting the actions themselves
    /// (at |u| = 2, |μ| = 0.96). SB3 and the thesis: 0.
    pub preactivation_l2: f64,
    /// Observations are clipped to ±this before entering any network; `None`: not clipped.
    /// SB3 and the published runs: none; Table B.1: 1.
    pub obs_clip: Option<f64>,
}

impl Default for Td3Config {
    fn default() -> Self {
        Self {
            learning_rate: 1e-3,
            learning_rate_schedule: LrSchedule::Constant,
            adam_epsilon: 1e-8,
            buffer_size: 1_000_000,
            learning_starts: 100,
            batch_size: 100,
            tau: 0.005,
            gamma: 0.99,
            train_freq: TrainFreq::Episodes(1),
            gradient_steps: -1,
            policy_delay: 2,
            target_policy_noise: 0.2,
            target_noise_clip: 0.5,
            n_critics: 2,
            net_arch: NetArch::relu(&[400, 300]),
            action_noise: None,
            random_action_prob: 0.0,
            action_l2: 0.0,
            preactivation_l2: 0.0,
            obs_clip: None,
        }
    }
}

impl AgentConfig for Td3Config {
    /// The published runs (THESIS_CODE §2.1): SB3 defaults with γ = 0.95, batch 256,
    /// `[256, 256, 256]` and Gaussian action noise σ = 0.1.
    fn thesis() -> Self {
        Self {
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
        require(self.policy_delay >= 1, || {
            "policy_delay must be at least 1".into()
        })?;
        require(self.target_policy_noise >= 0.0, || {
            "target_policy_noise must be non-negative".into()
        })?;
        require(self.target_noise_clip >= 0.0, || {
            "target_noise_clip must be non-negative".into()
        })?;
        require(self.action_l2 >= 0.0, || {
            "action_l2 must be non-negative".into()
        })?;
        require(
            self.preactivation_l2.is_finite() && self.preactivation_l2 >= 0.0,
            || "preactivation_l2 must be finite and non-negative".into(),
        )
    }
}

impl Td3Config {
    /// [`AgentConfig::thesis`].
    pub fn thesis() -> Self {
        <Self as AgentConfig>::thesis()
    }

    /// [`AgentConfig::validate`].
    pub fn validate(&self) -> Result<()> {
        <Self as AgentConfig>::validate(self)
    }
}

/// A configuration a [`Td3`] is built from: TD3's own, or DDPG's ([`crate::DdpgConfig`]).
pub trait Td3Variant: AgentConfig {
    /// The algorithm's name in errors and checkpoints (`"TD3"`, `"DDPG"`).
    const NAME: &'static str;

    /// The TD3 settings that run this configuration.
    fn to_td3(&self) -> Td3Config;
}

impl Td3Variant for Td3Config {
    const NAME: &'static str = "TD3";

    fn to_td3(&self) -> Td3Config {
        self.clone()
    }
}

/// A TD3 agent (or, built from a [`crate::DdpgConfig`], a DDPG agent).
pub struct Td3 {
    config: Td3Config,
    core: AgentCore,
    nets: ActorCriticNets<Actor>,
}

impl Td3 {
    /// A fresh agent for flat observations of `obs_dim` and actions of `act_dim` on `device`
    /// (autodiff is enabled on it for training), everything random drawn from `seed`.
    pub fn new<C: Td3Variant>(
        config: C,
        obs_dim: usize,
        act_dim: usize,
        seed: u64,
        device: &Device,
    ) -> Result<Self> {
        config.validate()?;
        let config = config.to_td3();
        let common = config.common();
        let mut core = AgentCore::new(C::NAME, &common, obs_dim, act_dim, seed);
        let nets = ActorCriticNets::new(
            obs_dim,
            act_dim,
            common.n_critics,
            &common.net_arch,
            common.adam_epsilon,
            true,
            device,
            &mut core.rng,
        );
        Ok(Self { config, core, nets })
    }

    /// The configuration (for DDPG: the TD3 settings that run it).
    pub fn config(&self) -> &Td3Config {
        &self.config
    }

    /// The actor `μ`.
    pub fn actor(&self) -> &Actor {
        &self.nets.actor
    }

    /// The critics `Q_i`.
    pub fn critic(&self) -> &Critic {
        &self.nets.critic
    }

    /// Every network and optimizer.
    #[cfg(test)]
    pub(crate) fn nets(&self) -> &ActorCriticNets<Actor> {
        &self.nets
    }

    /// Replaces the online networks (and resets the targets to them): for tests and for
    /// importing weights.
    pub fn set_networks(&mut self, actor: Actor, critic: Critic) {
        self.nets.set_networks(actor, critic);
    }
}

impl Agent for Td3 {
    agent_from_core!();

    fn act(&mut self, obs: &[f32], deterministic: bool, actions: &mut [f32]) -> Result<()> {
        let rows = self.core.act_rows(obs, actions)?;
        let mut x = matrix(obs, rows, self.core.obs_dim, &self.nets.inner);
        if let Some(c) = self.core.obs_clip {
            x = x.clamp(-c as f32, c as f32);
        }
        write_into(self.nets.actor.valid().forward(x), actions);
        if !deterministic {
            self.core.explore(actions);
        }
        Ok(())
    }
}

impl OffPolicyAlgorithm for Td3 {
    algorithm_from_core!();

    fn update(&mut self, batch: &Batch) -> Result<Losses> {
        check_batch(batch, self.core.obs_dim, self.core.act_dim)?;
        let (c, core, nets) = (&self.config, &mut self.core, &mut self.nets);
        let (step, name, lr) = (core.next_step(), core.name, core.lr.rate());
        let b = BatchRows::new(batch, c.obs_clip);
        let (rows, m) = (batch.len, core.act_dim);
        let mut clock = Lap::start();

        // (μ'(s') on the batch's two halves side by side; every pass here is the fused one of
        // kernels/, the values of Burn's graph to f32 rounding.)
        let mut next_actions = nets.target_actions(&b.next_obs, rows);
        // Eq. 4.25, target policy smoothing: ã = clip(μ'(s') + clip(ε, −c, c), −1, 1), ε ~ N(0, σ̃).
        // DDPG (Eq. 4.24) has σ̃ = 0: ã = μ'(s'), no noise drawn.
        if c.target_policy_noise > 0.0 {
            let noise = normal_values(&mut core.rng, rows * m, c.target_policy_noise);
            let clip = c.target_noise_clip as f32;
            for (a, e) in next_actions.iter_mut().zip(noise) {
                *a = (*a + e.clamp(-clip, clip)).clamp(-1.0, 1.0);
            }
        }
        // Eq. 4.26, clipped double Q: y = r + γ (1 − d) min_i Q'_i(s', ã).
        let mut next_input = Vec::new();
        concat_columns(&mut next_input, &b.next_obs, core.obs_dim, &next_actions, m);
        let next_q = nets.critic_target.min_q_rows(&next_input, rows);
        let gamma = c.gamma as f32;
        let y: Vec<f32> = (0..rows)
            .map(|i| batch.rewards[i] + (1.0 - batch.terminated[i]) * (next_q[i] * gamma))
            .collect();
        core.times.targets_s += clock.lap();

        // Critic loss Σ_i mean (Q_i(s, a) − y)², one Adam step on every critic.
        // (The heads step in parallel, each on its own term: Critic::fit.)
        let critic_value = nets.critic.fit(
            &mut nets.critic_optims,
            &b.critic_input,
            &y,
            1.0,
            lr,
            |loss| finite_value(loss, name, "critic", step),
        )?;
        core.times.critic_s += clock.lap();

        // Delayed policy update (DDPG: every step): actor loss −mean Q_1(s, μ(s)) (+ λ·mean μ(s)²
        // + λ_u·mean u(s)², u before the tanh).
        let mut actor_value = None;
        if step.is_multiple_of(c.policy_delay) {
            // (As two half-batch terms side by side: ActorCriticNets::actor_loss_gradient.)
            let (value, grads) =
                nets.actor_loss_gradient(&b.obs, rows, c.action_l2, c.preactivation_l2);
            actor_value = Some(finite_value(value, name, "actor", step)?);
            core.times.actor_s += clock.lap();
            // The actor's Adam step, then the soft target updates θ' ← τθ + (1 − τ)θ' (the
            // critics' side by side with the actor's step: ActorCriticNets).
            nets.step_actor_and_update_targets(lr, grads, c.tau);
            core.times.polyak_s += clock.lap();
        }

        core.n_updates = step;
        Ok(Losses {
            critic: critic_value,
            actor: actor_value,
            ..Losses::default()
        })
    }

    fn save(&self, dir: &Path) -> Result<()> {
        self.nets.save(dir)?;
        self.core.save(dir)
    }

    fn load(&mut self, dir: &Path) -> Result<()> {
        self.nets.load(dir)?;
        self.core.load(dir)
    }

    fn save_policy(&self, dir: &Path) -> Result<()> {
        self.nets.save_policy(dir)
    }

    fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()> {
        self.nets.load_policy(dir, actor, self.core.name)
    }

    fn has_target_actor(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::RlError;
    use crate::nets::actor::Actor;
    use crate::nets::critic::Critic;
    use crate::nets::mlp::{linear_from_values, Activation, Mlp};
    use crate::rng::rng_from_seed;

    /// Actor μ ≡ 0; critics `Q_1 = |a| + 0.5` and `Q_2 = 3|a| − 0.6` (observation ignored),
    /// built from ReLU units `relu(a)` and `relu(−a)`.
    fn hand_networks(device: &Device) -> (Actor, Critic) {
        let actor = Actor {
            net: Mlp::from_layers(
                vec![
                    linear_from_values(&[0.0, 0.0], &[0.0, 0.0], 1, 2, device),
                    linear_from_values(&[0.0, 0.0], &[0.0], 2, 1, device),
                ],
                Activation::Relu,
                true,
            ),
        };
        let q = |k: f32, c: f32| {
            Mlp::from_layers(
                vec![
                    // inputs (s, a) → (relu(a), relu(−a))
                    linear_from_values(&[0.0, 0.0, 1.0, -1.0], &[0.0, 0.0], 2, 2, device),
                    linear_from_values(&[k, k], &[c], 2, 1, device),
                ],
                Activation::Relu,
                true,
            )
        };
        let critic = Critic {
            q_nets: vec![q(1.0, 0.5), q(3.0, -0.6)],
        };
        (actor, critic)
    }

    fn hand_batch() -> Batch {
        let mut batch = Batch::new(4, 1, 1);
        batch.obs.copy_from_slice(&[0.3, -0.2, 0.9, 0.0]);
        batch.next_obs.copy_from_slice(&[0.1, 0.5, -0.7, 0.2]);
        batch.actions.copy_from_slice(&[0.2, -0.4, 0.7, 0.0]);
        batch.rewards.copy_from_slice(&[1.0, -0.5, 0.3, 0.0]);
        batch.terminated.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        batch
    }

    /// `Σ_i mean (Q_i(s, a) − y)²` in f64 with `y = r + γ(1 − d)·next_q`.
    fn expected_critic_loss(batch: &Batch, gamma: f64, next_q: f64) -> f64 {
        let mut loss = 0.0;
        for (k, c) in [(1.0, 0.5), (3.0, -0.6)] {
            let mut sum = 0.0;
            for b in 0..batch.len {
                let a = f64::from(batch.actions[b]).abs();
                let y = f64::from(batch.rewards[b])
                    + gamma * (1.0 - f64::from(batch.terminated[b])) * next_q;
                sum += (k * a + c - y).powi(2);
            }
            loss += sum / batch.len as f64;
        }
        loss
    }

    fn hand_agent(target_policy_noise: f64, target_noise_clip: f64) -> Td3 {
        let config = Td3Config {
            gamma: 0.9,
            target_policy_noise,
            target_noise_clip,
            net_arch: NetArch::relu(&[2]),
            ..Td3Config::default()
        };
        let device = Device::flex();
        let mut agent = Td3::new(config, 1, 1, 0, &device).expect("valid config");
        let (actor, critic) = hand_networks(&device.autodiff());
        agent.set_networks(actor, critic);
        agent
    }

    #[test]
    fn target_without_smoothing_is_the_min_over_critics() {
        // ã = μ'(s') = 0: Q'_1 = 0.5, Q'_2 = −0.6, so the target uses −0.6.
        let mut agent = hand_agent(0.0, 0.5);
        let batch = hand_batch();
        let losses = agent.update(&batch).expect("finite");
        let expected = expected_critic_loss(&batch, 0.9, -0.6);
        assert!(
            (f64::from(losses.critic) - expected).abs() < 1e-5,
            "{} vs {expected}",
            losses.critic
        );
        assert_eq!(losses.actor, None, "the actor waits for policy_delay = 2");
        assert!(agent.update(&batch).expect("finite").actor.is_some());
    }

    #[test]
    fn smoothing_noise_is_clipped() {
        // σ̃ huge: every noise sample clips to ±0.5, so ã = ±0.5 and min(|ã| + 0.5, 3|ã| − 0.6)
        // = 0.9. Without the clip ã would saturate at ±1 and the target would use 1.5.
        let mut agent = hand_agent(1e6, 0.5);
        let batch = hand_batch();
        let losses = agent.update(&batch).expect("finite");
        let expected = expected_critic_loss(&batch, 0.9, 0.9);
        assert!(
            (f64::from(losses.critic) - expected).abs() < 1e-5,
            "{} vs {expected}",
            losses.critic
        );
    }

    #[test]
    fn a_non_finite_loss_names_the_update_step() {
        let mut agent = hand_agent(0.0, 0.5);
        let mut batch = hand_batch();
        agent.update(&batch).expect("finite");
        batch.rewards[2] = f32::NAN;
        match agent.update(&batch) {
            Err(RlError::NonFiniteLoss {
                algorithm,
                loss,
                step,
                ..
            }) => {
                assert_eq!((algorithm, loss, step), ("TD3", "critic", 2));
            }
            other => panic!("expected a non-finite loss error, got {other:?}"),
        }
        assert_eq!(agent.n_updates(), 1);
        let message = agent.update(&batch).unwrap_err().to_string();
        assert!(message.contains("update step 2"), "{message}");
    }

    #[test]
    fn saved_agent_continues_identically() {
        let config = Td3Config {
            net_arch: NetArch::relu(&[8, 8]),
            ..Td3Config::default()
        };
        let device = Device::flex();
        let batch = {
            let mut b = Batch::new(16, 3, 2);
            let mut rng = rng_from_seed(1);
            crate::algorithms::noise::fill_uniform(&mut rng, &mut b.obs);
            crate::algorithms::noise::fill_uniform(&mut rng, &mut b.next_obs);
            crate::algorithms::noise::fill_uniform(&mut rng, &mut b.actions);
            crate::algorithms::noise::fill_uniform(&mut rng, &mut b.rewards);
            b
        };
        let mut agent = Td3::new(config.clone(), 3, 2, 42, &device).expect("valid");
        for _ in 0..5 {
            agent.update(&batch).expect("finite");
        }
        let dir = std::env::temp_dir().join(format!("armgym-rl-td3-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        agent.save(&dir).expect("saved");
        let continued: Vec<Losses> = (0..5)
            .map(|_| agent.update(&batch).expect("finite"))
            .collect();

        let mut restored = Td3::new(config, 3, 2, 7, &device).expect("valid");
        restored.load(&dir).expect("loaded");
        assert_eq!(restored.n_updates(), 5);
        let resumed: Vec<Losses> = (0..5)
            .map(|_| restored.update(&batch).expect("finite"))
            .collect();
        assert_eq!(continued, resumed);
        let obs = [0.1, -0.2, 0.3];
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        agent.act(&obs, false, &mut a).expect("sizes");
        restored.act(&obs, false, &mut b).expect("sizes");
        assert_eq!(a, b);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Six updates (three with the delayed actor and Polyak step) from the same networks and
    /// batches as the float64 numpy reference (`tests/data/deterministic_reference.py`:
    /// hand-written backpropagation, checked against finite differences, and PyTorch's Adam;
    /// smoothing noise 0): every loss and every parameter of actor, critics and targets agree.
    #[test]
    fn updates_match_the_numpy_reference() {
        use crate::numpy_reference::{check_final, check_updates, load};
        let case = load("td3");
        let config = Td3Config {
            learning_rate: case.learning_rate,
            adam_epsilon: case.adam_epsilon,
            gamma: case.gamma,
            tau: case.tau,
            policy_delay: case.policy_delay,
            n_critics: case.n_critics,
            target_policy_noise: 0.0,
            net_arch: NetArch::relu(&case.hidden),
            ..Td3Config::default()
        };
        let device = Device::flex();
        let mut agent = Td3::new(config, case.obs_dim, case.act_dim, 0, &device).expect("valid");
        let autodiff = device.clone().autodiff();
        agent.set_networks(case.actor(&autodiff), case.critic(&autodiff));
        check_updates(&mut agent, &case);
        check_final(&agent, &case);
    }

    #[test]
    fn config_rejects_unknown_keys_and_reads_sb3_forms() {
        let config: Td3Config = toml::from_str(
            "gamma = 0.95\nbatch_size = 256\ntrain_freq = [1, \"episode\"]\naction_noise = 0.1\n[net_arch]\nhidden = [256, 256, 256]\n",
        )
        .expect("valid");
        assert_eq!(config, Td3Config::thesis());
        let steps: Td3Config = toml::from_str("train_freq = 4").expect("valid");
        assert_eq!(steps.train_freq, TrainFreq::Steps(4));
        assert!(toml::from_str::<Td3Config>("gama = 0.95").is_err());
        assert!(toml::from_str::<Td3Config>("train_freq = [1, \"epoch\"]").is_err());
    }
}
