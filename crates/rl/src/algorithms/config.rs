//! What the three algorithms' configurations share: the [`AgentConfig`] trait the experiment
//! schema reads every configuration through, and the settings every agent has
//! ([`CommonSettings`]), checked in one place.
//!
//! The configurations themselves stay flat structs, one per algorithm, each documenting its own
//! SB3 defaults: a TOML `[agent]` section lists its keys side by side, and serde's
//! `deny_unknown_fields` (unknown keys are errors) does not combine with a flattened part.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::algorithms::lr_schedule::LrSchedule;
use crate::algorithms::schedule::Schedule;
use crate::error::{Result, RlError};
use crate::nets::mlp::NetArch;

/// An algorithm's configuration as the experiment schema reads it: SB3's defaults
/// ([`Default`]), the published runs' values ([`AgentConfig::thesis`]), serde for the TOML
/// section, and a range check.
pub trait AgentConfig: Clone + Default + Serialize + DeserializeOwned {
    /// The published runs' settings (THESIS_CODE §2.1).
    fn thesis() -> Self;

    /// The settings every agent has.
    fn common(&self) -> CommonSettings;

    /// The algorithm's own ranges, beyond [`CommonSettings::validate`]'s.
    fn validate_own(&self) -> Result<()>;

    /// Checks every value's range: the shared settings, then the algorithm's own.
    fn validate(&self) -> Result<()> {
        self.common().validate()?;
        self.validate_own()
    }
}

/// The settings of every off-policy agent (DDPG, TD3, SAC).
#[derive(Clone, Debug, PartialEq)]
pub struct CommonSettings {
    /// Adam learning rate of every optimizer.
    pub learning_rate: f64,
    /// How the learning rate changes over the run.
    pub learning_rate_schedule: LrSchedule,
    /// Adam ε.
    pub adam_epsilon: f64,
    /// Replay capacity, warm-up, minibatch and training frequency.
    pub schedule: Schedule,
    /// Soft target update coefficient τ.
    pub tau: f64,
    /// Discount γ.
    pub gamma: f64,
    /// Number of critics.
    pub n_critics: usize,
    /// Hidden layers of actor and critics.
    pub net_arch: NetArch,
    /// σ of the Gaussian exploration noise; `None` for none.
    pub action_noise: Option<f64>,
    /// Probability of a uniform random exploring action.
    pub random_action_prob: f64,
    /// Observations clipped to ±this before the networks; `None`: not clipped.
    pub obs_clip: Option<f64>,
}

impl CommonSettings {
    /// Checks the shared values' ranges.
    pub fn validate(&self) -> Result<()> {
        require(self.learning_rate > 0.0, || {
            "learning_rate must be positive".into()
        })?;
        require(self.schedule.batch_size > 0, || {
            "batch_size must be at least 1".into()
        })?;
        require((0.0..=1.0).contains(&self.tau), || {
            "tau must be in [0, 1]".into()
        })?;
        require((0.0..=1.0).contains(&self.gamma), || {
            "gamma must be in [0, 1]".into()
        })?;
        let gradient_steps = self.schedule.gradient_steps;
        require(gradient_steps >= 1 || gradient_steps == -1, || {
            "gradient_steps must be at least 1, or -1".into()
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
        require(self.obs_clip.is_none_or(|c| c > 0.0), || {
            "obs_clip must be positive".into()
        })
    }
}

/// Gathers [`CommonSettings`] from a configuration struct that has all its fields by name.
macro_rules! common_settings {
    ($c:expr) => {
        $crate::algorithms::config::CommonSettings {
            learning_rate: $c.learning_rate,
            learning_rate_schedule: $c.learning_rate_schedule,
            adam_epsilon: $c.adam_epsilon,
            schedule: $crate::algorithms::schedule::Schedule {
                buffer_size: $c.buffer_size,
                learning_starts: $c.learning_starts,
                batch_size: $c.batch_size,
                train_freq: $c.train_freq,
                gradient_steps: $c.gradient_steps,
            },
            tau: $c.tau,
            gamma: $c.gamma,
            n_critics: $c.n_critics,
            net_arch: $c.net_arch.clone(),
            action_noise: $c.action_noise,
            random_action_prob: $c.random_action_prob,
            obs_clip: $c.obs_clip,
        }
    };
}
pub(crate) use common_settings;

/// Checks a configuration value, naming it.
pub(crate) fn require(ok: bool, message: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(RlError::Config(message()))
    }
}
