//! The action-value networks: `n` independent `Q_i(s, a)` heads held in one module, each head
//! with its own Adam optimizer so that the heads can be trained at the same time on two cores.

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::tensor::{Device, Tensor, TensorData};

use crate::error::Result;
use crate::kernels::backward::param_grads;
use crate::kernels::forward::{forward, sized};
use crate::kernels::grads::{sum_terms, MlpGrads};
use crate::kernels::scratch::with_scratch;
use crate::kernels::view::MlpView;
use crate::nets::adam::step_in_place;
use crate::nets::mlp::{Mlp, NetArch};
use crate::parallel::halves;
use crate::parallel::warm_pool::for_each_mut;
use crate::rng::AgentRng;

/// `n` critics `Q_i(s, a) = MLP_i([s, a])` (SB3 `ContinuousCritic`, `n_critics` heads).
/// `Critic::default()` has no heads, a placeholder.
#[derive(Module, Debug, Default)]
pub struct Critic {
    /// One network `[obs, act] → hidden… → 1` per critic.
    pub q_nets: Vec<Mlp>,
}

impl Critic {
    /// `n_critics` freshly initialised critics.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        n_critics: usize,
        arch: &NetArch,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let q_nets = (0..n_critics)
            .map(|_| Mlp::new(obs_dim + act_dim, arch, Some(1), device, rng))
            .collect();
        Self { q_nets }
    }

    /// Number of critics.
    pub fn len(&self) -> usize {
        self.q_nets.len()
    }

    /// Whether there are no critics (never, for a critic built by [`Critic::new`] with
    /// `n_critics ≥ 1`).
    pub fn is_empty(&self) -> bool {
        self.q_nets.is_empty()
    }

    /// Every `Q_i(s, a)` for a batch: one `B × 1` tensor per critic.
    pub fn forward(&self, obs: Tensor<2>, actions: Tensor<2>) -> Vec<Tensor<2>> {
        let input = Tensor::cat(vec![obs, actions], 1);
        self.q_nets
            .iter()
            .map(|q| q.forward(input.clone()))
            .collect()
    }

    /// `Q_1(s, a)` alone (`B × 1`): what the deterministic actors maximise.
    pub fn q1(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.q_nets[0].forward(Tensor::cat(vec![obs, actions], 1))
    }

    /// `min_i Q_i(s, a)` (`B × 1`): the clipped double-Q estimate, for inputs without gradients
    /// (the targets; see [`Critic::min_q_in_turn`] for the others): [`Critic::min_q_rows`] on
    /// the host values of `[s, a]`.
    pub fn min_q(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        let device = obs.device();
        let input = Tensor::cat(vec![obs, actions], 1).inner();
        let rows = input.dims()[0];
        let data = input.into_data();
        let values = data.as_slice::<f32>().expect("f32 network inputs");
        let q = self.min_q_rows(values, rows);
        Tensor::from_data(TensorData::new(q, [rows, 1]), &device)
    }

    /// `min_i Q_i(s, a)` for the `rows` rows of `input` = `[s, a]` (row-major), by the fused
    /// forward pass ([`crate::kernels`]; the values of Burn's `forward`, bit for bit). Two or
    /// more heads are evaluated side by side on rayon's pool ([`for_each_mut`]; in turn when it
    /// has one thread), a single head (DDPG) on the batch's two halves side by side
    /// ([`halves::split_at`]); each on a thread that flushes subnormals to zero
    /// ([`crate::parallel::denormals`]). The result does not depend on the thread count.
    pub fn min_q_rows(&self, input: &[f32], rows: usize) -> Vec<f32> {
        if let [q] = self.q_nets.as_slice() {
            let view = MlpView::of(q);
            return halves::map_row_slices(input, rows, |x, n| {
                with_scratch(|s| forward(&view, x, n, &mut s.critic).to_vec())
            });
        }
        let mut heads: Vec<&Mlp> = self.q_nets.iter().collect();
        for_each_mut(&mut heads, &|q: &mut &Mlp| {
            crate::parallel::denormals::flush_denormals();
            let view = MlpView::of(q);
            with_scratch(|s| forward(&view, input, rows, &mut s.critic).to_vec())
        })
        .into_iter()
        .reduce(|a, b| a.iter().zip(&b).map(|(x, y)| x.min(*y)).collect())
        .expect("at least one critic")
    }

    /// `min_i Q_i(s, a)` evaluated head after head on the calling thread, in Burn's graph: for
    /// inputs that carry gradients (Burn's graph of SAC's actor loss, which the fused step of
    /// `nets/gaussian_step.rs` is tested against), so that the order in which the heads enter the
    /// autodiff graph, and with it the order of the gradients' sums, never depends on threads.
    pub fn min_q_in_turn(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.forward(obs, actions)
            .into_iter()
            .reduce(|a, b| a.min_pair(b))
            .expect("at least one critic")
    }

    /// Fits every head to the target `y` with one step of its own optimizer on the loss
    /// `scale · mean((Q_i(s, a) − y)²)`, and returns the sum of the heads' losses; `input` is
    /// the batch's `[s, a]`, `rows × (obs + act)` row-major, and `y` its `rows` targets.
    ///
    /// This is the step on `Σ_i scale · mean((Q_i − y)²)` that SB3 takes with one optimizer:
    /// head `i`'s parameters enter only its own term, so their gradient is that term's, and Adam
    /// works per parameter. Each head's forward and backward pass are the fused ones
    /// ([`crate::kernels`]: Burn's gradients to f32 rounding); the heads run in parallel on
    /// rayon's pool (in turn when it has one thread), each on a thread that flushes subnormals
    /// to zero ([`crate::parallel::denormals`]), with the same numbers either way. A critic of
    /// one head (DDPG) steps on the batch's two halves side by side instead ([`fit_one_head`]).
    ///
    /// `check` sees each head's loss before its step and refuses a non-finite one (its error
    /// is returned and that head is left as it was).
    ///
    /// # Panics
    /// If `optimizers` does not hold one optimizer per head, or `input` and `y` do not hold
    /// `rows` rows.
    #[allow(clippy::too_many_arguments)]
    pub fn fit(
        &mut self,
        optimizers: &mut [ModuleOptimizer],
        input: &[f32],
        y: &[f32],
        scale: f64,
        learning_rate: f64,
        check: impl Fn(f32) -> Result<f32> + Sync,
    ) -> Result<f32> {
        assert_eq!(
            optimizers.len(),
            self.q_nets.len(),
            "one optimizer per critic"
        );
        let rows = y.len();
        if let ([q], [optimizer]) = (self.q_nets.as_mut_slice(), &mut *optimizers) {
            return fit_one_head(q, optimizer, input, y, scale, learning_rate, check);
        }
        let mut heads: Vec<(&mut Mlp, &mut ModuleOptimizer)> =
            self.q_nets.iter_mut().zip(optimizers.iter_mut()).collect();
        let losses = for_each_mut(&mut heads, &|(q, optimizer): &mut (
            &mut Mlp,
            &mut ModuleOptimizer,
        )|
         -> Result<f32> {
            // Whichever thread runs a head treats subnormals as training does (denormals.rs),
            // so the numbers do not depend on where rayon puts it.
            crate::parallel::denormals::flush_denormals();
            let view = MlpView::of(q);
            let (value, grads) = squared_error_term(&view, input, y, rows, scale);
            drop(view);
            let value = check(value)?;
            let grads = grads.into_params(q);
            step_in_place(optimizer, learning_rate, *q, grads);
            Ok(value)
        });
        losses.into_iter().sum()
    }
}

