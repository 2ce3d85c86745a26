//! Wall-clock time of one update at the thesis's settings (THESIS_CODE §2.1: batch 256,
//! `[256, 256, 256]` ReLU, two critics for TD3 and SAC) for the reaching task's sizes
//! (flat observation 12 = achieved 3 + desired 3 + observation 6; action 3), on Burn's Flex CPU
//! backend.
//!
//! ```sh
//! cargo run --release -p armgym-rl --example update_time [-- UPDATES [THREADS [inside [ALGO]]]]
//! ```

use std::time::Instant;

use armgym_rl::fill_uniform;
use armgym_rl::{
    default_device, rng_from_seed, Batch, Ddpg, DdpgConfig, OffPolicyAlgorithm, Sac, SacConfig,
    Td3, Td3Config,
};

const OBS: usize = 12;
const ACT: usize = 3;

fn random_batch(len: usize) -> Batch {
    let mut batch = Batch::new(len, OBS, ACT);
    let mut rng = rng_from_seed(0);
    fill_uniform(&mut rng, &mut batch.obs);
    fill_uniform(&mut rng, &mut batch.next_obs);
    fill_uniform(&mut rng, &mut batch.actions);
    fill_uniform(&mut rng, &mut batch.rewards);
    batch
}

/// Nanoseconds this thread has spent on a CPU (Linux `schedstat`), if readable: unlike wall
/// time, it does not count the time other processes held the cores.
fn cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Nanoseconds all threads of this process have spent on a CPU, and waiting for one
/// (`schedstat` of every task): with both, a figure taken on a busy machine says how much of its
/// wall time was other processes' doing.
fn process_cpu_wait_ns() -> Option<(u64, u64)> {
    let (mut cpu, mut wait) = (0, 0);
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        let mut fields = text.split_whitespace();
        cpu += fields.next()?.parse::<u64>().ok()?;
        wait += fields.next()?.parse::<u64>().ok()?;
    }
    Some((cpu, wait))
}

fn time(agent: &mut dyn OffPolicyAlgorithm, updates: usize) {
    let batch = random_batch(agent.schedule().batch_size);
    for _ in 0..10 {
        agent.update(&batch).expect("finite");
    }
    let parts_start = agent.update_times();
    let (start, cpu_start, proc_start) = (Instant::now(), cpu_ns(), process_cpu_wait_ns());
    for _ in 0..updates {
        agent.update(&batch).expect("finite");
    }
    let wall = start.elapsed().as_secs_f64() / updates as f64;
    let cpu = match (cpu_start, cpu_ns()) {
        (Some(a), Some(b)) => format!("{:7.3} ms on CPU", (b - a) as f64 / updates as f64 / 1e6),
        _ => "CPU time unavailable".into(),
    };
    let process = match (proc_start, process_cpu_wait_ns()) {
        (Some(a), Some(b)) => format!(
            ", all threads {:7.3} ms on CPU and {:7.3} ms waiting for one",
            (b.0 - a.0) as f64 / updates as f64 / 1e6,
            (b.1 - a.1) as f64 / updates as f64 / 1e6
        ),
        _ => String::new(),
    };
    let parts = agent.update_times();
    let ms = |end: f64, start: f64| (end - start) / updates as f64 * 1e3;
    println!(
        "{:<5} batch {} : {:7.3} ms wall, main thread {cpu}{process} per update (mean of {updates})\n      \
         wall per part: targets {:.3}, critics {:.3}, actor {:.3}, Polyak {:.3} ms",
        agent.name(),
        batch.len,
        wall * 1e3,
        ms(parts.targets_s, parts_start.targets_s),
        ms(parts.critic_s, parts_start.critic_s),
        ms(parts.actor_s, parts_start.actor_s),
        ms(parts.polyak_s, parts_start.polyak_s),
    );
}

fn main() {
    let updates = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    // Rayon's pool (the critic heads side by side) as training sets it; 0: all cores.
    let threads = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    armgym_rl::run::set_threads(threads);
    println!(
        "rayon threads: {}",
        armgym_env::rayon::current_num_threads()
    );
    // `inside`: the updates run on a pool thread, as `armgym train` runs them; otherwise on
    // the main thread, which hands each parallel section to the pool and waits.
    let inside = std::env::args().nth(3).is_some_and(|s| s == "inside");
    // ALGO (`td3`, `ddpg` or `sac`): that algorithm alone; otherwise all three.
    let only = std::env::args().nth(4);
    let wanted = |name: &str| only.as_deref().is_none_or(|o| o == name);
    let run = || {
        let device = default_device();
        if wanted("td3") {
            let mut td3 = Td3::new(Td3Config::thesis(), OBS, ACT, 0, &device).expect("valid");
            time(&mut td3, updates);
        }
        if wanted("ddpg") {
            let mut ddpg = Ddpg::new(DdpgConfig::thesis(), OBS, ACT, 0, &device).expect("valid");
            time(&mut ddpg, updates);
        }
        if wanted("sac") {
            let mut sac = Sac::new(SacConfig::thesis(), OBS, ACT, 0, &device).expect("valid");
            time(&mut sac, updates);
        }
    };
    if inside {
        armgym_rl::with_warm_workers(run);
    } else {
        run();
    }
}
