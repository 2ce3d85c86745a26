//! SAC's reparameterised sample `a = tanh(μ(s) + σ(s) ⊙ ξ)`, its log-probability and the actor
//! loss `J_π = mean(α log π(a|s) − min_i Q_i(s, a))` (SPEC Eq. 4.29–4.30) with its gradient,
//! by the fused passes ([`crate::kernels`]) and the chain rule written out: the numbers of
//! [`GaussianActor::sample`] and Burn's graph of the loss to f32 rounding (tested).

use burn::optim::GradientsParams;

use crate::kernels::backward::{backward, param_grads, Wanted};
use crate::kernels::forward::{forward, sized, Tape};
use crate::kernels::grads::{register_dense, MlpGrads};
use crate::kernels::matmul::{matmul, product, Operand};
use crate::kernels::scratch::{concat_columns, with_scratch};
use crate::kernels::view::{DenseView, MlpView};
use crate::nets::critic::Critic;
use crate::nets::gaussian::{GaussianActor, LOG_STD_MAX, LOG_STD_MIN, TANH_EPS};
use crate::parallel::halves;

/// `½ log(2π)`, as `gaussian.rs` writes it.
const HALF_LOG_2PI: f32 = 0.918_938_5;

/// A [`GaussianActor`]'s parameters, read where Burn keeps them.
pub(crate) struct GaussianView {
    latent: MlpView,
    mu: DenseView,
    log_std: DenseView,
}

impl GaussianView {
    /// A view of `actor`'s current parameters.
    pub fn of(actor: &GaussianActor) -> Self {
        Self {
            latent: MlpView::of(&actor.latent),
            mu: DenseView::of(&actor.mu),
            log_std: DenseView::of(&actor.log_std),
        }
    }

    fn act_dim(&self) -> usize {
        self.mu.d_out
    }
}

/// What one sampling pass over `n` rows computed, row-major `n × act_dim` each.
struct Sample {
    /// `log σ` before the clamp.
    raw_log_std: Vec<f32>,
    std: Vec<f32>,
    z: Vec<f32>,
    a: Vec<f32>,
    /// `log π(a|s)`, one per row.
    log_prob: Vec<f32>,
}

/// `h·W + b` for a linear head.
fn head(layer: &DenseView, h: &[f32], n: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; n * layer.d_out];
    matmul(
        &mut out,
        Operand::plain(h, n, layer.d_in),
        Operand::plain(layer.weight(), layer.d_in, layer.d_out),
        false,
    );
    if let Some(b) = layer.bias() {
        for row in out.chunks_exact_mut(layer.d_out) {
            row.iter_mut().zip(b).for_each(|(v, b)| *v += b);
        }
    }
    out
}

/// The sampling step on `n` rows `s` with noise `xi`, the latent's pass recorded in `tape`.
fn sample(view: &GaussianView, s: &[f32], xi: &[f32], n: usize, tape: &mut Tape) -> Sample {
    let m = view.act_dim();
    let h = forward(&view.latent, s, n, tape);
    let mean = head(&view.mu, h, n);
    let raw_log_std = head(&view.log_std, h, n);
    let mut std = vec![0.0f32; n * m];
    let mut z = vec![0.0f32; n * m];
    let mut a = vec![0.0f32; n * m];
    let mut log_prob = vec![0.0f32; n];
    for (r, log_prob) in log_prob.iter_mut().enumerate() {
        let (mut gaussian, mut correction) = (0.0f32, 0.0f32);
        for j in r * m..(r + 1) * m {
            let log_std = raw_log_std[j].clamp(LOG_STD_MIN, LOG_STD_MAX);
            std[j] = log_std.exp();
            let u = mean[j] + std[j] * xi[j];
            z[j] = (u - mean[j]) / std[j];
            a[j] = u.tanh();
            gaussian += (z[j] * z[j]) * -0.5 - log_std - HALF_LOG_2PI;
            correction += (1.0 + TANH_EPS - a[j] * a[j]).ln();
        }
        *log_prob = gaussian - correction;
    }
    Sample {
        raw_log_std,
        std,
        z,
        a,
        log_prob,
    }
}

