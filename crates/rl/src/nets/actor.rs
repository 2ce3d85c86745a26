//! The deterministic actor of DDPG and TD3: `μ(s) = tanh(MLP(s))`, an action in [−1, 1]ᵐ.

use burn::module::Module;
use burn::tensor::activation;
use burn::tensor::{Device, Tensor};

use crate::nets::mlp::{Mlp, NetArch};
use crate::rng::AgentRng;

/// Deterministic policy network (SB3 `td3.policies.Actor`): MLP then tanh.
/// `Actor::default()` has no layers, a placeholder.
#[derive(Module, Debug, Default)]
pub struct Actor {
    /// `obs → hidden… → act_dim`, linear output.
    pub net: Mlp,
}

impl Actor {
    /// A freshly initialised actor for flat observations of `obs_dim` and actions of `act_dim`.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        arch: &NetArch,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        Self {
            net: Mlp::new(obs_dim, arch, Some(act_dim), device, rng),
        }
    }

    /// `μ(s)` for a batch `B × obs_dim`: `B × act_dim`, every value in [−1, 1].
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        activation::tanh(self.net.forward(obs))
    }
}
