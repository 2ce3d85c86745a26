//! The action-value networks: `n` independent `Q_i(s, a)` heads held in one module and trained
//! by one optimizer (Adam is per parameter, so this is the same as one optimizer per head).

use burn::module::Module;
use burn::tensor::{Device, Tensor};

use crate::mlp::{Mlp, NetArch};
use crate::rng::AgentRng;

/// `n` critics `Q_i(s, a) = MLP_i([s, a])` (SB3 `ContinuousCritic`, `n_critics` heads).
#[derive(Module, Debug)]
pub struct Critic {
    /// One network `[obs, act] → hidden… → 1` per critic.
    pub q_nets: Vec<Mlp>,
}

impl Critic {
    /// `n_critics` freshly initialised critics.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        n_critics: usize,
        arch: &NetArch,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let q_nets = (0..n_critics)
            .map(|_| Mlp::new(obs_dim + act_dim, arch, Some(1), device, rng))
            .collect();
        Self { q_nets }
    }

    /// Number of critics.
    pub fn len(&self) -> usize {
        self.q_nets.len()
    }

    /// Whether there are no critics (never, for a critic built by [`Critic::new`] with
    /// `n_critics ≥ 1`).
    pub fn is_empty(&self) -> bool {
        self.q_nets.is_empty()
    }

    /// Every `Q_i(s, a)` for a batch: one `B × 1` tensor per critic.
    pub fn forward(&self, obs: Tensor<2>, actions: Tensor<2>) -> Vec<Tensor<2>> {
        let input = Tensor::cat(vec![obs, actions], 1);
        self.q_nets
            .iter()
            .map(|q| q.forward(input.clone()))
            .collect()
    }

    /// `Q_1(s, a)` alone (`B × 1`): what the deterministic actors maximise.
    pub fn q1(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.q_nets[0].forward(Tensor::cat(vec![obs, actions], 1))
    }

    /// `min_i Q_i(s, a)` (`B × 1`): the clipped double-Q estimate.
    pub fn min_q(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.forward(obs, actions)
            .into_iter()
            .reduce(|a, b| a.min_pair(b))
            .expect("at least one critic")
    }
}
