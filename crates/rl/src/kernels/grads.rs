//! The gradients of an [`Mlp`]'s parameters as a backward pass computes them, and their hand-over
//! to Burn's optimizers.

use burn::nn::Linear;
use burn::optim::GradientsParams;
use burn::tensor::{Tensor, TensorData};

use crate::nets::mlp::Mlp;

/// `∂L/∂W` (`d_in × d_out` row-major) and `∂L/∂b` of every layer, input side first.
#[derive(Debug, Default)]
pub(crate) struct MlpGrads {
    pub layers: Vec<(Vec<f32>, Option<Vec<f32>>)>,
}

impl MlpGrads {
    /// `self + other`, element by element (`self`'s values first): the gradient of a loss that
    /// is the sum of the two terms these came from.
    ///
    /// # Panics
    /// If the two are of different networks.
    pub fn add(mut self, other: &MlpGrads) -> MlpGrads {
        assert_eq!(
            self.layers.len(),
            other.layers.len(),
            "gradients of two networks"
        );
        for ((w, b), (ow, ob)) in self.layers.iter_mut().zip(&other.layers) {
            w.iter_mut().zip(ow).for_each(|(x, y)| *x += y);
            if let (Some(b), Some(ob)) = (b, ob) {
                b.iter_mut().zip(ob).for_each(|(x, y)| *x += y);
            }
        }
        self
    }

    /// The gradients keyed by `mlp`'s parameter ids, as tensors (moved, not copied), for [`burn::optim::ModuleOptimizer::step`].
    pub fn into_params(self, mlp: &Mlp) -> GradientsParams {
        let mut params = GradientsParams::new();
        self.register(mlp, &mut params);
        params
    }

    /// Adds these gradients, keyed by `mlp`'s parameter ids, to `params`, on the device of
    /// `mlp`'s parameters without autodiff (where Burn's backward pass leaves gradients).
    pub fn register(self, mlp: &Mlp, params: &mut GradientsParams) {
        for ((w, b), layer) in self.layers.into_iter().zip(&mlp.layers) {
            register_dense(w, b, layer, params);
        }
    }
}

/// Adds one affine layer's gradients `∂L/∂W` (`d_in × d_out` row-major) and `∂L/∂b`, keyed by
/// `layer`'s parameter ids, to `params` (see [`MlpGrads::register`]).
pub(crate) fn register_dense(
    w: Vec<f32>,
    b: Option<Vec<f32>>,
    layer: &Linear,
    params: &mut GradientsParams,
) {
    let weight = layer.weight.val();
    let (shape, device) = (weight.dims(), weight.device().without_autodiff());
    params.register(
        layer.weight.id,
        Tensor::<2>::from_data(TensorData::new(w, shape), &device),
    );
    if let (Some(b), Some(bias)) = (b, &layer.bias) {
        let n = b.len();
        params.register(
            bias.id,
            Tensor::<1>::from_data(TensorData::new(b, [n]), &device),
        );
    }
}

/// The value and gradient of a loss given as terms (a batch's halves, in row order): the sums,
/// first term first.
///
/// # Panics
/// If `terms` is empty.
pub(crate) fn sum_terms(terms: Vec<(f32, MlpGrads)>) -> (f32, MlpGrads) {
    let mut terms = terms.into_iter();
    let (mut value, mut grads) = terms.next().expect("at least one term");
    for (v, g) in terms {
        value += v;
        grads = grads.add(&g);
    }
    (value, grads)
}
