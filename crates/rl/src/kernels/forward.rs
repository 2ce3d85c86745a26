//! The forward pass of an [`MlpView`] on a batch of rows, keeping every layer's output for the
//! backward pass ([`super::backward`]).

use super::matmul::{matmul, Operand};
use super::view::MlpView;
use crate::nets::mlp::Activation;

/// A forward pass's record: every layer's output (after its activation, if any), row-major,
/// in buffers that keep their capacity from one pass to the next (no allocation once warm),
/// and the gradient buffers the backward pass works in.
#[derive(Default)]
pub(crate) struct Tape {
    /// Rows of the last forward pass.
    pub rows: usize,
    /// Layer `i`'s output, `rows × d_out(i)`.
    pub outputs: Vec<Vec<f32>>,
    /// Two buffers the backward pass passes the gradient between.
    pub deltas: [Vec<f32>; 2],
}

impl Tape {
    /// The network's output of the last forward pass, `rows × d_out`.
    pub fn output(&self) -> &[f32] {
        self.outputs.last().map_or(&[], |o| o.as_slice())
    }
}

/// `buffer` holding exactly `len` values (contents unspecified), reusing its capacity.
pub(crate) fn sized(buffer: &mut Vec<f32>, len: usize) -> &mut [f32] {
    buffer.resize(len, 0.0);
    &mut buffer[..len]
}

/// Runs `net` on `x` (`rows × d_in` row-major) and records every layer's output in `tape`;
/// returns the output (`rows × d_out`). Each layer is one matrix product, then one pass that
/// adds the bias and applies the activation: `(x·W) + b` as Burn's `Linear` rounds it.
///
/// # Panics
/// If `x` does not hold `rows × d_in` values.
pub(crate) fn forward<'t>(net: &MlpView, x: &[f32], rows: usize, tape: &'t mut Tape) -> &'t [f32] {
    assert_eq!(
        x.len(),
        rows * net.d_in(),
        "forward: input has the wrong length"
    );
    tape.rows = rows;
    tape.outputs.resize_with(net.layers.len(), Vec::new);
    for (i, layer) in net.layers.iter().enumerate() {
        let (done, rest) = tape.outputs.split_at_mut(i);
        let input: &[f32] = if i == 0 { x } else { &done[i - 1] };
        let out = sized(&mut rest[0], rows * layer.d_out);
        matmul(
            out,
            Operand::plain(input, rows, layer.d_in),
            Operand::plain(layer.weight(), layer.d_in, layer.d_out),
            false,
        );
        bias_and_activation(
            out,
            layer.bias(),
            net.activated(i).then_some(net.activation),
        );
    }
    tape.output()
}

/// `out[r, j] = act(out[r, j] + b[j])` in one pass.
fn bias_and_activation(out: &mut [f32], bias: Option<&[f32]>, activation: Option<Activation>) {
    let width = bias.map_or(0, |b| b.len());
    match (bias, activation) {
        (Some(b), Some(Activation::Relu)) => {
            for row in out.chunks_exact_mut(width) {
                for (v, &b) in row.iter_mut().zip(b) {
                    *v = (*v + b).max(0.0);
                }
            }
        }
        (Some(b), Some(Activation::Tanh)) => {
            for row in out.chunks_exact_mut(width) {
                for (v, &b) in row.iter_mut().zip(b) {
                    *v = (*v + b).tanh();
                }
            }
        }
        (Some(b), None) => {
            for row in out.chunks_exact_mut(width) {
                for (v, &b) in row.iter_mut().zip(b) {
                    *v += b;
                }
            }
        }
        (None, Some(Activation::Relu)) => out.iter_mut().for_each(|v| *v = v.max(0.0)),
        (None, Some(Activation::Tanh)) => out.iter_mut().for_each(|v| *v = v.tanh()),
        (None, None) => {}
    }
}
