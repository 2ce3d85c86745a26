//! DDPG, deep deterministic policy gradient (Lillicrap et al. 2016; SPEC Eq. 4.24), as SB3 2.2.1
//! runs it: TD3 without target smoothing, with the actor and targets updated every step
//! (`class DDPG(TD3)`). Here too a DDPG agent is a [`Td3`] built from a [`DdpgConfig`]: its
//! own keys and defaults, run as `policy_delay = 1` and σ̃ = 0 (the smoothing noise, and its
//! random draw, skipped). With more than one critic (the published DDPG+HER runs had two) the
//! target takes their minimum, as SB3 does.

use serde::{Deserialize, Serialize};

use crate::algorithms::config::{common_settings, require, AgentConfig, CommonSettings};
use crate::algorithms::lr_schedule::LrSchedule;
use crate::algorithms::td3::{Td3, Td3Config, Td3Variant};
use crate::algorithms::TrainFreq;
use crate::error::Result;
use crate::nets::mlp::NetArch;

/// A DDPG agent: a [`Td3`] built from a [`DdpgConfig`] (`Ddpg::new(DdpgConfig::thesis(), …)`).
pub type Ddpg = Td3;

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
    /// Weight λ_u of the actor's pre-activation penalty `λ_u·mean(u(s)²)`, `u` before the tanh
    /// ([`crate::algorithms::td3::Td3Config::preactivation_l2`]). SB3 and the thesis: 0.
    pub preactivation_l2: f64,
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
            preactivation_l2: 0.0,
            obs_clip: None,
        }
    }
}

impl AgentConfig for DdpgConfig {
    /// The published DDPG runs (THESIS_CODE §2.1): γ = 0.95, batch 256, `[256, 256, 256]`,
    /// action noise σ = 0.1, one critic (set `n_critics = 2` for the DDPG+HER runs).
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
        require(self.action_l2 >= 0.0, || {
            "action_l2 must be non-negative".into()
        })?;
        require(
            self.preactivation_l2.is_finite() && self.preactivation_l2 >= 0.0,
            || "preactivation_l2 must be finite and non-negative".into(),
        )
    }
}

impl DdpgConfig {
    /// [`AgentConfig::thesis`].
    pub fn thesis() -> Self {
        <Self as AgentConfig>::thesis()
    }

    /// [`AgentConfig::validate`].
    pub fn validate(&self) -> Result<()> {
        <Self as AgentConfig>::validate(self)
    }
}

impl Td3Variant for DdpgConfig {
    const NAME: &'static str = "DDPG";

    /// TD3 with the actor and targets updated every step and no target smoothing.
    fn to_td3(&self) -> Td3Config {
        Td3Config {
            learning_rate: self.learning_rate,
            learning_rate_schedule: self.learning_rate_schedule,
            adam_epsilon: self.adam_epsilon,
            buffer_size: self.buffer_size,
            learning_starts: self.learning_starts,
            batch_size: self.batch_size,
            tau: self.tau,
            gamma: self.gamma,
            train_freq: self.train_freq,
            gradient_steps: self.gradient_steps,
            policy_delay: 1,
            target_policy_noise: 0.0,
            target_noise_clip: 0.0,
            n_critics: self.n_critics,
            net_arch: self.net_arch.clone(),
            action_noise: self.action_noise,
            random_action_prob: self.random_action_prob,
            action_l2: self.action_l2,
            preactivation_l2: self.preactivation_l2,
            obs_clip: self.obs_clip,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numpy_reference::{check_final, check_updates, load};
    use crate::OffPolicyAlgorithm;
    use burn::tensor::Device;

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
        agent.set_networks(case.actor(&autodiff), case.critic(&autodiff));
        assert_eq!(agent.name(), "DDPG");
        check_updates(&mut agent, &case);
        check_final(&agent, &case);
    }
}
