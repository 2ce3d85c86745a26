//! The rate of the f32 matrix kernel the fused passes call (`gemm`, on one thread, as they call it)
//! at the thesis's layer sizes, in each of the three layouts an update uses: `x·W` (forward),
//! `xᵀ·δ` (a weight's gradient) and `δ·Wᵀ` (an input's gradient). The ceiling the update's
//! matrix products can reach on this CPU (`results/bench/train.md`).
//!
//! ```sh
//! cargo run --release -p armgym-rl --example gemm_rate
//! ```

use std::time::Instant;

fn rate(m: usize, k: usize, n: usize, a_t: bool, b_t: bool) -> (f64, f64) {
    let a = vec![0.5f32; m * k];
    let b = vec![0.25f32; k * n];
    let mut c = vec![0.0f32; m * n];
    // Row-major C (m × n) = A (m × k) · B (k × n), A or B read transposed from its storage.
    let (a_rs, a_cs) = if a_t {
        (1, m as isize)
    } else {
        (k as isize, 1)
    };
    let (b_rs, b_cs) = if b_t {
        (1, k as isize)
    } else {
        (n as isize, 1)
    };
    let run = |c: &mut [f32]| {
        // SAFETY: every operand holds its m × k, k × n or m × n values at the strides given.
        unsafe {
            gemm::gemm(
                m,
                n,
                k,
                c.as_mut_ptr(),
                1,
                n as isize,
                false,
                a.as_ptr(),
                a_cs,
                a_rs,
                b.as_ptr(),
                b_cs,
                b_rs,
                0.0,
                1.0,
                false,
                false,
                false,
                gemm::Parallelism::None,
            )
        }
    };
    for _ in 0..200 {
        run(&mut c);
    }
    let reps = 2000;
    let start = Instant::now();
    for _ in 0..reps {
        run(&mut c);
    }
    let seconds = start.elapsed().as_secs_f64() / reps as f64;
    (seconds * 1e3, 2.0 * (m * k * n) as f64 / seconds / 1e9)
}

fn main() {
    println!("gemm, one thread: ms per product, GFLOP/s");
    for (m, k, n) in [(256, 256, 256), (128, 256, 256), (256, 15, 256)] {
        for (name, a_t, b_t) in [
            ("x·W", false, false),
            ("xᵀ·δ", true, false),
            ("δ·Wᵀ", false, true),
        ] {
            let (ms, gflops) = rate(m, k, n, a_t, b_t);
            println!("{m:>4} × {k:>3} × {n:>3}  {name:<5} {ms:7.3} ms  {gflops:6.1} GFLOP/s");
        }
    }
}
