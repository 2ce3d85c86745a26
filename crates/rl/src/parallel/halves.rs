//! Data parallelism over a minibatch's two halves, for the parts of an update that would
//! otherwise run on one thread (the actor's step, the target actor's forward pass).
//!
//! A loss that is a mean over the batch is the sum of two terms, one per half of the rows,
//! each divided by the *whole* batch size; its gradient is the sum of the two terms'
//! gradients. [`map_halves`] runs a function of a row range on both halves side by side on
//! rayon's pool ([`crate::parallel::warm_pool::join`]; one after the other when the pool has one
//! thread); the fused passes ([`crate::kernels`]) compute each term and its gradient. The halves are fixed — rows `[0, ⌈B/2⌉)` and
//! `[⌈B/2⌉, B)` — and the gradients are summed first half + second half, so the numbers never
//! depend on the thread count; they differ from a one-graph computation only in the order of
//! the batch sums (a few ulps).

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

#[cfg(test)]
mod tests {
    use super::*;

    /// The halves are `[0, ⌈B/2⌉)` and `[⌈B/2⌉, B)` on one thread and on two; a function of
    /// independent rows gives the whole call's values stacked back, bit for bit.
    #[test]
    fn halves_cover_the_rows_in_order() {
        for threads in [1, 2] {
            let pool = armgym_env::rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for rows in [0, 1, 2, 5, 256] {
                let ranges = pool.install(|| map_halves(rows, |r| r));
                let half = rows.div_ceil(2);
                let want: Vec<std::ops::Range<usize>> = if rows < 2 {
                    std::iter::once(0..rows).collect()
                } else {
                    [0..half, half..rows].into()
                };
                assert_eq!(ranges, want, "{rows} rows, {threads} threads");
                let x: Vec<f32> = (0..rows * 3).map(|i| i as f32 * 0.37 - 1.0).collect();
                let f = |x: &[f32], n: usize| -> Vec<f32> {
                    x.chunks_exact(3)
                        .take(n)
                        .map(|r| r[0] * r[1] - r[2].sin())
                        .collect()
                };
                let halves = pool.install(|| map_row_slices(&x, rows, f));
                assert_eq!(halves, f(&x, rows));
            }
        }
    }
}
