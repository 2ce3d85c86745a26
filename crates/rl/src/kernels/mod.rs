//! The networks' passes written out by hand: forward, backward and the parameters' gradients of
//! an [`crate::nets::mlp::Mlp`], on its own parameters (read where Burn keeps them, no copy),
//! with one matrix product per layer and direction (`gemm`, the kernel Burn's CPU backend calls)
//! into buffers that are reused from update to update, and the bias, the activation and its
//! derivative each folded into one pass.
//!
//! Why: at the thesis's sizes the matrix products are about three quarters of Burn's update and
//! the rest — outputs allocated and zeroed for every operation, bias, activation and mask as
//! separate passes, the autodiff graph's bookkeeping — the other quarter (`results/bench/train.md`).
//! What Burn still does: it holds the parameters and the optimizer states, steps Adam on the
//! gradients computed here ([`crate::nets::adam::FusedAdam`]) and writes every record, so
//! checkpoints and policies are Burn's files as before.
//!
//! Every pass is tested against Burn's own graph of the same network (forward values, the
//! parameters' and the input's gradients) to f32 rounding.

pub(crate) mod backward;
pub(crate) mod forward;
pub(crate) mod grads;
pub(crate) mod matmul;
pub(crate) mod scratch;
pub(crate) mod view;

/// Asserts `got` equals `want` to `tol` times the largest `|want|` (at least 1e-3): f32
/// rounding of sums taken in another order.
#[cfg(test)]
pub(crate) fn assert_close(got: &[f32], want: &[f32], tol: f32, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{i}]: fused {g}, Burn {w}"
        );
    }
}

/// `n` values drawn from `seed`: uniform in [−1, 1], or standard normal when `normal`; test
/// inputs that are the same on every run.
#[cfg(test)]
pub(crate) fn seeded_values(n: usize, seed: u64, normal: bool) -> Vec<f32> {
    let mut rng = crate::rng::rng_from_seed(seed);
    let mut v = vec![0.0f32; n];
    if normal {
        crate::algorithms::noise::fill_normal(&mut rng, 1.0, &mut v);
    } else {
        crate::algorithms::noise::fill_uniform(&mut rng, &mut v);
    }
    v
}

#[cfg(test)]
mod tests {
    use burn::tensor::Device;

    use super::assert_close as close;
    use super::backward::{backward, Wanted};
    use super::forward::{forward, Tape};
    use super::view::MlpView;
    use crate::nets::mlp::{Activation, Mlp, NetArch};
    use crate::nets::tensors::{matrix, to_vec};
    use crate::rng::rng_from_seed;

    /// Forward values, the parameters' gradients and the input's gradient of the fused passes
    /// equal Burn's autodiff graph of the same network on the loss `Σ c ⊙ net(x)`, for ReLU and
    /// tanh, with and without a linear output layer, an odd batch; forward to the bit for ReLU.
    #[test]
    fn passes_equal_burns_graph() {
        let device = Device::flex().autodiff();
        for (activation, output, seed) in [
            (Activation::Relu, Some(3), 1),
            (Activation::Tanh, Some(2), 2),
            (Activation::Relu, None, 3),
        ] {
            let arch = NetArch {
                hidden: vec![40, 33],
                activation,
            };
            let net = Mlp::new(7, &arch, output, &device, &mut rng_from_seed(seed));
            let rows = 29;
            let x = super::seeded_values(rows * 7, 100 + seed, false);
            let x_t = matrix(&x, rows, 7, &device.clone().without_autodiff());
            let d_out = net.output_dim();
            let c = super::seeded_values(rows * d_out, 200 + seed, false);

            let x_ad = x_t.autodiff().require_grad();
            let out = net.forward(x_ad.clone());
            let want_out = to_vec(out.clone().inner());
            let loss = (out * matrix(&c, rows, d_out, &device)).sum();
            let mut g = loss.backward();
            let want_dx = to_vec(x_ad.grad(&g).expect("input gradient"));

            let view = MlpView::of(&net);
            let mut tape = Tape::default();
            let got = forward(&view, &x, rows, &mut tape).to_vec();
            if activation == Activation::Relu {
                assert_eq!(got, want_out, "ReLU forward is Burn's, bit for bit");
            } else {
                close(&got, &want_out, 1e-6, "forward");
            }
            tape.output_grad(d_out).copy_from_slice(&c);
            let mut dx = Vec::new();
            let grads = backward(
                &view,
                &x,
                &mut tape,
                Wanted {
                    params: true,
                    input: true,
                },
                &mut dx,
            )
            .expect("parameter gradients");
            close(&dx, &want_dx, 1e-5, "input gradient");
            for (l, ((dw, db), layer)) in grads.layers.iter().zip(&net.layers).enumerate() {
                let want_w = to_vec(layer.weight.grad_remove(&mut g).expect("weight gradient"));
                close(dw, &want_w, 1e-5, &format!("layer {l} weight gradient"));
                let bias = layer.bias.as_ref().expect("bias");
                let want_b = to_vec(bias.grad_remove(&mut g).expect("bias gradient"));
                close(
                    db.as_ref().expect("bias gradient"),
                    &want_b,
                    1e-5,
                    &format!("layer {l} bias gradient"),
                );
            }
            // The input gradient alone gives the same numbers.
            let view = MlpView::of(&net);
            forward(&view, &x, rows, &mut tape);
            tape.output_grad(d_out).copy_from_slice(&c);
            let mut dx2 = Vec::new();
            assert!(backward(
                &view,
                &x,
                &mut tape,
                Wanted {
                    params: false,
                    input: true
                },
                &mut dx2
            )
            .is_none());
            assert_eq!(dx, dx2);
        }
    }
}
