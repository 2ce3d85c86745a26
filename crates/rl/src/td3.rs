//! TD3, twin delayed DDPG (Fujimoto et al. 2018; SPEC Eq. 4.25–4.26): target policy smoothing
//! with clipped noise, clipped double Q, and actor and target updates every `policy_delay`
//! critic updates. Follows SB3 2.2.1's `TD3.train`.

use std::path::Path;

use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::actor_critic::DeterministicNets;
use crate::algorithm::{
    check_batch, finite_loss, finite_value, normal_matrix, require, rows_of, step_in_place,
    ActorWeights, Agent, AgentState, BatchTensors, Lap, Losses, OffPolicyAlgorithm, Schedule,
    TrainFreq, UpdateTimes,
};
use crate::error::Result;
use crate::halves;
use crate::lr_schedule::{LrSchedule, ScheduledRate};
use crate::mlp::NetArch;
use crate::noise::{explore, fill_uniform};
use crate::replay::Batch;
use crate::rng::{rng_from_seed, AgentRng};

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
            obs_clip: None,
        }
    }
}

impl Td3Config {
    /// The published runs (THESIS_CODE §2.1): SB3 defaults with γ = 0.95, batch 256,
    /// `[256, 256, 256]` and Gaussian action noise σ = 0.1.
    pub fn thesis() -> Self {
        Self {
            gamma: 0.95,
            batch_size: 256,
            net_arch: NetArch::relu(&[256, 256, 256]),
            action_noise: Some(0.1),
            ..Self::default()
        }
    }

    /// Checks every value's range.
    pub fn validate(&self) -> Result<()> {
        require(self.learning_rate > 0.0, || {
            "learning_rate must be positive".into()
        })?;
        require(self.batch_size > 0, || {
            "batch_size must be at least 1".into()
        })?;
        require((0.0..=1.0).contains(&self.tau), || {
            "tau must be in [0, 1]".into()
        })?;
        require((0.0..=1.0).contains(&self.gamma), || {
            "gamma must be in [0, 1]".into()
        })?;
        require(
            self.gradient_steps >= 1 || self.gradient_steps == -1,
            || "gradient_steps must be at least 1, or -1".into(),
        )?;
        require(self.policy_delay >= 1, || {
            "policy_delay must be at least 1".into()
        })?;
        require(self.target_policy_noise >= 0.0, || {
            "target_policy_noise must be non-negative".into()
        })?;
        require(self.target_noise_clip >= 0.0, || {
            "target_noise_clip must be non-negative".into()
        })?;
        require(self.n_critics >= 1, || {
            "n_critics must be at least 1".into()
        })?;
        require(self.action_noise.is_none_or(|s| s >= 0.0), || {
            "action_noise must be non-negative".into()
        })?;
        require((0.0..=1.0).contains(&self.random_action_prob), || {
            "random_action_prob must be in [0, 1]".into()
        })?;
        require(self.action_l2 >= 0.0, || {
            "action_l2 must be non-negative".into()
        })?;
        require(self.obs_clip.is_none_or(|c| c > 0.0), || {
            "obs_clip must be positive".into()
        })
    }
}

/// A TD3 agent.
pub struct Td3 {
    config: Td3Config,
    obs_dim: usize,
    act_dim: usize,
    nets: DeterministicNets,
    rng: AgentRng,
    n_updates: u64,
    /// The learning rate of every optimizer, with its schedule.
    lr: ScheduledRate,
    times: UpdateTimes,
}

