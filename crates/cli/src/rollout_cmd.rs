//! `armgym rollout EXPERIMENT.toml --policy random|p-controller --episodes K [--seed S]`:
//! runs K episodes of an experiment's environment with a scripted policy and prints one CSV
//! row per episode: `episode,return,length,success,end_reason`.
//!
//! The experiment file's `[robot]` and `[environment]` are read (see
//! `armgym_env::experiment`); its `agent`, `training` and `logging` sections belong to the
//! agents and are ignored here; any other top-level key is an error (exit 2).

use crate::error::InputError;
use armgym_env::policy::{proportional, random_actions};
use armgym_env::{Env, Experiment, ACTION_LEN};
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

/// A scripted policy.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolicyArg {
    /// Uniform random actions in [−1, 1]³.
    Random,
    /// a = clip((p_d − p) / step): straight at the target.
    PController,
}

/// Arguments of `armgym rollout`.
#[derive(clap::Args, Debug)]
pub struct RolloutArgs {
    /// Experiment file (`[robot] file = …`, `[environment] …`).
    pub experiment: PathBuf,
    /// The policy.
    #[arg(long, value_enum, default_value = "random")]
    pub policy: PolicyArg,
    /// Episodes to run.
    #[arg(long, default_value_t = 10)]
    pub episodes: usize,
    /// Seed of the targets and of the random policy.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Runs the episodes and writes the CSV to `out`.
pub fn run(args: &RolloutArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let exp = Experiment::load(&args.experiment).map_err(|e| InputError(e.to_string()))?;
    let spec = Arc::new(exp.spec().map_err(|e| InputError(e.to_string()))?);
    let mut env = Env::new(spec.clone(), args.seed, 0);
    let mut rng = StdRng::seed_from_u64(args.seed ^ 0x0007_0110_u64);
    writeln!(out, "episode,return,length,success,end_reason")?;
    for episode in 0..args.episodes {
        let mut obs = env.reset();
        let mut a = [0.0f32; ACTION_LEN];
        loop {
            match args.policy {
                PolicyArg::Random => random_actions(&mut rng, &mut a),
                PolicyArg::PController => a = proportional(&spec, &obs),
            }
            let s = env.step(a);
            obs = s.obs;
            if let Some(reason) = s.info.end_reason(s.terminated) {
                writeln!(
                    out,
                    "{episode},{},{},{},{}",
                    s.info.episode_return,
                    s.info.episode_length,
                    u8::from(s.info.is_success),
                    reason.name()
                )?;
                break;
            }
        }
    }
    Ok(())
}
