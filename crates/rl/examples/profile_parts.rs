//! Where one update's time goes, part by part, on Burn's Flex CPU backend: raw matmul, a
//! critic's forward pass, its forward + backward, the step of Burn's Adam and of ours
//! (`FusedAdam`, alternating), and a Polyak update (thesis network sizes, batch 256). Times are
//! wall time and the process's CPU time (all threads).
//!
//! ```sh
//! cargo run --release -p armgym-rl --example profile_parts [-- REPEATS]
//! ```

use std::time::Instant;

use armgym_rl::burn::module::Module;
use armgym_rl::burn::optim::{AdamConfig, GradientsParams};
use armgym_rl::burn::tensor::{Distribution, Tensor};
use armgym_rl::FusedAdam;
use armgym_rl::{default_device, polyak_update, rng_from_seed};
use armgym_rl::{Mlp, NetArch};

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
    // The two optimizers' steps alone, alternating update by update so that both see the same
    // machine (its speed drifts), each on its own copy of the critic; the module is moved into
    // the step as the agents do (algorithm::step_in_place).
    let mut optims = [
        AdamConfig::new().with_epsilon(1e-8).init(),
        FusedAdam::new(1e-8).init(),
    ];
    let mut nets = [critic.clone(), critic.clone()];
    let mut step_s = [0.0f64; 2];
    for round in 0..repeats + 5 {
        for k in 0..2 {
            let loss = nets[k].forward(xa.clone()).square().mean();
            let grads = GradientsParams::from_grads(loss.backward(), &nets[k]);
            let start = Instant::now();
            let owned = std::mem::take(&mut nets[k]);
            nets[k] = optims[k].step(1e-3, owned, grads);
            if round >= 5 {
                step_s[k] += start.elapsed().as_secs_f64();
            }
        }
    }
    for (name, s) in ["Burn's Adam", "FusedAdam"].iter().zip(step_s) {
        let label = format!("{name} step of one critic (135k values)");
        println!("{label:<44} {:8.3} ms wall", s * 1e3 / repeats as f64);
    }
    let mut target = valid.clone();
    time("Polyak update of one critic", repeats, || {
        target = polyak_update(&valid, target.clone(), 0.005);
    });
}
