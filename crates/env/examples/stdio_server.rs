//! One reach environment driven from another process over stdin/stdout, one line per call —
//! for using armgym's environment from another RL library (a cross-check of agents on the very
//! same environment, e.g. `results/sb3-anchor/e2_bridge.py`).
//!
//! ```sh
//! cargo run --release -p armgym-env --example stdio_server -- EXPERIMENT.toml SEED
//! ```
//! The environment is the experiment's `[robot]` and `[environment]`, copy 0 of a batch
//! seeded with SEED (the stream `armgym train` gives its first environment). Requests and
//! replies, space-separated; floats as Rust prints them (shortest text that reads back the
//! same f32):
//!
//! | request | reply |
//! |---|---|
//! | `reset` | the 12 observation values, then `is_success` (0/1) |
//! | `step ax ay az` | 12 observation values, reward, terminated, truncated, is_success |
//! | `quit` (or end of input) | — |
//!
//! Anything else gets a line `error: …` and the server goes on.

use armgym_env::{Env, Experiment, ACTION_LEN};
use std::io::{BufRead, Write};
use std::sync::Arc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(file), Some(seed)) = (args.first(), args.get(1)) else {
        return Err("usage: stdio_server EXPERIMENT.toml SEED".into());
    };
    let seed: u64 = seed.parse().map_err(|e| format!("SEED: {e}"))?;
    let experiment = Experiment::load(std::path::Path::new(file))?;
    let mut env = Env::new(Arc::new(experiment.spec()?), seed, 0);
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut line = String::new();
    let mut reply = String::new();
    while {
        line.clear();
        stdin.lock().read_line(&mut line)? > 0
    } {
        reply.clear();
        let mut words = line.split_whitespace();
        match words.next() {
            Some("reset") => {
                let obs = env.reset();
                for v in obs {
                    reply.push_str(&format!("{v} "));
                }
                let d = env
                    .position()
                    .iter()
                    .zip(env.goal())
                    .map(|(p, g)| (p - g) * (p - g))
                    .sum::<f64>()
                    .sqrt();
                reply.push_str(if d < env.spec().config().success_distance {
                    "1"
                } else {
                    "0"
                });
            }
            Some("step") => {
                let a: Result<Vec<f32>, _> = words.map(str::parse::<f32>).collect();
                match a {
                    Ok(a) if a.len() == ACTION_LEN => {
                        let s = env.step([a[0], a[1], a[2]]);
                        for v in s.obs {
                            reply.push_str(&format!("{v} "));
                        }
                        reply.push_str(&format!(
                            "{} {} {} {}",
                            s.reward,
                            u8::from(s.terminated),
                            u8::from(s.truncated),
                            u8::from(s.info.is_success)
                        ));
                    }
                    _ => reply.push_str(&format!("error: step needs {ACTION_LEN} numbers")),
                }
            }
            Some("quit") | None => break,
            Some(other) => reply.push_str(&format!("error: unknown request `{other}`")),
        }
        writeln!(out, "{reply}")?;
        out.flush()?;
    }
    Ok(())
}
