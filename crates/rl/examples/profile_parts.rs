//! Where one update's time goes, part by part, on Burn's Flex CPU backend: raw matmul, a
//! critic's forward pass, its forward + backward, Burn's Adam and ours (`FusedAdam`), and a Polyak update (thesis network sizes,
//! batch 256). Times are this thread's CPU time and the process's (all threads).
//!
//! ```sh
//! cargo run --release -p armgym-rl --example profile_parts [-- REPEATS]
//! ```

use std::time::Instant;

use armgym_rl::adam::FusedAdam;
use armgym_rl::burn::module::Module;
use armgym_rl::burn::optim::{AdamConfig, GradientsParams};
use armgym_rl::burn::tensor::{Distribution, Tensor};
use armgym_rl::mlp::{Mlp, NetArch};
use armgym_rl::{default_device, polyak_update, rng_from_seed};

fn process_cpu_ns() -> u64 {
    let mut cpu = 0;
    if let Ok(dir) = std::fs::read_dir("/proc/self/task") {
        for task in dir.flatten() {
            if let Ok(text) = std::fs::read_to_string(task.path().join("schedstat")) {
                cpu += text
                    .split_whitespace()
                    .next()
                    .and_then(|f| f.parse::<u64>().ok())
                    .unwrap_or(0);
            }
        }
    }
    cpu
}

fn time(name: &str, repeats: usize, mut f: impl FnMut()) {
    for _ in 0..5 {
        f();
    }
    let (start, cpu) = (Instant::now(), process_cpu_ns());
    for _ in 0..repeats {
        f();
    }
    let wall = start.elapsed().as_secs_f64() * 1e3 / repeats as f64;
    let cpu = (process_cpu_ns() - cpu) as f64 / 1e6 / repeats as f64;
    println!("{name:<44} {wall:8.3} ms wall {cpu:8.3} ms CPU (all threads)");
}

fn main() {
    let repeats = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    let device = default_device().autodiff();
    let inner = device.clone().without_autodiff();
    let mut rng = rng_from_seed(0);
    let arch = NetArch::relu(&[256, 256, 256]);
    let a: Tensor<2> = Tensor::random([256, 256], Distribution::Default, &inner);
    let b: Tensor<2> = Tensor::random([256, 256], Distribution::Default, &inner);
    time("matmul 256x256 @ 256x256 (33.6 MFLOP)", repeats, || {
        let _ = a.clone().matmul(b.clone()).into_data();
    });
    let x: Tensor<2> = Tensor::random([256, 15], Distribution::Default, &inner);
    let critic = Mlp::new(15, &arch, Some(1), &device, &mut rng);
    let valid = critic.valid();
    time("critic forward, no autodiff (69 MFLOP)", repeats, || {
        let _ = valid.forward(x.clone()).into_data();
    });
    let xa = x.clone().autodiff();
    time("critic forward, autodiff graph", repeats, || {
        let _ = critic.forward(xa.clone()).into_data();
    });
    time("critic forward + backward (207 MFLOP)", repeats, || {
        let loss = critic.forward(xa.clone()).square().mean();
        let _ = GradientsParams::from_grads(loss.backward(), &critic);
    });
    let mut optim = AdamConfig::new().init();
    let mut net = critic.clone();
    time(
        "critic forward + backward + Burn's Adam step",
        repeats,
        || {
            let loss = net.forward(xa.clone()).square().mean();
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = optim.step(1e-3, net.clone(), grads);
        },
    );
    let mut optim = FusedAdam::new(1e-8).init();
    let mut net = critic.clone();
    time(
        "critic forward + backward + FusedAdam step",
        repeats,
        || {
            let loss = net.forward(xa.clone()).square().mean();
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = optim.step(1e-3, net.clone(), grads);
        },
    );
    let mut target = valid.clone();
    time("Polyak update of one critic", repeats, || {
        target = polyak_update(&valid, target.clone(), 0.005);
    });
}
