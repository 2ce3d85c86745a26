//! One environment served over a line protocol, for driving armgym's environment from another
//! process (another RL library, a cross-check): `examples/stdio_server.rs` runs [`serve`] on
//! stdin/stdout.
//!
//! Requests and replies are space-separated, one line each; floats are written as Rust prints
//! them (the shortest text that reads back to the same f32):
//!
//! | request | reply |
//! |---|---|
//! | `reset` | the [`OBS_LEN`] observation values, then `is_success` (0/1) |
//! | `observe` | the same for the current state, without a reset (after [`Env::new`], the episode it drew: the first target of the environment's stream) |
//! | `step ax ay az` | [`OBS_LEN`] observation values, reward, terminated, truncated, is_success (0/1) |
//! | `reward a₁ a₂ a₃ d₁ d₂ d₃ …` | one reward per (achieved, desired) pair of six numbers, in observation form: [`EnvSpec::compute_reward`](crate::EnvSpec::compute_reward), what hindsight relabelling asks |
//! | `quit`, or end of input | — (serving ends) |
//!
//! Anything else is answered with a line starting `error: ` and serving goes on.

use std::fmt::Write as _;
use std::io::{BufRead, Write};

use crate::{Env, ACTION_LEN, OBS_LEN};

/// Answers requests from `input` on `output` (flushed after every reply) until `quit` or the
/// end of the input.
///
/// # Errors
/// Only the reader's and writer's I/O errors; a bad request is answered, not returned.
pub fn serve<R: BufRead, W: Write>(
    env: &mut Env,
    mut input: R,
    mut output: W,
) -> std::io::Result<()> {
    let mut line = String::new();
    let mut reply = String::new();
    loop {
        line.clear();
        if input.read_line(&mut line)? == 0 {
            return Ok(());
        }
        reply.clear();
        let mut words = line.split_whitespace();
        match words.next() {
            Some(request @ ("reset" | "observe")) => {
                let obs = if request == "reset" {
                    env.reset()
                } else {
                    env.observation()
                };
                push_obs(&mut reply, &obs);
                let success = distance(env) < env.spec().config().success_distance;
                let _ = write!(reply, "{}", u8::from(success));
            }
            Some("step") => {
                let a: Result<Vec<f32>, _> = words.map(str::parse::<f32>).collect();
                match a {
                    Ok(a) if a.len() == ACTION_LEN => {
                        let s = env.step([a[0], a[1], a[2]]);
                        push_obs(&mut reply, &s.obs);
                        let _ = write!(
                            reply,
                            "{} {} {} {}",
                            s.reward,
                            u8::from(s.terminated),
                            u8::from(s.truncated),
                            u8::from(s.info.is_success)
                        );
                    }
                    _ => {
                        let _ = write!(reply, "error: step needs {ACTION_LEN} numbers");
                    }
                }
            }
            Some("reward") => {
                let v: Result<Vec<f32>, _> = words.map(str::parse::<f32>).collect();
                match v {
                    Ok(v) if !v.is_empty() && v.len() % 6 == 0 => push_rewards(&mut reply, env, &v),
                    _ => reply.push_str(REWARD_USAGE),
                }
            }
            Some("quit") => return Ok(()),
            None => reply.push_str("error: empty request"),
            Some(other) => {
                let _ = write!(reply, "error: unknown request `{other}`");
            }
        }
        writeln!(output, "{reply}")?;
        output.flush()?;
    }
}

const REWARD_USAGE: &str =
    "error: reward needs numbers in groups of six (achieved x y z, desired x y z)";

/// The rewards of the (achieved, desired) pairs in `v` (six numbers each), or the error.
fn push_rewards(reply: &mut String, env: &Env, v: &[f32]) {
    let n = v.len() / 6;
    let (mut achieved, mut desired) = (Vec::with_capacity(3 * n), Vec::with_capacity(3 * n));
    for pair in v.chunks_exact(6) {
        achieved.extend_from_slice(&pair[..3]);
        desired.extend_from_slice(&pair[3..]);
    }
    let mut rewards = vec![0.0_f32; n];
    match env.spec().compute_reward(&achieved, &desired, &mut rewards) {
        Ok(()) => {
            for (i, r) in rewards.iter().enumerate() {
                let sep = if i == 0 { "" } else { " " };
                let _ = write!(reply, "{sep}{r}");
            }
        }
        Err(e) => {
            let _ = write!(reply, "error: {e}");
        }
    }
}

fn push_obs(reply: &mut String, obs: &[f32; OBS_LEN]) {
    for v in obs {
        let _ = write!(reply, "{v} ");
    }
}

fn distance(env: &Env) -> f64 {
    let (p, g) = (env.position(), env.goal());
    (0..3).map(|i| (p[i] - g[i]).powi(2)).sum::<f64>().sqrt()
}
