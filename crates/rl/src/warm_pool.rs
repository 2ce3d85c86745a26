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

#[cfg(test)]
mod tests {
    use super::*;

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
