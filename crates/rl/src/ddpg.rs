//! DDPG, deep deterministic policy gradient (Lillicrap et al. 2016; SPEC Eq. 4.24), as SB3 2.2.1
//! runs it: TD3 without target smoothing, with the actor and targets updated every step. With
//! more than one critic (the published DDPG+HER runs had two) the target takes their minimum,
//! as SB3 does.

use std::path::Path;

use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::actor_critic::DeterministicNets;
use crate::algorithm::{
    check_batch, finite_loss, finite_value, require, rows_of, step_in_place, ActorWeights, Agent,
    AgentState, BatchTensors, Lap, Losses, OffPolicyAlgorithm, Schedule, TrainFreq, UpdateTimes,
};
use crate::error::Result;
use crate::halves;
use crate::lr_schedule::{LrSchedule, ScheduledRate};
use crate::mlp::NetArch;
use crate::noise::{explore, fill_uniform};
use crate::replay::Batch;
use crate::rng::{rng_from_seed, AgentRng};

/// DDPG hyperparameters. [`Default`] gives SB3 2.2.1's defaults; [`DdpgConfig::thesis`] the
/// published runs' settings (THESIS_CODE §2.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DdpgConfig {
    /// Adam learning rate of actor and critic. SB3: 1e-3; thesis 1e-3.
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
    /// Minibatch size. SB3 2.2.1: 100; thesis 256.
    pub batch_size: usize,
    /// Soft target update coefficient τ. SB3: 0.005.
    pub tau: f64,
    /// Discount γ. SB3: 0.99; thesis 0.95.
    pub gamma: f64,
    /// Training frequency. SB3 2.2.1: once per episode.
    pub train_freq: TrainFreq,
    /// Updates per training round, −1 for as many as steps collected. SB3 2.2.1: −1.
    pub gradient_steps: i64,
    /// Number of critics. SB3: 1; the published DDPG+HER runs: 2.
    pub n_critics: usize,
    /// Hidden layers of actor and critic. SB3: `[400, 300]` ReLU; thesis `[256, 256, 256]`.
    pub net_arch: NetArch,
    /// σ of the Gaussian exploration noise; `None` for none. SB3: none; thesis 0.1.
    pub action_noise: Option<f64>,
    /// Probability of a uniform random exploring action. SB3: 0; Table B.1: 0.3.
    pub random_action_prob: f64,
    /// Weight λ of the actor's action penalty `λ·mean(μ(s)²)`. SB3: 0; Table B.1: 1.0.
    pub action_l2: f64,
    /// Observations clipped to ±this before the networks; `None`: not clipped (SB3, thesis).
    pub obs_clip: Option<f64>,
}

impl Default for DdpgConfig {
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
            n_critics: 1,
            net_arch: NetArch::relu(&[400, 300]),
            action_noise: None,
            random_action_prob: 0.0,
            action_l2: 0.0,
            obs_clip: None,
        }
    }
}

impl DdpgConfig {
    /// The published DDPG runs (THESIS_CODE §2.1): γ = 0.95, batch 256, `[256, 256, 256]`,
    /// action noise σ = 0.1, one critic (set `n_critics = 2` for the DDPG+HER runs).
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

/// A DDPG agent.
pub struct Ddpg {
    config: DdpgConfig,
    obs_dim: usize,
    act_dim: usize,
    nets: DeterministicNets,
    rng: AgentRng,
    n_updates: u64,
    /// The learning rate of every optimizer, with its schedule.
    lr: ScheduledRate,
    times: UpdateTimes,
}

impl Ddpg {
    /// A fresh agent for flat observations of `obs_dim` and actions of `act_dim` on `device`,
    /// everything random drawn from `seed`.
    pub fn new(
        config: DdpgConfig,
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
    pub fn config(&self) -> &DdpgConfig {
        &self.config
    }
}

impl Agent for Ddpg {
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

impl OffPolicyAlgorithm for Ddpg {
    fn name(&self) -> &'static str {
        "DDPG"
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

        // Eq. 4.24: y = r + γ (1 − d) Q'(s', μ'(s'))  (min over the target critics if several).
        // (μ'(s') on the batch's two halves side by side: halves.rs.)
        let actor_target = &nets.actor_target;
        let next_actions = halves::map_rows(b.next_obs.clone(), |s| actor_target.forward(s));
        let next_q = nets.critic_target.min_q(b.next_obs, next_actions);
        let y = (b.rewards + b.not_terminated * next_q.mul_scalar(c.gamma)).autodiff();
        self.times.targets_s += clock.lap();

        // Critic loss Σ_i mean (Q_i(s, a) − y)².
        let (obs, actions) = (b.obs.autodiff(), b.actions.autodiff());
        let critic_value = nets.critic.fit(
            &mut nets.critic_optims,
            (obs.clone(), actions),
            y,
            1.0,
            lr,
            |loss| finite_loss(loss, "DDPG", "critic", step),
        )?;
        self.times.critic_s += clock.lap();

        // Deterministic policy gradient: actor loss −mean Q_1(s, μ(s)) (+ λ·mean μ(s)²).
        // (As two half-batch terms side by side: DeterministicNets::actor_loss_gradient.)
        let (value, grads) = nets.actor_loss_gradient(obs, c.action_l2);
        let actor_value = finite_value(value, "DDPG", "actor", step)?;
        step_in_place(&mut nets.actor_optim, lr, &mut nets.actor, grads);
        self.times.actor_s += clock.lap();

        // Soft target updates θ' ← τθ + (1 − τ)θ'.
        nets.soft_update_targets(c.tau);
        self.times.polyak_s += clock.lap();

        self.n_updates = step;
        Ok(Losses {
            critic: critic_value,
            actor: Some(actor_value),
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
    use crate::numpy_reference::{check_final, check_updates, load};

    /// Four updates from the same networks and batches as the float64 numpy reference
    /// (`tests/data/deterministic_reference.py`, DDPG = TD3 with one critic, the actor every
    /// update, no target smoothing): every loss and parameter agrees.
    #[test]
    fn updates_match_the_numpy_reference() {
        let case = load("ddpg");
        assert_eq!(case.policy_delay, 1);
        let config = DdpgConfig {
            learning_rate: case.learning_rate,
            adam_epsilon: case.adam_epsilon,
            gamma: case.gamma,
            tau: case.tau,
            n_critics: case.n_critics,
            net_arch: NetArch::relu(&case.hidden),
            ..DdpgConfig::default()
        };
        let device = Device::flex();
        let mut agent = Ddpg::new(config, case.obs_dim, case.act_dim, 0, &device).expect("valid");
        let autodiff = device.clone().autodiff();
        agent
            .nets
            .set_networks(case.actor(&autodiff), case.critic(&autodiff));
        check_updates(&mut agent, &case);
        check_final(&agent.nets, &case);
    }
}
