//! `--sample`: how a run's policy chooses its actions in `armgym eval`, `predict` and `view`.
//!
//! By default a policy gives its mean action — the precise policy a run delivers: SAC's
//! mean action has about half the sampled policy's position error on the prediction test
//! (`results/sweeps/thesis_ur3/`). `--sample` acts as SB3's `predict` does by default
//! (`deterministic=False`) and as the thesis's prediction scripts did: SAC samples its policy.
//! DDPG and TD3 are deterministic either way.

use armgym_rl::EvalActions;

/// The action flags of the commands that run a trained policy.
#[derive(clap::Args, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ActionsArg {
    /// Sample SAC's policy as SB3's `predict` does by default and the thesis's prediction
    /// tests did; without it, the policy's mean action (DDPG and TD3 act alike either way).
    #[arg(long)]
    pub sample: bool,
    /// The mean action: the default, accepted for scripts written before `--sample`.
    #[arg(long, hide = true, conflicts_with = "sample")]
    pub deterministic: bool,
}

impl ActionsArg {
    /// How the policy acts.
    pub fn how(self) -> EvalActions {
        if self.sample {
            EvalActions::Predict
        } else {
            EvalActions::Deterministic
        }
    }
}