/// `(a, log π(a|s))` for the `rows` rows of `obs` with noise `xi` (`rows × act_dim`), on the
/// batch's two halves side by side (rows are independent: the numbers of one call): the target's
/// `a' ~ π(·|s')`.
pub(crate) fn sample_rows(
    actor: &GaussianActor,
    obs: &[f32],
    xi: &[f32],
    rows: usize,
) -> (Vec<f32>, Vec<f32>) {
    let view = GaussianView::of(actor);
    let (o, m) = (view.latent.d_in(), view.act_dim());
    let parts = halves::map_halves(rows, |r| {
        let (s, noise) = (&obs[r.start * o..r.end * o], &xi[r.start * m..r.end * m]);
        with_scratch(|scratch| {
            let out = sample(&view, s, noise, r.len(), &mut scratch.actor);
            (out.a, out.log_prob)
        })
    });
    let (mut a, mut log_prob) = (Vec::new(), Vec::new());
    for (pa, pl) in parts {
        a.extend(pa);
        log_prob.extend(pl);
    }
    (a, log_prob)
}

/// The gradients of a [`GaussianActor`]'s parameters.
struct GaussianGrads {
    latent: MlpGrads,
    mu: (Vec<f32>, Option<Vec<f32>>),
    log_std: (Vec<f32>, Option<Vec<f32>>),
}

fn add_dense(a: &mut (Vec<f32>, Option<Vec<f32>>), b: &(Vec<f32>, Option<Vec<f32>>)) {
    a.0.iter_mut().zip(&b.0).for_each(|(x, y)| *x += y);
    if let (Some(x), Some(y)) = (&mut a.1, &b.1) {
        x.iter_mut().zip(y).for_each(|(x, y)| *x += y);
    }
}

/// SAC's actor loss `J_π = mean(α log π(a|s) − min_i Q_i(s, a))`, `a = tanh(μ(s) + σ(s) ⊙ ξ)`,
/// for the `rows` rows of `obs` and noise `xi`: its value, its gradient with respect to the
/// actor (the critics held constant) and `log π(a|s)` per row, detached (for the temperature).
/// Two half-batch terms side by side, each a sum over its rows divided by the whole batch size,
/// the gradients summed first half + second half ([`halves::map_halves`]); `log π` is that of a
/// whole-batch call, bit for bit. Where two heads tie, the first takes the gradient.
pub(crate) fn actor_loss_gradient(
    actor: &GaussianActor,
    critic: &Critic,
    obs: &[f32],
    xi: &[f32],
    rows: usize,
    alpha: f32,
) -> (f32, GradientsParams, Vec<f32>) {
    let view = GaussianView::of(actor);
    let heads: Vec<MlpView> = critic.q_nets.iter().map(MlpView::of).collect();
    let (o, m) = (view.latent.d_in(), view.act_dim());
    let terms = halves::map_halves(rows, |r| {
        let (s, noise) = (&obs[r.start * o..r.end * o], &xi[r.start * m..r.end * m]);
        actor_term(&view, &heads, s, noise, r.len(), rows, alpha)
    });
    drop((view, heads));
    let mut terms = terms.into_iter();
    let (mut value, mut grads, mut log_prob) = terms.next().expect("at least one term");
    for (v, g, l) in terms {
        value += v;
        grads.latent = grads.latent.add(&g.latent);
        add_dense(&mut grads.mu, &g.mu);
        add_dense(&mut grads.log_std, &g.log_std);
        log_prob.extend(l);
    }
    let mut params = GradientsParams::new();
    grads.latent.register(&actor.latent, &mut params);
    register_dense(grads.mu.0, grads.mu.1, &actor.mu, &mut params);
    register_dense(
        grads.log_std.0,
        grads.log_std.1,
        &actor.log_std,
        &mut params,
    );
    (value, params, log_prob)
}

