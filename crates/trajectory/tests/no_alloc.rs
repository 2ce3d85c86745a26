//! The `*_into` evaluation paths do not allocate (for degrees up to
//! `MAX_STACK_DEGREE`). A counting global allocator checks it; this binary
//! holds a single test so no other test allocates concurrently.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use armgym_trajectory::{
    nonzero_basis_derivatives_into, BSpline, Bezier, BlendKind, KnotMethod, MultiSegment,
    MAX_STACK_DEGREE,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the measuring thread counts: the test harness's own threads (output capture,
    // timers) may allocate at any moment, which made the count flaky under load.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn evaluation_into_buffers_does_not_allocate() {
    let pts: Vec<[f64; 3]> = (0..40)
        .map(|k| {
            let a = k as f64 * 0.2;
            [a.cos(), a.sin(), 0.05 * a]
        })
        .collect();
    let cubic = BSpline::interpolate(&pts, 3, KnotMethod::ChordLength).unwrap();
    let high = BSpline::with_knot_method(MAX_STACK_DEGREE, &pts, KnotMethod::Centripetal).unwrap();
    let bez = Bezier::new(&pts[..8]).unwrap();
    let motion = MultiSegment::new(&pts[..5], &[1.0; 4], &[0.2; 5], BlendKind::Quintic).unwrap();
    let knots = cubic.knots().to_vec();
    let mut out = [0.0; 3];
    let (mut p, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let mut basis = [0.0; 4];

    let n = allocations_during(|| {
        for k in 0..=1000 {
            let t = k as f64 / 1000.0;
            for order in 0..=4 {
                cubic.eval_derivative_into(t, order, &mut out).unwrap();
                high.eval_derivative_into(t, order, &mut out).unwrap();
                nonzero_basis_derivatives_into(&knots, 3, t, order, &mut basis).unwrap();
            }
            cubic.eval_into(t, &mut out).unwrap();
            bez.eval_into(t, &mut out).unwrap();
            motion.eval_into(4.4 * t, &mut p, &mut v, &mut a).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations during evaluation");
    // The counter works: an allocating call is seen.
    assert!(allocations_during(|| drop(std::hint::black_box(cubic.eval(0.5)))) > 0);
}
