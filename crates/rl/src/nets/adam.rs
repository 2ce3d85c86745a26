//! Adam (Kingma & Ba 2015) as one pass over each parameter's values: the same arithmetic, in the
//! same order, as Burn's own `Adam`, so the two give bit-identical parameters, but without its
//! dozen whole-tensor operations per parameter, each a pass over memory (at the thesis's network
//! sizes Burn's step took about 0.4 ms per module, a twentieth of a TD3 update:
//! `examples/profile_parts.rs` times both).
//!
//! The per-parameter state is Burn's [`AdamState`], so optimizer records (`*_optimizer.bpk`)
//! keep the layout Burn's `Adam` writes and either optimizer reads the other's files.

use burn::module::Module;
use burn::optim::{
    AdamState, AdaptiveMomentumState, GradientsParams, LearningRate, ModuleOptimizer, Optimizer,
};
use burn::tensor::{Device, Tensor, TensorData};

/// Adam with PyTorch's defaults β = (0.9, 0.999) and the given ε, no weight decay, no AMSGrad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FusedAdam {
    /// Decay of the first moment (0.9).
    pub beta_1: f32,
    /// Decay of the second moment (0.999).
    pub beta_2: f32,
    /// ε added to `√v̂` (PyTorch: 1e-8).
    pub epsilon: f32,
}

impl FusedAdam {
    /// β = (0.9, 0.999) and `epsilon`.
    pub fn new(epsilon: f32) -> Self {
        Self {
            beta_1: 0.9,
            beta_2: 0.999,
            epsilon,
        }
    }

    /// A module optimizer stepping every parameter with this Adam.
    pub fn init(self) -> ModuleOptimizer {
        ModuleOptimizer::from(self)
    }
}

/// A tensor's values as an owned, contiguous `f32` buffer (no copy when the tensor was the
/// buffer's only owner; elements of another type are converted). Also the Polyak blend's.
pub(crate) fn values<const D: usize>(tensor: Tensor<D>) -> TensorData {
    let data = tensor.into_data();
    if data.as_slice::<f32>().is_ok() {
        data
    } else {
        data.convert::<f32>()
    }
}

fn f32s(data: &mut TensorData) -> &mut [f32] {
    data.as_mut_slice::<f32>()
        .expect("values() holds f32 elements")
}

impl Optimizer for FusedAdam {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let device = tensor.device();
        let shape = tensor.shape();
        let mut param = values(tensor);
        let grad = values(grad);
        let (time, first) = match state {
            Some(state) => (
                state.momentum.time + 1,
                Some((
                    values(state.momentum.moment_1),
                    values(state.momentum.moment_2),
                )),
            ),
            None => (1, None),
        };
        let n = shape.num_elements();
        let (mut m, mut v) = first.unwrap_or_else(|| {
            (
                TensorData::new(vec![0.0f32; n], shape.clone()),
                TensorData::new(vec![0.0f32; n], shape.clone()),
            )
        });
        let (b1, b2) = (self.beta_1, self.beta_2);
        let (c1, c2) = (1.0 - b1, 1.0 - b2);
        let bias_correction2_sqrt = (1.0 - b2.powi(time as i32)).sqrt();
        let combined = bias_correction2_sqrt / (1.0 - b1.powi(time as i32));
        let eps = self.epsilon * bias_correction2_sqrt;
        let lr = lr as f32;
        let g = grad.as_slice::<f32>().expect("values() holds f32 elements");
        let (p, m_s, v_s) = (f32s(&mut param), f32s(&mut m), f32s(&mut v));
        if time == 1 {
            // Burn's first step starts from m = (1 − β₁)·g, v = (1 − β₂)·g², not from 0·β + …:
            // written the same way so that the two agree to the last bit.
            for (((p, m), v), &g) in p.iter_mut().zip(m_s.iter_mut()).zip(v_s.iter_mut()).zip(g) {
                *m = g * c1;
                *v = (g * g) * c2;
                *p -= ((*m * combined) / (v.sqrt() + eps)) * lr;
            }
        } else {
            for (((p, m), v), &g) in p.iter_mut().zip(m_s.iter_mut()).zip(v_s.iter_mut()).zip(g) {
                *m = *m * b1 + g * c1;
                *v = *v * b2 + (g * g) * c2;
                *p -= ((*m * combined) / (v.sqrt() + eps)) * lr;
            }
        }
        let tensor = Tensor::from_data(param, &device);
        let momentum = AdaptiveMomentumState::new(
            time,
            Tensor::from_data(m, &device),
            Tensor::from_data(v, &device),
        );
        (tensor, Some(AdamState::new(momentum)))
    }

    fn to_device<const D: usize>(mut state: Self::State<D>, device: &Device) -> Self::State<D> {
        state.momentum = state.momentum.to_device(device);
        state
    }
}