/// One half's term of [`actor_loss_gradient`]: `Σ_rows (α log π − min_i Q_i) / batch`, its
/// gradient and the rows' `log π`.
fn actor_term(
    view: &GaussianView,
    heads: &[MlpView],
    s: &[f32],
    xi: &[f32],
    n: usize,
    batch: usize,
    alpha: f32,
) -> (f32, GaussianGrads, Vec<f32>) {
    let (o, m) = (view.latent.d_in(), view.act_dim());
    let b = batch as f32;
    with_scratch(|scratch| {
        let out = sample(view, s, xi, n, &mut scratch.actor);
        concat_columns(&mut scratch.input, s, o, &out.a, m);
        // min_i Q_i(s, a) and which head gives it (the first on a tie).
        scratch.heads.resize_with(heads.len(), Tape::default);
        let mut min_q = vec![f32::INFINITY; n];
        let mut which = vec![0usize; n];
        for (i, (q, tape)) in heads.iter().zip(scratch.heads.iter_mut()).enumerate() {
            let values = forward(q, &scratch.input, n, tape);
            for r in 0..n {
                if i == 0 || values[r] < min_q[r] {
                    min_q[r] = values[r];
                    which[r] = i;
                }
            }
        }
        let mut value = 0.0f32;
        for (log_prob, min_q) in out.log_prob.iter().zip(&min_q) {
            value += log_prob * alpha - min_q;
        }
        let value = value / b;

        // ∂J/∂a through −min_i Q_i / batch: the chosen head's input gradient.
        let width = o + m;
        let mut d_a = vec![0.0f32; n * m];
        for (i, (q, tape)) in heads.iter().zip(scratch.heads.iter_mut()).enumerate() {
            if !which.contains(&i) {
                continue;
            }
            let d = tape.output_grad(1);
            for r in 0..n {
                d[r] = if which[r] == i { -1.0 / b } else { 0.0 };
            }
            backward(
                q,
                &scratch.input,
                tape,
                Wanted::INPUT,
                &mut scratch.input_grad,
            );
            for r in 0..n {
                for j in 0..m {
                    d_a[r * m + j] += scratch.input_grad[r * width + o + j];
                }
            }
        }

        // Back through a = tanh(u), u = μ + σ ξ, σ = exp(clamp(raw)), and α log π / batch.
        let c = alpha / b;
        let mut d_mean = vec![0.0f32; n * m];
        let mut d_raw = vec![0.0f32; n * m];
        for j in 0..n * m {
            let (a, std, z) = (out.a[j], out.std[j], out.z[j]);
            let one_minus = 1.0 - a * a;
            let d_u =
                d_a[j] * one_minus + c * (-z / std + 2.0 * a * one_minus / (one_minus + TANH_EPS));
            d_mean[j] = d_u + c * z / std;
            let d_log_std = d_u * std * xi[j] + c * (z * z - 1.0);
            let raw = out.raw_log_std[j];
            d_raw[j] = if (LOG_STD_MIN..=LOG_STD_MAX).contains(&raw) {
                d_log_std
            } else {
                0.0
            };
        }
        let h = scratch.actor.output();
        let head_grads = |layer: &DenseView, d: &[f32]| {
            let w = product(
                Operand::transpose_of(h, layer.d_in, n),
                Operand::plain(d, n, layer.d_out),
            );
            let mut bias = vec![0.0f32; layer.d_out];
            for row in d.chunks_exact(layer.d_out) {
                bias.iter_mut().zip(row).for_each(|(s, v)| *s += v);
            }
            (w, layer.bias().map(|_| bias))
        };
        let mu = head_grads(&view.mu, &d_mean);
        let log_std = head_grads(&view.log_std, &d_raw);
        let d_h = sized(&mut scratch.actor.deltas[0], n * view.mu.d_in);
        matmul(
            d_h,
            Operand::plain(&d_mean, n, m),
            Operand::transpose_of(view.mu.weight(), m, view.mu.d_in),
            false,
        );
        matmul(
            d_h,
            Operand::plain(&d_raw, n, m),
            Operand::transpose_of(view.log_std.weight(), m, view.log_std.d_in),
            true,
        );
        let latent = param_grads(&view.latent, s, &mut scratch.actor, &mut scratch.input_grad);
        (
            value,
            GaussianGrads {
                latent,
                mu,
                log_std,
            },
            out.log_prob,
        )
    })
}

#[cfg(test)]
mod tests {
    use burn::module::Module;
    use burn::tensor::Device;

    use super::*;
    use crate::kernels::{assert_close as close, seeded_values};
    use crate::nets::mlp::NetArch;
    use crate::nets::tensors::to_vec;
    use crate::rng::rng_from_seed;

