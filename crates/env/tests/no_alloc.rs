//! A step allocates nothing: a counting global allocator around `VecEnv::step` on one and two
//! threads, after a warm-up. Only the measuring thread and rayon's workers are counted (the
//! test harness's own threads may allocate at any time).

mod common;

use armgym_env::policy::random_actions;
use armgym_env::rayon::ThreadPoolBuilder;
use armgym_env::{EnvConfig, StepBatch, VecEnv, ACTION_LEN};
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static MEASURING: Cell<bool> = const { Cell::new(false) };
}

/// Whether this thread's allocations count: the test's own thread, or a rayon worker.
fn counted() -> bool {
    MEASURING.try_with(Cell::get).unwrap_or(false)
        || armgym_env::rayon::current_thread_index().is_some()
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing() {
    MEASURING.with(|m| m.set(true));
    for (task, swept) in [("e1", 0), ("e2", 8)] {
        let cfg = EnvConfig {
            swept_samples: swept,
            ..EnvConfig::for_task(task)
        };
        let s = common::spec("ur3", cfg);
        for threads in [1, 2] {
            let pool = ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap_or_else(|e| panic!("{e}"));
            let n = 64;
            let mut env = VecEnv::new(s.clone(), n, 0);
            let mut batch = StepBatch::new(n);
            let mut actions = vec![0.0f32; n * ACTION_LEN];
            let mut rng = StdRng::seed_from_u64(0);
            let mut step = |count: usize| {
                pool.install(|| {
                    for _ in 0..count {
                        random_actions(&mut rng, &mut actions);
                        if env.step(&actions, &mut batch).is_err() {
                            return false;
                        }
                    }
                    true
                })
            };
            assert!(step(20), "warm-up");
            // The counter sees allocations on the workers.
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            pool.install(|| std::hint::black_box(vec![0u8; 64]));
            assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            assert!(step(100));
            let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
            assert_eq!(
                during, 0,
                "{task}, {threads} threads: {during} allocations in 100 steps"
            );
        }
    }
}
