//! Data parallelism over a minibatch's two halves, for the parts of an update that would
//! otherwise run on one thread (the actor's step, the target actor's forward pass).
//!
//! A loss that is a mean over the batch is the sum of two terms, one per half of the rows,
//! each divided by the *whole* batch size; its gradient is the sum of the two terms'
//! gradients. [`loss_gradient`] builds each term's autodiff graph on its own copy of the
//! module's parameters (fresh leaves, the same `ParamId`s and data: `Module::fork`), so that
//! the two graphs never merge and their backward passes run side by side on rayon's pool
//! ([`crate::parallel::warm_pool::join`]; one after the other when the pool has one thread). The halves are fixed — rows `[0, ⌈B/2⌉)` and
//! `[⌈B/2⌉, B)` — and the gradients are summed first half + second half, so the numbers never
//! depend on the thread count; they differ from a one-graph computation only in the order of
//! the batch sums (a few ulps).

use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};

/// Rows `[0, ⌈B/2⌉)` and `[⌈B/2⌉, B)` of a `B × n` tensor (the second is empty when `B = 1`).
pub(crate) fn split_rows(t: Tensor<2>) -> [Tensor<2>; 2] {
    let [rows, cols] = t.dims();
    let half = rows.div_ceil(2);
    [
        t.clone().slice([0..half, 0..cols]),
        t.slice([half..rows, 0..cols]),
    ]
}

/// `f` applied to both halves of `x`'s rows side by side (see [`split_rows`]), the two results
/// stacked back in order: `f(x)` for any `f` that treats rows independently (a network's
/// forward pass without autodiff). `B < 2` runs `f(x)` whole.
pub(crate) fn map_rows<F>(x: Tensor<2>, f: F) -> Tensor<2>
where
    F: Fn(Tensor<2>) -> Tensor<2> + Sync,
{
    if x.dims()[0] < 2 {
        return f(x);
    }
    let [first, second] = split_rows(x);
    let (a, b) = crate::parallel::warm_pool::join(
        || {
            crate::parallel::denormals::flush_denormals();
            f(first)
        },
        || {
            crate::parallel::denormals::flush_denormals();
            f(second)
        },
    );
    Tensor::cat(vec![a, b], 0)
}

/// `f` on the row ranges `[0, ⌈B/2⌉)` and `[⌈B/2⌉, B)` of a batch of `rows` rows side by side
/// (one range, the whole batch, when `rows < 2`), results in row order; each call on a thread
/// that flushes subnormals ([`crate::parallel::denormals`]). The halves are those of
/// [`split_rows`], fixed, so the numbers never depend on the thread count.
pub(crate) fn map_halves<T, F>(rows: usize, f: F) -> Vec<T>
where
    T: Send,
    F: Fn(std::ops::Range<usize>) -> T + Sync,
{
    if rows < 2 {
        return vec![f(0..rows)];
    }
    let half = rows.div_ceil(2);
    let (a, b) = crate::parallel::warm_pool::join(
        || {
            crate::parallel::denormals::flush_denormals();
            f(0..half)
        },
        || {
            crate::parallel::denormals::flush_denormals();
            f(half..rows)
        },
    );
    vec![a, b]
}

/// [`map_halves`] for a function of rows (`f(x, n)` on `n` rows of `x`, row-major, `rows ×
/// width`) that treats rows independently: `f(input, rows)`, computed on the two halves side by
/// side and stacked back.
pub(crate) fn map_row_slices<F>(input: &[f32], rows: usize, f: F) -> Vec<f32>
where
    F: Fn(&[f32], usize) -> Vec<f32> + Sync,
{
    let width = input.len() / rows.max(1);
    let parts = map_halves(rows, |r| f(&input[r.start * width..r.end * width], r.len()));
    parts.concat()
}