    /// The fused sample and actor step equal Burn's graph of `GaussianActor::sample` and of
    /// `mean(α log π − min_i Q_i)` on the whole batch (odd, so the halves differ in size) to f32
    /// rounding: the actions, `log π`, the loss and every parameter's gradient, on one thread
    /// and on two (bit-identical between them). One action's `log σ` is pushed below its lower
    /// clamp, where no gradient may pass. (Not above the upper one: there `σ = e²` saturates
    /// tanh, and `log(1 − tanh(u)² + ε)`'s slope, a difference of nearly equal numbers, then
    /// depends on how `tanh(u)²` is rounded — `y·y` here and in PyTorch, `powi` in Burn.)
    #[test]
    fn fused_sac_step_equals_burns_graph() {
        let device = Device::flex().autodiff();
        let inner = device.clone().without_autodiff();
        let arch = NetArch::relu(&[24, 16]);
        let mut rng = rng_from_seed(11);
        let mut actor = GaussianActor::new(5, 3, &arch, &device, &mut rng);
        // A large negative bias on one log σ output: its clamp at LOG_STD_MIN is active.
        let mut bias = to_vec(actor.log_std.bias.as_ref().unwrap().val().inner());
        bias[1] = -30.0;
        actor.log_std.bias = Some(burn::module::Param::from_data(
            burn::tensor::TensorData::new(bias, [3]),
            &device,
        ));
        let critic = Critic::new(5, 3, 2, &arch, &device, &mut rng);
        let rows = 13;
        let (obs, noise) = (
            seeded_values(rows * 5, 12, false),
            seeded_values(rows * 3, 13, true),
        );
        let s = crate::nets::tensors::matrix(&obs, rows, 5, &inner);
        let xi = crate::nets::tensors::matrix(&noise, rows, 3, &inner);
        let alpha = 0.3f32;

        let (a, log_prob) = actor.sample(s.clone().autodiff(), xi.clone().autodiff());
        let (want_a, want_log_prob) = (to_vec(a.clone().inner()), to_vec(log_prob.clone().inner()));
        let loss = (log_prob.mul_scalar(alpha)
            - critic
                .clone()
                .no_grad()
                .min_q_in_turn(s.clone().autodiff(), a))
        .mean();
        let want_value = loss.clone().into_scalar::<f32>();
        let want = GradientsParams::from_grads(loss.backward(), &actor);

        let (a_rows, log_prob_rows) = sample_rows(&actor.valid(), &obs, &noise, rows);
        close(&a_rows, &want_a, 1e-6, "action");
        close(&log_prob_rows, &want_log_prob, 1e-5, "log π");

        let mut runs = Vec::new();
        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (value, grads, log_prob) =
                pool.install(|| actor_loss_gradient(&actor, &critic, &obs, &noise, rows, alpha));
            close(&[value], &[want_value], 1e-5, "loss");
            close(&log_prob, &want_log_prob, 1e-5, "log π of the step");
            let mut all = vec![value];
            let layers = actor
                .latent
                .layers
                .iter()
                .chain([&actor.mu, &actor.log_std]);
            for (l, layer) in layers.enumerate() {
                let (w, b) = (layer.weight.id, layer.bias.as_ref().unwrap().id);
                let gw = to_vec(grads.get::<2>(w).expect("weight gradient"));
                let gb = to_vec(grads.get::<1>(b).expect("bias gradient"));
                close(
                    &gw,
                    &to_vec(want.get::<2>(w).unwrap()),
                    1e-4,
                    &format!("layer {l} W"),
                );
                close(
                    &gb,
                    &to_vec(want.get::<1>(b).unwrap()),
                    1e-4,
                    &format!("layer {l} b"),
                );
                all.extend(gw);
                all.extend(gb);
            }
            runs.push(all);
        }
        assert_eq!(runs[0], runs[1], "one thread and two give the same numbers");
        let clamped = to_vec(
            want.get::<1>(actor.log_std.bias.as_ref().unwrap().id)
                .unwrap(),
        );
        assert_eq!(clamped[1], 0.0, "the clamp passes no gradient: {clamped:?}");
    }
}
