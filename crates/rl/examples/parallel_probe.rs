//! How much a `rayon::join` of two pieces of network work costs on this machine, with rayon's
//! idle workers sleeping (rayon's default) or kept polling ([`armgym_rl::warm_pool`]): for a
//! 256³ matmul chain, a critic forward pass and a critic forward + backward pass (thesis sizes,
//! batch 256), the two pieces in turn, joined once per pair, and as two uninterrupted loops
//! side by side (the best two threads can do).
//!
//! ```sh
//! cargo run --release -p armgym-rl --example parallel_probe [-- REPEATS [warm]]
//! ```
//!
//! Run it with the allocator settings `armgym` uses (crates/cli/src/malloc.rs), e.g.
//! `GLIBC_TUNABLES=glibc.malloc.mmap_threshold=67108864:glibc.malloc.trim_threshold=1073741824:glibc.malloc.top_pad=67108864`.

use std::time::Instant;

use armgym_env::rayon;
use armgym_rl::burn::module::Module;
use armgym_rl::burn::optim::GradientsParams;
use armgym_rl::burn::tensor::{Distribution, Tensor};
use armgym_rl::{default_device, rng_from_seed};
use armgym_rl::{Mlp, NetArch};

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    armgym_rl::run::set_threads(2);
    let device = default_device().autodiff();
    let inner = device.clone().without_autodiff();
    let arch = NetArch::relu(&[256, 256, 256]);
    let mut rng = rng_from_seed(0);
    let nets = [
        Mlp::new(15, &arch, Some(1), &device, &mut rng),
        Mlp::new(15, &arch, Some(1), &device, &mut rng),
    ];
    let x: Tensor<2> = Tensor::random([256, 15], Distribution::Default, &inner);
    let a: Tensor<2> = Tensor::random([256, 256], Distribution::Default, &inner);
    let fwd_bwd = |k: usize| {
        let loss = nets[k].forward(x.clone().autodiff()).square().mean();
        let _ = GradientsParams::from_grads(loss.backward(), &nets[k]);
    };
    let valid = [nets[0].valid(), nets[1].valid()];
    let fwd = |k: usize| {
        let _ = valid[k].forward(x.clone()).into_data();
    };
    let mm = |_k: usize| {
        let mut t = a.clone();
        for _ in 0..4 {
            t = t.matmul(a.clone()).mul_scalar(0.01);
        }
        let _ = t.into_data();
    };
    let cases: [(&str, &(dyn Fn(usize) + Sync)); 3] = [
        ("matmul x4", &mm),
        ("forward", &fwd),
        ("forward+backward", &fwd_bwd),
    ];
    let warm = std::env::args().nth(2).is_some_and(|s| s == "warm");
    let probe = || {
        for (name, f) in cases {
            for round in 0..2 {
                let t = Instant::now();
                for _ in 0..reps {
                    f(0);
                    f(1);
                }
                let serial = t.elapsed().as_secs_f64() * 1e3 / reps as f64;
                let t = Instant::now();
                for _ in 0..reps {
                    rayon::join(|| f(0), || f(1));
                }
                let par = t.elapsed().as_secs_f64() * 1e3 / reps as f64;
                // one long parallel section per thread: no join per call
                let t = Instant::now();
                rayon::join(
                    || (0..reps).for_each(|_| f(0)),
                    || (0..reps).for_each(|_| f(1)),
                );
                let long = t.elapsed().as_secs_f64() * 1e3 / reps as f64;
                println!("{name:<18} warm {warm} round {round}: two in turn {serial:.3} ms, joined per call {par:.3} ms, two long loops {long:.3} ms");
            }
        }
    };
    if warm {
        armgym_rl::with_warm_workers(probe);
    } else {
        rayon::scope(|_| probe());
    }
}