/// The value and the gradient (with respect to `module`'s parameters) of a loss that is a sum
/// over a batch's rows, computed as two half-batch terms side by side, and what each term
/// computed on its way to the loss (SAC's `log π(a|s)` for the temperature's step, detached),
/// in row order (one when the batch has fewer than two rows).
///
/// `term(module, rows, batch)` must return the loss's part for `rows` (a half of `x`'s rows,
/// already on `module`'s autodiff device) with every batch mean written as a sum over `rows`
/// divided by `batch`, the whole batch's size — so that the two terms add up to the loss — and
/// its by-product. The returned value is the sum of the two terms' values; the gradient is the
/// sum of theirs. `term` runs on rayon's pool, on threads that flush subnormals
/// ([`crate::parallel::denormals`]).
pub(crate) fn loss_gradient_with<M, F, A>(
    module: &M,
    x: Tensor<2>,
    device: &Device,
    term: F,
) -> (f32, GradientsParams, Vec<A>)
where
    M: Module + Sync,
    F: Fn(&M, Tensor<2>, f32) -> (Tensor<1>, A) + Sync,
    A: Send,
{
    let batch = x.dims()[0];
    let run = |rows: Tensor<2>| {
        crate::parallel::denormals::flush_denormals();
        // A copy with its own leaves: each half's graph stays apart from the other's.
        let own = module.clone().fork(device);
        let (loss, aux) = term(&own, rows, batch as f32);
        let value = loss.clone().into_scalar::<f32>();
        let grads = GradientsParams::from_grads(loss.backward(), &own);
        (value, grads, aux)
    };
    if batch < 2 {
        let (value, grads, aux) = run(x);
        return (value, grads, vec![aux]);
    }
    let [first, second] = split_rows(x);
    let ((value_a, mut grads_a, aux_a), (value_b, grads_b, aux_b)) =
        crate::parallel::warm_pool::join(|| run(first), || run(second));
    let mut sum = SumGradients {
        into: &mut grads_a,
        other: grads_b,
    };
    module.visit(&mut sum);
    (value_a + value_b, grads_a, vec![aux_a, aux_b])
}

/// Adds `other`'s gradient of each visited parameter to `into`'s (first + second, in that
/// order); a parameter with a gradient in one of them only keeps that one.
struct SumGradients<'a> {
    into: &'a mut GradientsParams,
    other: GradientsParams,
}

impl ModuleVisitor for SumGradients<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(b) = self.other.remove::<D>(param.id) {
            let sum = match self.into.remove::<D>(param.id) {
                Some(a) => a + b,
                None => b,
            };
            self.into.register(param.id, sum);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::mlp::{Mlp, NetArch};
    use crate::nets::tensors::to_vec;
    use crate::rng::rng_from_seed;
    use burn::tensor::Distribution;

    fn close(a: &[f32], b: &[f32], tol: f32) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol * (1.0 + y.abs()), "{x} vs {y}");
        }
    }

    /// The two half-batch terms give the loss and the gradient of the whole batch's mean
    /// (odd batch size: halves of 4 and 3 rows), on one thread and on two alike.
    #[test]
    fn halves_give_the_whole_batch_gradient() {
        let device = Device::flex().autodiff();
        let inner = device.clone().without_autodiff();
        let net = Mlp::new(
            3,
            &NetArch::relu(&[8, 8]),
            Some(2),
            &device,
            &mut rng_from_seed(2),
        );
        let x = Tensor::<2>::random([7, 3], Distribution::Uniform(-1.0, 1.0), &inner);

        let whole = net.forward(x.clone().autodiff()).square().mean();
        let whole_value = whole.clone().into_scalar::<f32>();
        let whole_grads = GradientsParams::from_grads(whole.backward(), &net);

        let halves = |threads: usize| {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let (value, grads, _) =
                    loss_gradient_with(&net, x.clone().autodiff(), &device, |net, rows, batch| {
                        (net.forward(rows).square().sum().div_scalar(batch * 2.0), ())
                    });
                (value, grads)
            })
        };
        let (one_value, one_grads) = halves(1);
        let (two_value, two_grads) = halves(2);
        close(&[one_value], &[whole_value], 1e-6);
        assert_eq!(one_value.to_bits(), two_value.to_bits());
        for layer in &net.layers {
            let w = layer.weight.id;
            let whole = to_vec(whole_grads.get::<2>(w).unwrap());
            close(&to_vec(one_grads.get::<2>(w).unwrap()), &whole, 1e-6);
            assert_eq!(
                to_vec(one_grads.get::<2>(w).unwrap()),
                to_vec(two_grads.get::<2>(w).unwrap())
            );
            let b = layer.bias.as_ref().unwrap().id;
            let whole = to_vec(whole_grads.get::<1>(b).unwrap());
            close(&to_vec(one_grads.get::<1>(b).unwrap()), &whole, 1e-6);
            assert_eq!(
                to_vec(one_grads.get::<1>(b).unwrap()),
                to_vec(two_grads.get::<1>(b).unwrap())
            );
        }
    }

    /// `map_rows` stacks the halves back in order: the same rows as one call, bit for bit.
    #[test]
    fn map_rows_equals_one_call() {
        let device = Device::flex().without_autodiff();
        let net = Mlp::new(
            4,
            &NetArch::relu(&[16]),
            Some(3),
            &device,
            &mut rng_from_seed(3),
        );
        for rows in [1, 2, 5, 256] {
            let x = Tensor::<2>::random([rows, 4], Distribution::Uniform(-1.0, 1.0), &device);
            let whole = to_vec(net.forward(x.clone()));
            let halves = to_vec(map_rows(x, |rows| net.forward(rows)));
            assert_eq!(whole, halves, "{rows} rows");
        }
    }
}
