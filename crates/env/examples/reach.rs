//! The crate's main use: a batch of reach environments stepped in parallel with autoreset,
//! driven by a policy through caller-owned buffers, with episode statistics from the infos.
//!
//! ```sh
//! cargo run --release -p armgym-env --example reach -- [ROBOT.toml] [TASK] [ENVS] [STEPS]
//! ```
//! Defaults: `robots/ur3.toml e1 64 20000`. Runs the proportional controller, then uniform
//! random actions, and prints success rate, mean episode length, end reasons and steps/s.

use armgym_env::policy::{proportional_batch, random_actions};
use armgym_env::{EndReason, EnvConfig, EnvSpec, StepBatch, VecEnv, ACTION_LEN};
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let robot = args.first().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml"),
        PathBuf::from,
    );
    let task = args.get(1).map_or("e1", String::as_str);
    let n: usize = args.get(2).map_or(Ok(64), |s| s.parse())?;
    let total: usize = args.get(3).map_or(Ok(20_000), |s| s.parse())?;

    let spec = Arc::new(EnvSpec::load(&robot, EnvConfig::for_task(task))?);
    for policy in ["p-controller", "random"] {
        let mut env = VecEnv::new(spec.clone(), n, 7);
        let mut batch = StepBatch::new(n);
        let mut actions = vec![0.0f32; n * ACTION_LEN];
        let mut rng = StdRng::seed_from_u64(1);
        env.observe(&mut batch.obs)?;
        let (mut episodes, mut successes, mut length) = (0usize, 0usize, 0u64);
        let mut reasons = [0usize; EndReason::ALL.len()];
        let t0 = Instant::now();
        let steps = total.div_ceil(n);
        for _ in 0..steps {
            if policy == "random" {
                random_actions(&mut rng, &mut actions);
            } else {
                proportional_batch(&spec, &batch.obs, &mut actions)?;
            }
            env.step(&actions, &mut batch)?;
            for i in 0..n {
                if let Some(r) = batch.info[i].end_reason(batch.terminated[i]) {
                    episodes += 1;
                    successes += usize::from(batch.info[i].is_success);
                    length += u64::from(batch.info[i].episode_length);
                    reasons[r as usize] += 1;
                }
            }
        }
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "{} {task}, {policy}: {episodes} episodes, success {:.2} %, mean length {:.2}, {:.0} steps/s",
            spec.robot().name(),
            100.0 * successes as f64 / episodes.max(1) as f64,
            length as f64 / episodes.max(1) as f64,
            (steps * n) as f64 / dt
        );
        for r in EndReason::ALL {
            if reasons[r as usize] > 0 {
                println!("  {:<15} {}", r.name(), reasons[r as usize]);
            }
        }
    }
    Ok(())
}
