//! The action-value networks: `n` independent `Q_i(s, a)` heads held in one module, each head
//! with its own Adam optimizer so that the heads can be trained at the same time on two cores.

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};

use crate::error::Result;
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
    /// (the targets; see [`Critic::min_q_in_turn`] for the others). The heads are evaluated in
    /// parallel on rayon's pool ([`crate::parallel::warm_pool::for_each_mut`]; in turn when it has one
    /// thread), each on a thread that flushes subnormals to zero ([`crate::parallel::denormals`]); the result does not depend on the thread count.
    /// A single head is evaluated on the batch's two halves side by side
    /// ([`crate::parallel::halves::map_rows`]), with the numbers of one call.
    pub fn min_q(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        let input = Tensor::cat(vec![obs, actions], 1);
        if let [q] = self.q_nets.as_slice() {
            // One head (DDPG): the batch's two halves side by side instead (rows are
            // independent, so the numbers are those of one call).
            return crate::parallel::halves::map_rows(input, |x| q.forward(x));
        }
        let mut heads: Vec<&Mlp> = self.q_nets.iter().collect();
        for_each_mut(&mut heads, &|q: &mut &Mlp| {
            crate::parallel::denormals::flush_denormals();
            q.forward(input.clone())
        })
        .into_iter()
        .reduce(|a, b| a.min_pair(b))
        .expect("at least one critic")
    }

    /// `min_i Q_i(s, a)` evaluated head after head on the calling thread: for inputs that
    /// carry gradients (SAC's actor loss), so that the order in which the heads enter the
    /// autodiff graph, and with it the order of the gradients' sums, never depends on threads.
    pub fn min_q_in_turn(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.forward(obs, actions)
            .into_iter()
            .reduce(|a, b| a.min_pair(b))
            .expect("at least one critic")
    }

    /// Fits every head to the target `y` with one step of its own optimizer on the loss
    /// `scale · mean((Q_i(s, a) − y)²)`, and returns the sum of the heads' losses; `(obs, actions)` is the batch's `(s, a)`.
    ///
    /// This is the step on `Σ_i scale · mean((Q_i − y)²)` that SB3 takes with one optimizer:
    /// head `i`'s parameters enter only its own term, so their gradient is that term's, and Adam
    /// works per parameter. The heads build separate autodiff graphs and run in parallel on
    /// rayon's pool (in turn when it has one thread), each on a thread that flushes subnormals
    /// to zero ([`crate::parallel::denormals`]), with the same numbers either way. A critic of
    /// one head (DDPG) steps on the batch's two halves side by side instead ([`fit_one_head`]).
    ///
    /// `check` reads each head's loss before its step and refuses a non-finite one (its error
    /// is returned and that head is left as it was). `y` must carry no gradient.
    ///
    /// # Panics
    /// If `optimizers` does not hold one optimizer per head.
    pub fn fit(
        &mut self,
        optimizers: &mut [ModuleOptimizer],
        (obs, actions): (Tensor<2>, Tensor<2>),
        y: Tensor<2>,
        scale: f64,
        learning_rate: f64,
        check: impl Fn(&Tensor<1>) -> Result<f32> + Sync,
    ) -> Result<f32> {
        assert_eq!(
            optimizers.len(),
            self.q_nets.len(),
            "one optimizer per critic"
        );
        let input = Tensor::cat(vec![obs, actions], 1);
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
            let loss = (q.forward(input.clone()) - y.clone())
                .square()
                .mean()
                .mul_scalar(scale);
            let value = check(&loss)?;
            let grads = GradientsParams::from_grads(loss.backward(), &**q);
            step_in_place(optimizer, learning_rate, *q, grads);
            Ok(value)
        });
        losses.into_iter().sum()
    }
}

/// [`Critic::fit`] for a critic of one head (DDPG), which has no second head to run beside it:
/// its loss `scale · mean((Q(s, a) − y)²)` as two half-batch terms side by side
/// ([`halves::loss_gradient`]: each a sum over its rows divided by the whole batch size, the
/// gradients summed first half + second half, so the numbers do not depend on the thread count;
/// they differ from one whole-batch graph in the order of the batch sums, a few ulps). `input`
/// is `[s, a]`; `check` sees the loss's value before the step.
fn fit_one_head(
    q: &mut Mlp,
    optimizer: &mut ModuleOptimizer,
    input: Tensor<2>,
    y: Tensor<2>,
    scale: f64,
    learning_rate: f64,
    check: impl Fn(&Tensor<1>) -> Result<f32>,
) -> Result<f32> {
    let device = input.device();
    let width = input.dims()[1];
    let (value, grads) = halves::loss_gradient(
        &*q,
        Tensor::cat(vec![input, y], 1),
        &device,
        |q, rows, batch| {
            let [n, cols] = rows.dims();
            let (x, y) = (
                rows.clone().slice([0..n, 0..width]),
                rows.slice([0..n, width..cols]),
            );
            (q.forward(x) - y)
                .square()
                .sum()
                .div_scalar(batch)
                .mul_scalar(scale)
        },
    );
    let loss = Tensor::<1>::from_data(
        TensorData::new(vec![value], [1]),
        &device.without_autodiff(),
    );
    let value = check(&loss)?;
    step_in_place(optimizer, learning_rate, q, grads);
    Ok(value)
}

#[cfg(test)]
mod tests {
    use burn::tensor::Distribution;

    use super::*;
    use crate::error::RlError;
    use crate::nets::actor_critic::adam;
    use crate::rng::rng_from_seed;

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
        let split_losses: Vec<f32> = pool.install(|| {
            (0..3)
                .map(|_| {
                    split
                        .fit(
                            &mut optimizers,
                            (obs.clone().autodiff(), actions.clone().autodiff()),
                            y.clone().autodiff(),
                            scale,
                            1e-2,
                            |loss| Ok(loss.clone().into_scalar::<f32>()),
                        )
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
        let inner = device.clone().without_autodiff();
        let mut critic = Critic::new(
            2,
            1,
            1,
            &NetArch::relu(&[4]),
            &device,
            &mut rng_from_seed(1),
        );
        let before = weights(&critic);
        let obs = Tensor::<2>::zeros([4, 2], &inner).autodiff();
        let actions = Tensor::<2>::zeros([4, 1], &inner).autodiff();
        let y = Tensor::<2>::full([4, 1], f32::NAN, &inner).autodiff();
        let err = critic
            .fit(&mut [adam(1e-8)], (obs, actions), y, 1.0, 1e-2, |loss| {
                // The algorithms' check (`finite_loss`), written out: nets know no algorithm.
                let value = loss.clone().into_scalar::<f32>();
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
