//! Soft (Polyak) target updates: `θ' ← τ·θ + (1 − τ)·θ'`.

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::Tensor;

/// Collects every float parameter of a module, in traversal order, without autodiff.
struct Collect(Vec<Tensor<1>>);

impl ModuleVisitor for Collect {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let value = param.val().inner();
        let n = value.shape().num_elements();
        self.0.push(value.reshape([n]));
    }
}

/// Replaces every float parameter by the τ-blend with the next collected source parameter.
struct Blend {
    source: std::vec::IntoIter<Tensor<1>>,
    tau: f32,
}

impl ModuleMapper for Blend {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let source = self
            .source
            .next()
            .expect("online and target networks have the same parameters");
        let tau = self.tau;
        param.map(|target| {
            if tau == 0.0 {
                return target;
            }
            let device = target.device();
            let source = source.reshape(target.shape()).to_device(&device);
            if tau == 1.0 {
                return source;
            }
            // One pass over the values, in place when `target` is the buffer's only owner
            // (the callers move it in): the arithmetic of
            // `target.mul_scalar(1 − τ) + source.mul_scalar(τ)`, without its three temporaries.
            let mut blended = crate::nets::adam::values(target);
            let source = crate::nets::adam::values(source);
            let keep = 1.0 - tau;
            let s = source.as_slice::<f32>().expect("values() holds f32");
            let t = blended.as_mut_slice::<f32>().expect("values() holds f32");
            for (t, &s) in t.iter_mut().zip(s) {
                *t = *t * keep + s * tau;
            }
            Tensor::from_data(blended, &device)
        })
    }
}

/// Returns `target` with every parameter moved towards `online`'s:
/// `θ' ← τ·θ + (1 − τ)·θ'` (SB3 `polyak_update`; the thesis's "Polyak coefficient 0.95" is
/// `1 − τ`). `τ = 1` copies, `τ = 0` keeps. Parameters are matched in traversal order, so the two
/// modules must have the same structure; `target` keeps its own device (usually the one without
/// autodiff). Pass `target` by move, not a clone, so that its buffers are blended where they
/// lie.
///
/// # Panics
/// If the two modules have different numbers of parameters.
pub fn polyak_update<M: Module>(online: &M, target: M, tau: f64) -> M {
    let mut collect = Collect(Vec::new());
    online.visit(&mut collect);
    let mut blend = Blend {
        source: collect.0.into_iter(),
        tau: tau as f32,
    };
    let target = target.map(&mut blend);
    assert!(
        blend.source.next().is_none(),
        "online and target networks have the same parameters"
    );
    target
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::mlp::{Mlp, NetArch};
    use crate::nets::tensors::to_vec;
    use crate::rng::rng_from_seed;
    use burn::tensor::Device;

    fn params(m: &Mlp) -> Vec<f32> {
        m.layers
            .iter()
            .flat_map(|l| {
                let mut v = to_vec(l.weight.val());
                v.extend(to_vec(l.bias.as_ref().expect("bias").val()));
                v
            })
            .collect()
    }

    fn pair() -> (Mlp, Mlp) {
        let device = Device::flex().autodiff();
        let arch = NetArch::relu(&[5, 4]);
        let online = Mlp::new(3, &arch, Some(2), &device, &mut rng_from_seed(1));
        let target = Mlp::new(3, &arch, Some(2), &device, &mut rng_from_seed(2)).valid();
        (online, target)
    }

    #[test]
    fn tau_one_copies_the_online_network() {
        let (online, target) = pair();
        let updated = polyak_update(&online, target, 1.0);
        assert_eq!(params(&updated), params(&online));
    }

    #[test]
    fn tau_zero_keeps_the_target() {
        let (online, target) = pair();
        let before = params(&target);
        let updated = polyak_update(&online, target, 0.0);
        assert_eq!(params(&updated), before);
    }

    #[test]
    fn tau_blends_every_parameter() {
        let (online, target) = pair();
        let (o, t) = (params(&online), params(&target));
        assert_ne!(o, t);
        let updated = params(&polyak_update(&online, target, 0.25));
        for ((u, o), t) in updated.iter().zip(&o).zip(&t) {
            let expected = 0.25 * f64::from(*o) + 0.75 * f64::from(*t);
            assert!((f64::from(*u) - expected).abs() < 1e-6, "{u} vs {expected}");
        }
    }

    /// The one-pass blend is the tensor formula `θ'·(1 − τ) + θ·τ`, bit for bit.
    #[test]
    fn blend_equals_the_tensor_formula_bit_for_bit() {
        let (online, target) = pair();
        let tau = 0.005f32;
        let expected: Vec<u32> = online
            .layers
            .iter()
            .zip(&target.layers)
            .flat_map(|(o, t)| {
                let w =
                    t.weight.val().mul_scalar(1.0 - tau) + o.weight.val().inner().mul_scalar(tau);
                let b = t.bias.as_ref().unwrap().val().mul_scalar(1.0 - tau)
                    + o.bias.as_ref().unwrap().val().inner().mul_scalar(tau);
                let mut v = to_vec(w);
                v.extend(to_vec(b));
                v
            })
            .map(f32::to_bits)
            .collect();
        let updated = polyak_update(&online, target, f64::from(tau));
        let got: Vec<u32> = params(&updated).into_iter().map(f32::to_bits).collect();
        assert_eq!(got, expected);
    }

    #[test]
    fn target_stays_off_autodiff() {
        let (online, target) = pair();
        let updated = polyak_update(&online, target, 0.5);
        assert!(!updated.layers[0].weight.val().is_autodiff());
    }
}