impl Td3 {
    /// A fresh agent for flat observations of `obs_dim` and actions of `act_dim` on `device`
    /// (autodiff is enabled on it for training), everything random drawn from `seed`.
    pub fn new(
        config: Td3Config,
        obs_dim: usize,
        act_dim: usize,
        seed: u64,
        device: &Device,
    ) -> Result<Self> {
        config.validate()?;
        let mut rng = rng_from_seed(seed);
        let nets = DeterministicNets::new(
            obs_dim,
            act_dim,
            config.n_critics,
            &config.net_arch,
            config.adam_epsilon,
            device,
            &mut rng,
        );
        let lr = ScheduledRate::new(config.learning_rate, config.learning_rate_schedule);
        Ok(Self {
            config,
            obs_dim,
            act_dim,
            nets,
            rng,
            n_updates: 0,
            lr,
            times: UpdateTimes::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Td3Config {
        &self.config
    }

    /// The actor `μ`.
    pub fn actor(&self) -> &crate::actor::Actor {
        &self.nets.actor
    }

    /// The critics `Q_i`.
    pub fn critic(&self) -> &crate::critic::Critic {
        &self.nets.critic
    }

    /// Replaces the online networks (and resets the targets to them): for tests and for
    /// importing weights.
    pub fn set_networks(&mut self, actor: crate::actor::Actor, critic: crate::critic::Critic) {
        self.nets.set_networks(actor, critic);
    }
}

impl Agent for Td3 {
    fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    fn act_dim(&self) -> usize {
        self.act_dim
    }

    fn act(&mut self, obs: &[f32], deterministic: bool, actions: &mut [f32]) -> Result<()> {
        let rows = rows_of("act: observations", obs.len(), self.obs_dim)?;
        crate::error::check_len("act: actions", rows * self.act_dim, actions.len())?;
        self.nets
            .act(obs, rows, self.obs_dim, self.config.obs_clip, actions);
        if !deterministic {
            explore(
                &mut self.rng,
                actions,
                self.act_dim,
                self.config.action_noise,
                self.config.random_action_prob,
            );
        }
        Ok(())
    }

    fn act_random(&mut self, actions: &mut [f32]) {
        fill_uniform(&mut self.rng, actions);
        explore(
            &mut self.rng,
            actions,
            self.act_dim,
            self.config.action_noise,
            0.0,
        );
    }
}

impl OffPolicyAlgorithm for Td3 {
    fn name(&self) -> &'static str {
        "TD3"
    }

    fn schedule(&self) -> Schedule {
        Schedule {
            buffer_size: self.config.buffer_size,
            learning_starts: self.config.learning_starts,
            batch_size: self.config.batch_size,
            train_freq: self.config.train_freq,
            gradient_steps: self.config.gradient_steps,
        }
    }

    fn update(&mut self, batch: &Batch) -> Result<Losses> {
        check_batch(batch, self.obs_dim, self.act_dim)?;
        let step = self.n_updates + 1;
        let c = &self.config;
        let lr = self.learning_rate();
        let nets = &mut self.nets;
        let b = BatchTensors::new(batch, c.obs_clip, &nets.inner);
        let mut clock = Lap::start();

        // Eq. 4.25, target policy smoothing: ã = clip(μ'(s') + clip(ε, −c, c), −1, 1), ε ~ N(0, σ̃).
        let noise = normal_matrix(
            &mut self.rng,
            batch.len,
            self.act_dim,
            c.target_policy_noise,
            &nets.inner,
        )
        .clamp(-c.target_noise_clip as f32, c.target_noise_clip as f32);
        // (μ'(s') on the batch's two halves side by side: halves.rs.)
        let actor_target = &nets.actor_target;
        let next_mu = halves::map_rows(b.next_obs.clone(), |s| actor_target.forward(s));
        let next_actions = (next_mu + noise).clamp(-1.0, 1.0);
        // Eq. 4.26, clipped double Q: y = r + γ (1 − d) min_i Q'_i(s', ã).
        let next_q = nets.critic_target.min_q(b.next_obs, next_actions);
        let y = (b.rewards + b.not_terminated * next_q.mul_scalar(c.gamma)).autodiff();
        self.times.targets_s += clock.lap();

        // Critic loss Σ_i mean (Q_i(s, a) − y)², one Adam step on every critic.
        // (The heads step in parallel, each on its own term: Critic::fit.)
        let (obs, actions) = (b.obs.autodiff(), b.actions.autodiff());
        let critic_value = nets.critic.fit(
            &mut nets.critic_optims,
            (obs.clone(), actions),
            y,
            1.0,
            lr,
            |loss| finite_loss(loss, "TD3", "critic", step),
        )?;
        self.times.critic_s += clock.lap();

        // Delayed policy update: actor loss −mean Q_1(s, μ(s)) (+ λ·mean μ(s)²), then targets.
        let mut actor_value = None;
        if step.is_multiple_of(c.policy_delay) {
            // (As two half-batch terms side by side: DeterministicNets::actor_loss_gradient.)
            let (value, grads) = nets.actor_loss_gradient(obs, c.action_l2);
            actor_value = Some(finite_value(value, "TD3", "actor", step)?);
            step_in_place(&mut nets.actor_optim, lr, &mut nets.actor, grads);
            self.times.actor_s += clock.lap();
            // Soft target updates θ' ← τθ + (1 − τ)θ'.
            nets.soft_update_targets(c.tau);
            self.times.polyak_s += clock.lap();
        }

        self.n_updates = step;
        Ok(Losses {
            critic: critic_value,
            actor: actor_value,
            ..Losses::default()
        })
    }

    fn set_progress_remaining(&mut self, progress_remaining: f64) {
        self.lr.set_progress_remaining(progress_remaining);
    }

    fn learning_rate(&self) -> f64 {
        self.lr.rate()
    }

    fn n_updates(&self) -> u64 {
        self.n_updates
    }

    fn save(&self, dir: &Path) -> Result<()> {
        self.nets.save(dir)?;
        AgentState::of(self.n_updates, &self.rng).save(dir)
    }

    fn load(&mut self, dir: &Path) -> Result<()> {
        self.nets.load(dir)?;
        let state = AgentState::load(dir)?;
        self.n_updates = state.n_updates;
        self.rng = state.rng.restore();
        Ok(())
    }

    fn save_policy(&self, dir: &Path) -> Result<()> {
        self.nets.save_policy(dir)
    }

    fn load_policy(&mut self, dir: &Path, actor: ActorWeights) -> Result<()> {
        self.nets.load_policy(dir, actor)
    }

    fn has_target_actor(&self) -> bool {
        true
    }

    fn update_times(&self) -> UpdateTimes {
        self.times
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor::Actor;
    use crate::critic::Critic;
    use crate::error::RlError;
    use crate::mlp::{linear_from_values, Activation, Mlp};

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
            crate::noise::fill_uniform(&mut rng, &mut b.obs);
            crate::noise::fill_uniform(&mut rng, &mut b.next_obs);
            crate::noise::fill_uniform(&mut rng, &mut b.actions);
            crate::noise::fill_uniform(&mut rng, &mut b.rewards);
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
        check_final(&agent.nets, &case);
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