/// `*module = optimizer.step(learning_rate, module, grads)` with the module moved into the step,
/// not cloned: each parameter's buffer then has one owner, which [`FusedAdam`]
/// updates where it lies instead of copying it first. `M::default()` is an empty placeholder
/// (no parameters), left behind only if the step panics.
pub(crate) fn step_in_place<M: Module + Default>(
    optimizer: &mut ModuleOptimizer,
    learning_rate: f64,
    module: &mut M,
    grads: GradientsParams,
) {
    let owned = std::mem::take(module);
    *module = optimizer.step(learning_rate, owned, grads);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::mlp::{Mlp, NetArch};
    use crate::nets::tensors::{matrix, to_vec};
    use crate::rng::rng_from_seed;
    use burn::module::Module;
    use burn::optim::{AdamConfig, GradientsParams};

    fn params(net: &Mlp) -> Vec<f32> {
        struct Collect(Vec<f32>);
        impl burn::module::ModuleVisitor for Collect {
            fn visit_float<const D: usize>(&mut self, p: &burn::module::Param<Tensor<D>>) {
                self.0.extend(to_vec(p.val().inner()));
            }
        }
        let mut c = Collect(Vec::new());
        net.visit(&mut c);
        c.0
    }

    /// Five steps of the fused Adam and of Burn's Adam on the same losses give the same
    /// parameters to the last bit (the arithmetic is the same, in the same order).
    #[test]
    fn fused_adam_equals_burns_adam_bit_for_bit() {
        let device = crate::default_device().autodiff();
        let arch = NetArch::relu(&[16, 16]);
        let mut rng = rng_from_seed(3);
        let net = Mlp::new(4, &arch, Some(2), &device, &mut rng);
        let x: Vec<f32> = (0..32)
            .map(|i| ((i * 37 % 11) as f32 - 5.0) / 3.0)
            .collect();
        let run = |mut optim: ModuleOptimizer| {
            let mut net = net.clone();
            for step in 0..5 {
                let input = matrix(&x, 8, 4, &device);
                let out = net.forward(input);
                let loss = (out - (step as f32) * 0.5).powi_scalar(2).mean();
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                net = optim.step(1e-2, net, grads);
            }
            params(&net)
        };
        let fused = run(FusedAdam::new(1e-8).init());
        let burn = run(AdamConfig::new().with_epsilon(1e-8).init());
        assert_eq!(fused.len(), burn.len());
        let start = params(&net);
        assert!(
            fused.iter().zip(&start).any(|(a, b)| a != b),
            "the steps moved nothing"
        );
        for (i, (a, b)) in fused.iter().zip(&burn).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "parameter {i}: fused {a} vs Burn {b}"
            );
        }
    }

    /// One step from zero state moves each parameter by `lr · sign(g)` up to ε (Adam's first
    /// step, the bias corrections cancel), computed here by hand.
    #[test]
    fn first_step_moves_each_parameter_by_the_learning_rate() {
        let device = crate::default_device();
        let adam = FusedAdam::new(1e-8);
        let p = Tensor::<1>::from_data(TensorData::new(vec![1.0f32, -2.0, 0.5], [3]), &device);
        let g = Tensor::<1>::from_data(TensorData::new(vec![0.3f32, -4.0, 1e-3], [3]), &device);
        let (p, state) = adam.step(0.1, p, g, None);
        let p = to_vec(p);
        for (got, want) in p.iter().zip([0.9f32, -1.9, 0.4]) {
            assert!((got - want).abs() < 1e-5, "{got} vs {want}");
        }
        let state = state.expect("Adam keeps a state");
        assert_eq!(state.momentum.time, 1);
        let m = to_vec(state.momentum.moment_1);
        assert!((m[1] - (-0.4)).abs() < 1e-6, "m = (1 − β₁)·g: {m:?}");
    }
}
