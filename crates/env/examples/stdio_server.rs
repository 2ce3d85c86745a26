//! One reach environment driven from another process over stdin/stdout, one line per call
//! (protocol: [`armgym_env::stdio`]) — for using armgym's environment from another RL library,
//! e.g. `results/sb3-anchor/e2_bridge.py`, which trains Stable-Baselines3 on it.
//!
//! ```sh
//! cargo run --release -p armgym-env --example stdio_server -- EXPERIMENT.toml SEED [INDEX]
//! ```
//! The environment is the experiment's `[robot]` and `[environment]`, copy INDEX (default 0)
//! of a batch seeded with SEED: copy 0 is the stream `armgym train` gives its first
//! environment, and copy `i`'s first target is target `i` of `armgym eval --seed SEED`.

use armgym_env::{Env, Experiment};
use std::sync::Arc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(file), Some(seed)) = (args.first(), args.get(1)) else {
        return Err("usage: stdio_server EXPERIMENT.toml SEED [INDEX]".into());
    };
    let seed: u64 = seed.parse().map_err(|e| format!("SEED: {e}"))?;
    let index: u64 = match args.get(2) {
        Some(i) => i.parse().map_err(|e| format!("INDEX: {e}"))?,
        None => 0,
    };
    let experiment = Experiment::load(std::path::Path::new(file))?;
    let mut env = Env::new(Arc::new(experiment.spec()?), seed, index);
    armgym_env::stdio::serve(&mut env, std::io::stdin().lock(), std::io::stdout().lock())?;
    Ok(())
}
