//! The multilayer perceptron every network here is built from (SB3's `create_mlp`).

use burn::module::{Module, Param};
use burn::nn::Linear;
use burn::tensor::activation;
use burn::tensor::{Device, Tensor, TensorData};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::rng::AgentRng;

/// The nonlinearity between layers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// `max(0, x)`: SB3's default for off-policy algorithms and Table B.1's choice.
    #[default]
    Relu,
    /// `tanh(x)`.
    Tanh,
}

impl Activation {
    /// Applies the nonlinearity.
    pub fn apply<const D: usize>(self, x: Tensor<D>) -> Tensor<D> {
        match self {
            Activation::Relu => activation::relu(x),
            Activation::Tanh => activation::tanh(x),
        }
    }
}

/// Hidden layer sizes and activation of a network.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetArch {
    /// Width of each hidden layer, input side first. Thesis runs (THESIS_CODE §2.1) and
    /// Table B.1: `[256, 256, 256]`. SB3 2.2.1 defaults: `[400, 300]` for TD3 and DDPG,
    /// `[256, 256]` for SAC (the algorithm configs set these).
    pub hidden: Vec<usize>,
    /// Nonlinearity after each hidden layer (default ReLU).
    pub activation: Activation,
}

impl Default for NetArch {
    /// `[256, 256, 256]`, ReLU: the published runs' architecture.
    fn default() -> Self {
        Self {
            hidden: vec![256, 256, 256],
            activation: Activation::Relu,
        }
    }
}

impl Default for Mlp {
    fn default() -> Self {
        Self {
            layers: Vec::new(),
            activation: Activation::Relu,
            linear_output: true,
        }
    }
}

impl NetArch {
    /// The given hidden sizes with ReLU.
    pub fn relu(hidden: &[usize]) -> Self {
        Self {
            hidden: hidden.to_vec(),
            activation: Activation::Relu,
        }
    }
}

/// A fully connected network: `Linear → act → … → Linear`, with or without an output layer.
/// `Mlp::default()` has no layers (the identity), a placeholder.
///
/// Without an output layer (`output: None`) the activation follows the last hidden layer too:
/// the shared latent of SAC's actor (SB3 `create_mlp(…, output_dim = -1)`).
#[derive(Module, Debug)]
pub struct Mlp {
    /// The affine layers, input side first.
    pub layers: Vec<Linear>,
    /// The nonlinearity.
    #[module(skip)]
    pub activation: Activation,
    /// Whether the last layer is a linear output layer (no activation after it).
    #[module(skip)]
    pub linear_output: bool,
}

/// One affine layer with PyTorch's default initialisation (`nn.Linear.reset_parameters`):
/// weight and bias uniform in `±1/√fan_in`, drawn from `rng`.
pub fn init_linear(d_input: usize, d_output: usize, device: &Device, rng: &mut AgentRng) -> Linear {
    let bound = 1.0 / (d_input as f32).sqrt();
    let weight: Vec<f32> = (0..d_input * d_output)
        .map(|_| rng.random_range(-bound..=bound))
        .collect();
    let bias: Vec<f32> = (0..d_output)
        .map(|_| rng.random_range(-bound..=bound))
        .collect();
    linear_from_values(&weight, &bias, d_input, d_output, device)
}

/// An affine layer `y = x·W + b` with the given values: `weight` is `d_input × d_output`
/// row-major (Burn's layout, the transpose of PyTorch's `weight`), `bias` has `d_output` values.
///
/// # Panics
/// If the lengths do not match the sizes.
pub fn linear_from_values(
    weight: &[f32],
    bias: &[f32],
    d_input: usize,
    d_output: usize,
    device: &Device,
) -> Linear {
    assert_eq!(
        weight.len(),
        d_input * d_output,
        "weight has the wrong length"
    );
    assert_eq!(bias.len(), d_output, "bias has the wrong length");
    Linear {
        weight: Param::from_data(
            TensorData::new(weight.to_vec(), [d_input, d_output]),
            device,
        ),
        bias: Some(Param::from_data(
            TensorData::new(bias.to_vec(), [d_output]),
            device,
        )),
    }
}

impl Mlp {
    /// A network `input → hidden… → output` (or `input → hidden…` when `output` is `None`),
    /// initialised from `rng` as PyTorch would.
    pub fn new(
        input: usize,
        arch: &NetArch,
        output: Option<usize>,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let mut sizes = Vec::with_capacity(arch.hidden.len() + 2);
        sizes.push(input);
        sizes.extend_from_slice(&arch.hidden);
        if let Some(out) = output {
            sizes.push(out);
        }
        let layers = sizes
            .windows(2)
            .map(|w| init_linear(w[0], w[1], device, rng))
            .collect();
        Self {
            layers,
            activation: arch.activation,
            linear_output: output.is_some(),
        }
    }

    /// A network made of the given layers.
    pub fn from_layers(layers: Vec<Linear>, activation: Activation, linear_output: bool) -> Self {
        Self {
            layers,
            activation,
            linear_output,
        }
    }

    /// Width of the output (of the last layer).
    pub fn output_dim(&self) -> usize {
        self.layers
            .last()
            .map(|l| l.weight.val().dims()[1])
            .unwrap_or(0)
    }

    /// Forward pass on a batch `B × input`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let n = self.layers.len();
        let mut h = x;
        for (i, layer) in self.layers.iter().enumerate() {
            h = layer.forward(h);
            if i + 1 < n || !self.linear_output {
                h = self.activation.apply(h);
            }
        }
        h
    }
}