/// The term `scale · Σ_rows (Q(x) − y)² / batch` of the loss `scale · mean((Q − y)²)` for the
/// rows of `x` (`y` their targets; `batch` the whole batch's size), and its gradient with
/// respect to `q`'s parameters, by the fused passes on this thread's buffers.
fn squared_error_term(
    q: &MlpView,
    x: &[f32],
    y: &[f32],
    batch: usize,
    scale: f64,
) -> (f32, MlpGrads) {
    let rows = y.len();
    with_scratch(|s| {
        forward(q, x, rows, &mut s.critic);
        let tape = &mut s.critic;
        let (n, scale) = (batch as f32, scale as f32);
        // ∂/∂Q of scale · Σ (Q − y)² / n.
        let slope = 2.0 * scale / n;
        let mut sum = 0.0f32;
        let out = tape.outputs.last().expect("a critic has layers");
        let d = sized(&mut tape.deltas[0], rows);
        for ((d, &q), &y) in d.iter_mut().zip(out).zip(y) {
            let diff = q - y;
            sum += diff * diff;
            *d = diff * slope;
        }
        let grads = param_grads(q, x, tape, &mut s.input_grad);
        (sum / n * scale, grads)
    })
}

/// [`Critic::fit`] for a critic of one head (DDPG), which has no second head to run beside it:
/// its loss `scale · mean((Q(s, a) − y)²)` as two half-batch terms side by side
/// ([`halves::split_at`]: each a sum over its rows divided by the whole batch size, the
/// gradients summed first half + second half, so the numbers do not depend on the thread count;
/// they differ from one whole-batch graph in the order of the batch sums, a few ulps). `input`
/// is `[s, a]`; `check` sees the loss's value before the step.
fn fit_one_head(
    q: &mut Mlp,
    optimizer: &mut ModuleOptimizer,
    input: &[f32],
    y: &[f32],
    scale: f64,
    learning_rate: f64,
    check: impl Fn(f32) -> Result<f32>,
) -> Result<f32> {
    let rows = y.len();
    let width = input.len() / rows.max(1);
    let view = MlpView::of(q);
    let terms = halves::map_halves(rows, |range| {
        squared_error_term(
            &view,
            &input[range.start * width..range.end * width],
            &y[range],
            rows,
            scale,
        )
    });
    drop(view);
    let (value, grads) = sum_terms(terms);
    let value = check(value)?;
    step_in_place(optimizer, learning_rate, q, grads.into_params(q));
    Ok(value)
}

