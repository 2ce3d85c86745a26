//! An [`Mlp`]'s parameters read where Burn keeps them: each layer's weight and bias as `f32`
//! slices, no copy (the view holds a second reference to Burn's buffers; drop it before an
//! optimizer step, which updates a buffer in place only when it is the buffer's one owner).

use burn::nn::Linear;
use burn::tensor::Tensor;
use burn_flex::{Flex, FlexTensor};

use crate::nets::mlp::{Activation, Mlp};

/// A tensor's buffer on Burn's CPU backend, contiguous (copied only if it was not).
fn flex<const D: usize>(tensor: Tensor<D>) -> FlexTensor {
    let flex = tensor
        .inner()
        .try_into_primitive::<Flex>()
        .unwrap_or_else(|e| panic!("the networks live on Burn's CPU backend (Flex): {e:?}"));
    if flex.is_contiguous() && flex.layout().start_offset() == 0 {
        flex
    } else {
        flex.to_contiguous()
    }
}

/// One affine layer `y = x·W + b` (`W`: `d_in × d_out` row-major, Burn's layout).
pub(crate) struct DenseView {
    weight: FlexTensor,
    bias: Option<FlexTensor>,
    /// Input width.
    pub d_in: usize,
    /// Output width.
    pub d_out: usize,
}

impl DenseView {
    /// A view of `layer`'s current parameters.
    pub fn of(layer: &Linear) -> Self {
        let weight = flex(layer.weight.val());
        let [d_in, d_out] = layer.weight.val().dims();
        Self {
            weight,
            bias: layer.bias.as_ref().map(|b| flex(b.val())),
            d_in,
            d_out,
        }
    }

    /// `W`, `d_in × d_out` row-major.
    pub fn weight(&self) -> &[f32] {
        &self.weight.storage::<f32>()[..self.d_in * self.d_out]
    }

    /// `b` (`d_out` values), if the layer has one.
    pub fn bias(&self) -> Option<&[f32]> {
        self.bias
            .as_ref()
            .map(|b| &b.storage::<f32>()[..self.d_out])
    }
}

/// Every layer of an [`Mlp`], input side first, with its activation.
pub(crate) struct MlpView {
    pub layers: Vec<DenseView>,
    pub activation: Activation,
    /// Whether the last layer is linear (no activation after it).
    pub linear_output: bool,
}

impl MlpView {
    /// A view of `mlp`'s current parameters.
    pub fn of(mlp: &Mlp) -> Self {
        Self {
            layers: mlp.layers.iter().map(DenseView::of).collect(),
            activation: mlp.activation,
            linear_output: mlp.linear_output,
        }
    }

    /// Whether layer `i`'s output goes through the activation.
    pub fn activated(&self, i: usize) -> bool {
        i + 1 < self.layers.len() || !self.linear_output
    }

    /// Input width (0 for no layers).
    pub fn d_in(&self) -> usize {
        self.layers.first().map_or(0, |l| l.d_in)
    }

    /// Output width (0 for no layers).
    pub fn d_out(&self) -> usize {
        self.layers.last().map_or(0, |l| l.d_out)
    }
}
