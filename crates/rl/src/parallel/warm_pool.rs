//! Keeping rayon's idle workers awake while a training loop runs on the pool.
//!
//! A rayon worker that finds no work sleeps after a few dozen rounds of polling, and the next
//! parallel section has to wake it. On this project's virtual machine a sleeping vCPU takes
//! 0.1–0.3 ms to wake — as long as a half-batch forward pass — so each `join` of an update
//! (the critic heads, the two halves of a batch) lost that much before the second thread
//! started. Measured with `cargo run --release -p armgym-rl --example parallel_probe` (two
//! critic forward + backward passes joined 300 times): 2.5–2.9 ms per pair with sleeping
//! workers, 1.9–2.3 ms with the workers kept polling, 1.8–2.2 ms for two uninterrupted loops.
//!
//! [`with_warm_workers`] runs a closure on the pool while every other worker polls for work
//! (`rayon::yield_now`, and the OS's `sched_yield` between polls, so that a core shared with
//! other runnable threads is still handed over). The cost: those workers use their cores fully
//! for as long as the closure runs. Which thread runs which job never changes a number here.

use std::sync::atomic::{AtomicBool, Ordering};

use armgym_env::rayon;

/// Sets the flag when dropped: the pollers stop even if the closure panics.
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Runs `f` on a thread of rayon's current pool (the global one, sized by
/// [`crate::run::set_threads`], unless called inside another) and returns its result; while it
/// runs, the pool's other workers poll for jobs instead of sleeping. A one-thread pool just
/// runs `f` on its thread.
pub fn with_warm_workers<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let stop = AtomicBool::new(false);
    rayon::scope(|scope| {
        let caller = rayon::current_thread_index();
        if rayon::current_num_threads() > 1 {
            let stop = &stop;
            scope.spawn_broadcast(move |_, worker| {
                if Some(worker.index()) == caller {
                    return;
                }
                while !stop.load(Ordering::Acquire) {
                    if rayon::yield_now() != Some(rayon::Yield::Executed) {
                        std::thread::yield_now();
                    }
                }
            });
        }
        let _stop = StopOnDrop(&stop);
        f()
    })
}

/// Sets the flag when dropped: `b`'s end is signalled even if `b` panics.
struct SetOnDrop<'a>(&'a AtomicBool);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// `rayon::join(a, b)`, except that when another worker has taken `b`, the caller, once done
/// with `a`, waits for `b` by spinning instead of in rayon's wait, which puts the thread to
/// sleep after some 60 µs of polling — and a sleeping vCPU here takes 0.1–0.3 ms to wake
/// (see the module's documentation). When nobody has taken `b` by the time `a` is done, the
/// caller runs it itself, as `rayon::join` does. Use it for two halves of about equal work
/// that do not themselves wait on rayon (a spinning caller runs no other job meanwhile).
pub fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    let (started, done) = (AtomicBool::new(false), AtomicBool::new(false));
    rayon::join(
        || {
            let result = a();
            // Spin only for a `b` already running elsewhere: one not yet started is still in
            // this thread's queue and runs here after `a` returns.
            if started.load(Ordering::Acquire) {
                while !done.load(Ordering::Acquire) {
                    std::hint::spin_loop();
                }
            }
            result
        },
        || {
            started.store(true, Ordering::Release);
            let _done = SetOnDrop(&done);
            b()
        },
    )
}

/// `f` applied to every element of `items` on rayon's pool, split in halves recursively with
/// [`join`]; each element's result does not depend on the split.
pub fn for_each_mut<T, R, F>(items: &mut [T], f: &F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(&mut T) -> R + Sync,
{
    match items.len() {
        0 => Vec::new(),
        1 => vec![f(&mut items[0])],
        n => {
            let (first, second) = items.split_at_mut(n / 2);
            let (mut a, b) = join(|| for_each_mut(first, f), || for_each_mut(second, f));
            a.extend(b);
            a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `join` gives both results, on a one-thread pool (the caller runs `b` itself) and on two.
    #[test]
    fn join_gives_both_results_on_any_pool() {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let sums = pool.install(|| {
                with_warm_workers(|| {
                    (0..300u64)
                        .map(|i| {
                            let (a, b) = join(|| (0..i).sum::<u64>(), || (0..2 * i).sum::<u64>());
                            a + b
                        })
                        .sum::<u64>()
                })
            });
            let expected: u64 = (0..300u64)
                .map(|i| (0..i).sum::<u64>() + (0..2 * i).sum::<u64>())
                .sum();
            assert_eq!(sums, expected, "{threads} threads");
        }
    }

    /// A panic in `b` reaches the caller (the spinning caller is released).
    #[test]
    fn a_panic_in_b_reaches_the_caller() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| {
                with_warm_workers(|| {
                    join(
                        || std::thread::sleep(std::time::Duration::from_millis(20)),
                        || panic!("in b"),
                    )
                })
            })
        }));
        assert!(result.is_err());
    }

    /// `for_each_mut` visits every element once, results in order.
    #[test]
    fn for_each_mut_visits_every_element_in_order() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for n in 0..7 {
            let mut items: Vec<u32> = (0..n).collect();
            let out = pool.install(|| {
                for_each_mut(&mut items, &|x: &mut u32| {
                    *x += 10;
                    *x * 2
                })
            });
            assert_eq!(items, (10..10 + n).collect::<Vec<_>>());
            assert_eq!(out, (10..10 + n).map(|x| x * 2).collect::<Vec<_>>());
        }
    }

    /// The closure's parallel sections still run (and finish), the result comes back, and the
    /// scope ends: the pollers stop.
    #[test]
    fn work_runs_and_the_pollers_stop() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let sum = pool.install(|| {
            with_warm_workers(|| {
                (0..200)
                    .map(|i| {
                        let (a, b) = rayon::join(|| i * 2, || i * 3);
                        a + b
                    })
                    .sum::<u64>()
            })
        });
        assert_eq!(sum, 5 * (0..200).sum::<u64>());
    }

    /// A panic inside the closure reaches the caller instead of leaving the pollers spinning.
    #[test]
    fn a_panic_stops_the_pollers() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| with_warm_workers(|| panic!("inside")))
        }));
        assert!(result.is_err());
        // The pool still works afterwards.
        assert_eq!(pool.install(|| rayon::join(|| 1, || 2)), (1, 2));
    }
}