#[cfg(test)]
mod tests {
    use burn::tensor::Distribution;

    use super::*;
    use crate::error::RlError;
    use crate::nets::actor_critic::adam;
    use crate::nets::tensors::to_vec;
    use crate::rng::rng_from_seed;
    use burn::optim::GradientsParams;

    fn weights(critic: &Critic) -> Vec<f32> {
        let mut all = Vec::new();
        for q in &critic.q_nets {
            for layer in &q.layers {
                all.extend(
                    layer
                        .weight
                        .val()
                        .into_data()
                        .try_into_vec::<f32>()
                        .unwrap(),
                );
                let bias = layer.bias.as_ref().expect("bias").val();
                all.extend(bias.into_data().try_into_vec::<f32>().unwrap());
            }
        }
        all
    }

    /// Three steps of `fit` (heads in parallel on a two-thread pool, one Adam each) give the
    /// parameters that three steps of one Adam on the summed, scaled loss give: the SB3 way.
    /// A single head (stepped on the batch's halves, odd batch) gives the whole-batch step's
    /// parameters to f32 rounding, on one thread and on two.
    #[test]
    fn fit_equals_one_optimizer_on_the_summed_loss() {
        for (heads, threads) in [(2, 2), (1, 1), (1, 2)] {
            fit_case(heads, threads);
        }
    }

