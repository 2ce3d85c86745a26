//! Test support: the float64 numpy reference updates of TD3 and DDPG
//! (`tests/data/deterministic_reference.py`, hand-written backpropagation and PyTorch's Adam),
//! read into networks, batches and expected values.

use burn::tensor::Device;
use serde::Deserialize;

use crate::algorithms::td3::Td3;
use crate::algorithms::OffPolicyAlgorithm;
use crate::buffers::replay::Batch;
use crate::nets::actor::Actor;
use crate::nets::critic::Critic;
use crate::nets::mlp::{linear_from_values, Activation, Mlp};
use crate::nets::tensors::to_vec;

/// One affine layer, `w` row-major `in × out` (Burn's layout).
#[derive(Deserialize)]
pub struct Layer {
    pub w: Vec<f64>,
    pub b: Vec<f64>,
    #[serde(rename = "in")]
    pub d_in: usize,
    pub out: usize,
}

#[derive(Deserialize)]
pub struct RefBatch {
    pub obs: Vec<f64>,
    pub next_obs: Vec<f64>,
    pub actions: Vec<f64>,
    pub rewards: Vec<f64>,
    pub terminated: Vec<f64>,
}

#[derive(Deserialize)]
pub struct RefStep {
    pub critic_loss: f64,
    pub actor_loss: Option<f64>,
}

#[derive(Deserialize)]
pub struct Final {
    pub actor: Vec<Layer>,
    pub actor_target: Vec<Layer>,
    pub critics: Vec<Vec<Layer>>,
    pub critic_targets: Vec<Vec<Layer>>,
}

/// One reference run: settings, initial networks, the batches of each update, the losses of
/// each update and the networks after the last.
#[derive(Deserialize)]
pub struct Case {
    pub gamma: f64,
    pub tau: f64,
    pub learning_rate: f64,
    pub adam_epsilon: f64,
    pub n_critics: usize,
    pub policy_delay: u64,
    pub hidden: Vec<usize>,
    pub obs_dim: usize,
    pub act_dim: usize,
    pub actor: Vec<Layer>,
    pub critics: Vec<Vec<Layer>>,
    pub batches: Vec<RefBatch>,
    pub steps: Vec<RefStep>,
    #[serde(rename = "final")]
    pub after: Final,
}

/// The case `name` (`"td3"` or `"ddpg"`) of the committed reference file.
pub fn load(name: &str) -> Case {
    let text = include_str!("../tests/data/deterministic_reference.json");
    let mut all: std::collections::HashMap<String, Case> =
        serde_json::from_str(text).expect("the reference file parses");
    all.remove(name).expect("the case is in the file")
}

fn f32s(values: &[f64]) -> Vec<f32> {
    values.iter().map(|&v| v as f32).collect()
}

fn mlp(layers: &[Layer], device: &Device) -> Mlp {
    let layers = layers
        .iter()
        .map(|l| linear_from_values(&f32s(&l.w), &f32s(&l.b), l.d_in, l.out, device))
        .collect();
    Mlp::from_layers(layers, Activation::Relu, true)
}

impl Case {
    /// The initial actor (tanh after its linear output layer, as [`Actor`] applies it).
    pub fn actor(&self, device: &Device) -> Actor {
        Actor {
            net: mlp(&self.actor, device),
        }
    }

    /// The initial critics.
    pub fn critic(&self, device: &Device) -> Critic {
        Critic {
            q_nets: self.critics.iter().map(|c| mlp(c, device)).collect(),
        }
    }

    /// Update `i`'s batch.
    pub fn batch(&self, i: usize) -> Batch {
        let b = &self.batches[i];
        let mut batch = Batch::new(b.rewards.len(), self.obs_dim, self.act_dim);
        batch.obs.copy_from_slice(&f32s(&b.obs));
        batch.next_obs.copy_from_slice(&f32s(&b.next_obs));
        batch.actions.copy_from_slice(&f32s(&b.actions));
        batch.rewards.copy_from_slice(&f32s(&b.rewards));
        batch.terminated.copy_from_slice(&f32s(&b.terminated));
        batch
    }
}

/// Asserts that `net`'s parameters (each layer's weight, then bias) equal `want` to within
/// `tol` (absolute).
pub fn assert_net(net: &Mlp, want: &[Layer], tol: f64, what: &str) {
    assert_eq!(net.layers.len(), want.len(), "{what}: layer count");
    for (k, (layer, w)) in net.layers.iter().zip(want).enumerate() {
        let weight = to_vec(layer.weight.val().inner());
        let bias = to_vec(
            layer
                .bias
                .as_ref()
                .expect("the layers have biases")
                .val()
                .inner(),
        );
        for (name, got, want) in [("weight", &weight, &w.w), ("bias", &bias, &w.b)] {
            assert_eq!(got.len(), want.len(), "{what} layer {k} {name}: size");
            for (i, (g, r)) in got.iter().zip(want.iter()).enumerate() {
                assert!(
                    (f64::from(*g) - r).abs() <= tol,
                    "{what} layer {k} {name}[{i}]: {g} vs reference {r}"
                );
            }
        }
    }
}

/// Asserts `got` (f32) equals the reference `want` to within `tol` relative (and absolute
/// near zero).
pub fn assert_value(got: f32, want: f64, tol: f64, what: &str) {
    let err = (f64::from(got) - want).abs();
    assert!(
        err <= tol * want.abs().max(1.0),
        "{what}: {got} vs reference {want}"
    );
}

/// Runs the case's updates on `agent` (built with the case's settings and networks) and checks
/// each update's critic loss, and its actor loss where the reference updated the actor.
pub fn check_updates(agent: &mut dyn OffPolicyAlgorithm, case: &Case) {
    for (i, step) in case.steps.iter().enumerate() {
        let losses = agent.update(&case.batch(i)).expect("finite");
        assert_value(
            losses.critic,
            step.critic_loss,
            1e-5,
            &format!("critic loss {i}"),
        );
        match (losses.actor, step.actor_loss) {
            (Some(got), Some(want)) => assert_value(got, want, 1e-5, &format!("actor loss {i}")),
            (None, None) => {}
            other => panic!("update {i}: actor update (ours, reference) {other:?}"),
        }
    }
}

/// Checks every parameter of actor, critics and their targets against the reference's after
/// its last update.
pub fn check_final(agent: &Td3, case: &Case) {
    let nets = agent.nets();
    let want = &case.after;
    assert_net(&nets.actor.net, &want.actor, 1e-5, "actor");
    assert_net(
        &nets.target_actor().net,
        &want.actor_target,
        1e-5,
        "actor target",
    );
    assert_eq!(nets.critic.len(), case.n_critics, "critic count");
    for i in 0..case.n_critics {
        assert_net(&nets.critic.q_nets[i], &want.critics[i], 1e-5, "critic");
        assert_net(
            &nets.critic_target.q_nets[i],
            &want.critic_targets[i],
            1e-5,
            "critic target",
        );
    }
}
