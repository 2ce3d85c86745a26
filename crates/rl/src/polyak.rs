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
            let shape = target.shape();
            let source = source.reshape(shape).to_device(&target.device());
            if tau == 1.0 {
                source
            } else if tau == 0.0 {
                target
            } else {
                target.mul_scalar(1.0 - tau) + source.mul_scalar(tau)
            }
        })
    }
}

/// Returns `target` with every parameter moved towards `online`'s:
/// `θ' ← τ·θ + (1 − τ)·θ'` (SB3 `polyak_update`; the thesis's "Polyak coefficient 0.95" is
/// `1 − τ`). `τ = 1` copies, `τ = 0` keeps. Parameters are matched in traversal order, so the two
/// modules must have the same structure; `target` keeps its own device (usually the one without
/// autodiff).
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
    use crate::mlp::{Mlp, NetArch};
    use crate::rng::rng_from_seed;
    use crate::tensors::to_vec;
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

    #[test]
    fn target_stays_off_autodiff() {
        let (online, target) = pair();
        let updated = polyak_update(&online, target, 0.5);
        assert!(!updated.layers[0].weight.val().is_autodiff());
    }
}
