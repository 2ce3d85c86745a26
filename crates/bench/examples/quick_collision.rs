//! The collision benchmark at its quick sizes, report on stdout:
//! `cargo run --release -p armgym-bench --example quick_collision`.

use armgym_bench::collision::{run, CollisionOptions};

fn main() -> Result<(), armgym_bench::BenchError> {
    let report = run(&CollisionOptions {
        reduce_samples: 2_000,
        samples: 500,
        repeats: 1,
        seed: 2024,
        robots_dir: armgym_bench::robots_dir(None),
        quick: true,
    })?;
    println!("{report}");
    Ok(())
}
