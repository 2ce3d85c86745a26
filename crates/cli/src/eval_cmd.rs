//! `armgym eval RUN_DIR [--targets 100] [--seed S] [--deterministic] [--actor target]`: the
//! thesis's prediction test (THESIS_CODE.md §2.3) on a trained run's newest checkpoint:
//! `targets` fresh targets, one episode each, acting as the thesis's scripts did (SB3's
//! `predict` default: SAC samples from its policy, DDPG and TD3 act deterministically;
//! `--deterministic` makes SAC give its mean action too; `--actor target` lets DDPG's or TD3's
//! Polyak-averaged target actor act instead of the trained one); success rate = successes /
//! targets; mean reward, episode length and absolute position error summed over the
//! *successful* episodes and divided by the number of targets (the thesis's way), and also
//! divided by the number of successes (`*_per_success`). JSON on stdout, then a Markdown table
//! row.

use crate::train_cmd::ActorArg;
use armgym_rl::reach::ReachVecEnv;
use armgym_rl::trainer::{evaluate, EvalActions};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym eval`.
#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// A run directory written by `armgym train`.
    pub run_dir: PathBuf,
    /// Number of random targets.
    #[arg(long, default_value_t = 100)]
    pub targets: usize,
    /// Seed of the targets.
    #[arg(long, default_value_t = 12345)]
    pub seed: u64,
    /// Act with the policy's mean action (matters for SAC only); without it, as SB3's
    /// `predict` and the thesis's prediction scripts: SAC samples.
    #[arg(long)]
    pub deterministic: bool,
    /// Which actor acts: `online` (the trained actor, as the thesis) or `target` (DDPG/TD3's
    /// Polyak-averaged target actor).
    #[arg(long, value_enum, default_value_t = ActorArg::Online)]
    pub actor: ActorArg,
}

/// Runs the command.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.targets == 0 {
        return Err(crate::error::InputError("--targets must be at least 1".into()).into());
    }
    let (resolved, mut agent) = crate::train_cmd::load(&args.run_dir, args.actor)?;
    armgym_rl::run::set_threads(resolved.run.training.threads);
    let spec = armgym_rl::run::env_spec(&resolved).map_err(crate::error::InputError)?;
    let mut env = ReachVecEnv::new(spec, args.targets, args.seed);
    let how = if args.deterministic {
        EvalActions::Deterministic
    } else {
        EvalActions::Predict
    };
    let rows = evaluate(agent.as_mut(), &mut env, args.seed, how)?;
    let n = args.targets as f64;
    let ok: Vec<_> = rows.iter().filter(|r| r.success).collect();
    let k = ok.len() as f64;
    // `+ 0.0`: an empty float sum is −0.0, which would print as "-0.0" with no successes.
    let sum = |f: &dyn Fn(&armgym_rl::trainer::EpisodeRow) -> f64| {
        ok.iter().map(|r| f(r)).sum::<f64>() + 0.0
    };
    let (rew, len, ape) = (
        sum(&|r| r.reward),
        sum(&|r| f64::from(r.length)),
        sum(&|r| r.distance),
    );
    let per = |s: f64| if k > 0.0 { s / k } else { f64::NAN };
    let json = serde_json::json!({
        "run_dir": args.run_dir.display().to_string(),
        "algorithm": agent.name(),
        "targets": args.targets,
        "seed": args.seed,
        "actions": if args.deterministic { "deterministic" } else { "predict" },
        "actor": armgym_rl::ActorWeights::from(args.actor).name(),
        "successes": ok.len(),
        "success_rate": k / n,
        "mean_reward": rew / n,
        "mean_episode_length": len / n,
        "mean_abs_position_error": ape / n,
        "mean_reward_per_success": per(rew),
        "mean_episode_length_per_success": per(len),
        "mean_abs_position_error_per_success": per(ape),
        "mean_reward_all": rows.iter().map(|r| r.reward).sum::<f64>() / n,
        "mean_episode_length_all": rows.iter().map(|r| f64::from(r.length)).sum::<f64>() / n,
    });
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    writeln!(
        out,
        "| {} | {}{} | {:.2} | {:.3} | {:.2} | {:.4} |",
        args.run_dir.display(),
        agent.name(),
        if args.actor == ActorArg::Target {
            " (target actor)"
        } else {
            ""
        },
        k / n,
        rew / n,
        len / n,
        ape / n
    )?;
    Ok(())
}
