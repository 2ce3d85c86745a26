//! The backward pass through a recorded forward pass ([`super::forward`]): the parameters'
//! gradients, the input's, or both, one matrix product per layer and each.

use super::forward::{sized, Tape};
use super::grads::MlpGrads;
use super::matmul::{matmul, product, Operand};
use super::view::MlpView;
use crate::nets::mlp::Activation;

/// What a backward pass computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Wanted {
    /// `∂L/∂W`, `∂L/∂b` of every layer.
    pub params: bool,
    /// `∂L/∂x` of the input.
    pub input: bool,
}

impl Wanted {
    /// The parameters' gradients alone (a network being trained).
    pub const PARAMS: Wanted = Wanted {
        params: true,
        input: false,
    };
    /// The input's gradient alone (a network held constant that a loss passes through).
    pub const INPUT: Wanted = Wanted {
        params: false,
        input: true,
    };
}

impl Tape {
    /// The buffer the caller writes `∂L/∂output` into (`rows × d_out` of the last forward
    /// pass) before [`backward`].
    pub fn output_grad(&mut self, d_out: usize) -> &mut [f32] {
        sized(&mut self.deltas[0], self.rows * d_out)
    }
}

/// Backpropagates `∂L/∂output`, written into [`Tape::output_grad`], through the forward pass of
/// `net` on `x` recorded in `tape`. Returns the parameters' gradients when `wanted.params`; when
/// `wanted.input`, `∂L/∂x` (`rows × d_in`) is left in `input_grad`.
///
/// The layer's derivative: ReLU passes the gradient where its output is positive (Burn's rule:
/// zero at zero), tanh multiplies it by `1 − y²`.
pub(crate) fn backward(
    net: &MlpView,
    x: &[f32],
    tape: &mut Tape,
    wanted: Wanted,
    input_grad: &mut Vec<f32>,
) -> Option<MlpGrads> {
    let rows = tape.rows;
    let mut grads = wanted.params.then(|| MlpGrads {
        layers: Vec::with_capacity(net.layers.len()),
    });
    let Tape {
        outputs, deltas, ..
    } = tape;
    let [first, second] = deltas;
    let (mut delta, mut next) = (first, second);
    for (i, layer) in net.layers.iter().enumerate().rev() {
        let (d_in, d_out) = (layer.d_in, layer.d_out);
        let d = &mut delta[..rows * d_out];
        if net.activated(i) {
            activation_derivative(d, &outputs[i][..rows * d_out], net.activation);
        }
        let input: &[f32] = if i == 0 { x } else { &outputs[i - 1] };
        if let Some(grads) = grads.as_mut() {
            let dw = product(
                Operand::transpose_of(input, d_in, rows),
                Operand::plain(d, rows, d_out),
            );
            let db = layer.bias().map(|_| column_sums(d, d_out));
            grads.layers.push((dw, db));
        }
        if i > 0 || wanted.input {
            let target = if i > 0 {
                sized(next, rows * d_in)
            } else {
                sized(input_grad, rows * d_in)
            };
            matmul(
                target,
                Operand::plain(d, rows, d_out),
                Operand::transpose_of(layer.weight(), d_out, d_in),
                false,
            );
        }
        std::mem::swap(&mut delta, &mut next);
    }
    if let Some(grads) = grads.as_mut() {
        grads.layers.reverse();
    }
    grads
}

/// [`backward`] for the parameters' gradients alone.
pub(crate) fn param_grads(
    net: &MlpView,
    x: &[f32],
    tape: &mut Tape,
    scratch: &mut Vec<f32>,
) -> MlpGrads {
    backward(net, x, tape, Wanted::PARAMS, scratch).unwrap_or_default()
}

/// `Σ_r d[r, j]` for every column `j`, rows in order.
fn column_sums(d: &[f32], width: usize) -> Vec<f32> {
    let mut sums = vec![0.0f32; width];
    for row in d.chunks_exact(width) {
        sums.iter_mut().zip(row).for_each(|(s, v)| *s += v);
    }
    sums
}

/// `d ← d ⊙ act'(·)` given the activation's output `y`.
fn activation_derivative(d: &mut [f32], y: &[f32], activation: Activation) {
    match activation {
        // A select, not a conditional store, so that the loop compiles to vector code.
        Activation::Relu => d
            .iter_mut()
            .zip(y)
            .for_each(|(d, &y)| *d = if y > 0.0 { *d } else { 0.0 }),
        Activation::Tanh => d.iter_mut().zip(y).for_each(|(d, &y)| *d *= 1.0 - y * y),
    }
}