    fn fit_case(heads: usize, threads: usize) {
        let device = Device::flex().autodiff();
        let inner = device.clone().without_autodiff();
        let critic = Critic::new(
            3,
            2,
            heads,
            &NetArch::relu(&[16, 8]),
            &device,
            &mut rng_from_seed(4),
        );
        let obs = Tensor::<2>::random([33, 3], Distribution::Uniform(-1.0, 1.0), &inner);
        let actions = Tensor::<2>::random([33, 2], Distribution::Uniform(-1.0, 1.0), &inner);
        let y = Tensor::<2>::random([33, 1], Distribution::Uniform(-2.0, 0.0), &inner);
        let scale = 0.5;

        let mut joint = critic.clone();
        let mut optimizer = adam(1e-8);
        let mut joint_losses = Vec::new();
        for _ in 0..3 {
            let loss = joint
                .forward(obs.clone().autodiff(), actions.clone().autodiff())
                .into_iter()
                .map(|q| (q - y.clone().autodiff()).square().mean())
                .reduce(|a, b| a + b)
                .unwrap()
                .mul_scalar(scale);
            joint_losses.push(loss.clone().into_scalar::<f32>());
            let grads = GradientsParams::from_grads(loss.backward(), &joint);
            joint = optimizer.step(1e-2, joint, grads);
        }

        let pool = armgym_env::rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut split = critic;
        let mut optimizers: Vec<_> = (0..heads).map(|_| adam(1e-8)).collect();
        let input = to_vec(Tensor::cat(vec![obs.clone(), actions.clone()], 1));
        let targets = to_vec(y.clone());
        let split_losses: Vec<f32> = pool.install(|| {
            (0..3)
                .map(|_| {
                    split
                        .fit(&mut optimizers, &input, &targets, scale, 1e-2, Ok)
                        .unwrap()
                })
                .collect()
        });

        for (a, b) in joint_losses.iter().zip(&split_losses) {
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1.0),
                "losses {a} vs {b}"
            );
        }
        let (a, b) = (weights(&joint), weights(&split));
        assert_eq!(a.len(), b.len());
        let moved = weights(&joint)
            .iter()
            .zip(weights(&Critic::new(
                3,
                2,
                2,
                &NetArch::relu(&[16, 8]),
                &device,
                &mut rng_from_seed(4),
            )))
            .filter(|(x, y)| x != &y)
            .count();
        assert!(
            moved > a.len() / 2,
            "the steps moved only {moved} of {} parameters",
            a.len()
        );
        for (i, (x, z)) in a.iter().zip(&b).enumerate() {
            assert!(
                (x - z).abs() <= 1e-6,
                "parameter {i}: one optimizer {x}, per head {z}"
            );
        }
    }

    /// One head's `min_q` (computed on the batch's halves) is that head's forward pass, bit for
    /// bit, on one thread and on two; two heads give the element-wise minimum.
    #[test]
    fn min_q_is_the_single_head_or_the_minimum() {
        let inner = Device::flex().without_autodiff();
        let obs = Tensor::<2>::random([7, 3], Distribution::Uniform(-1.0, 1.0), &inner);
        let actions = Tensor::<2>::random([7, 2], Distribution::Uniform(-1.0, 1.0), &inner);
        let arch = NetArch::relu(&[16, 8]);
        let one = Critic::new(3, 2, 1, &arch, &inner, &mut rng_from_seed(5));
        let two = Critic::new(3, 2, 2, &arch, &inner, &mut rng_from_seed(6));
        let to_vec = crate::nets::tensors::to_vec;
        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (min_one, min_two) = pool.install(|| {
                (
                    to_vec(one.min_q(obs.clone(), actions.clone())),
                    to_vec(two.min_q(obs.clone(), actions.clone())),
                )
            });
            assert_eq!(min_one, to_vec(one.q1(obs.clone(), actions.clone())));
            let heads: Vec<Vec<f32>> = two
                .forward(obs.clone(), actions.clone())
                .into_iter()
                .map(to_vec)
                .collect();
            let want: Vec<f32> = heads[0]
                .iter()
                .zip(&heads[1])
                .map(|(a, b)| a.min(*b))
                .collect();
            assert_eq!(min_two, want);
        }
    }

    /// A non-finite loss is refused by `check` before the head's step, and its error returned.
    #[test]
    fn fit_returns_the_check_error_and_leaves_a_refused_head_unchanged() {
        let device = Device::flex().autodiff();
        let mut critic = Critic::new(
            2,
            1,
            1,
            &NetArch::relu(&[4]),
            &device,
            &mut rng_from_seed(1),
        );
        let before = weights(&critic);
        let input = [0.0f32; 12];
        let y = [f32::NAN; 4];
        let err = critic
            .fit(&mut [adam(1e-8)], &input, &y, 1.0, 1e-2, |value| {
                // The algorithms' check (`finite_value`), written out: nets know no algorithm.
                if value.is_finite() {
                    Ok(value)
                } else {
                    Err(RlError::NonFiniteLoss {
                        algorithm: "TD3",
                        loss: "critic",
                        step: 7,
                        value,
                    })
                }
            })
            .unwrap_err();
        assert!(
            matches!(err, RlError::NonFiniteLoss { step: 7, .. }),
            "{err}"
        );
        assert_eq!(weights(&critic), before);
    }
}
