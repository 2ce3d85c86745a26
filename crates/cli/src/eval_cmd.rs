//! `armgym eval RUN_DIR [--targets 100] [--seed S] [--sample] [--actor auto|online|target]`:
//! the thesis's prediction test (THESIS_CODE.md §2.3) on a trained run's newest checkpoint:
//! `targets` fresh targets, one episode each, acting with the run's delivered policy by default
//! (`--actor auto`) — the actor its validation chose (`policy/delivered.json`,
//! [`armgym_rl::delivery`]), else DDPG's and TD3's Polyak-averaged target actor, SAC's
//! Polyak-averaged actor with its mean action (a SAC run from before SAC kept one: its trained
//! actor's mean action) —
//! and the thesis's way one flag away: `--actor online` makes the trained actor act, `--sample`
//! makes SAC sample its policy as SB3's `predict` default (`deterministic=False`) and the
//! thesis's scripts did (the JSON's `"actor"` and `"actions"` say which acted); success rate =
//! successes / targets; mean reward, episode length and absolute position error summed over the
//! *successful* episodes and divided by the number of targets (the thesis's way), and also
//! divided by the number of successes (`*_per_success`). The same figures of a straight-line controller
//! (`a = clip((p_d − p)/step)`, [`armgym_env::policy::proportional`]) on the same targets come
//! under `"straight_line"`: what a reacher that never detours scores on this draw, so a run is
//! compared with the task's geometry and not with another draw of targets. JSON on stdout, then
//! a Markdown table row for the policy and one for the straight line.

use crate::actions_arg::ActionsArg;
use crate::train_cmd::ActorArg;
use armgym_rl::ReachVecEnv;
use armgym_rl::RlError;
use armgym_rl::{evaluate, evaluate_with, Scores};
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
    /// How the policy acts: its mean action, or with `--sample` as the thesis (SAC samples).
    #[command(flatten)]
    pub actions: ActionsArg,
    /// Which actor acts: `auto` (the run's policy: the actor its validation chose, else the
    /// Polyak-averaged actor, DDPG/TD3's target actor or SAC's averaged one), `online` (the
    /// trained actor, as the thesis) or `target`.
    #[arg(long, value_enum, default_value_t = ActorArg::Auto)]
    pub actor: ActorArg,
}

/// Runs the command.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.targets == 0 {
        return Err(crate::error::InputError("--targets must be at least 1".into()).into());
    }
    let (resolved, mut agent, acting) = crate::train_cmd::load(&args.run_dir, args.actor)?;
    armgym_rl::run::set_threads(resolved.run.training.threads);
    let spec = armgym_rl::run::env_spec(&resolved).map_err(crate::error::InputError)?;
    let mut env = ReachVecEnv::new(spec.clone(), args.targets, args.seed);
    let how = args.actions.how();
    let rows = evaluate(agent.as_mut(), &mut env, args.seed, how)?;
    let mut line_env = ReachVecEnv::new(spec.clone(), args.targets, args.seed);
    let line_rows = evaluate_with(&mut line_env, args.seed, &mut |flat, actions| {
        armgym_env::policy::proportional_batch(&spec, flat, actions)
            .map_err(|e| RlError::Config(e.to_string()))
    })?;
    let policy = Scores::of(&rows);
    let line = Scores::of(&line_rows);
    let mut json = serde_json::json!({
        "run_dir": args.run_dir.display().to_string(),
        "algorithm": agent.name(),
        "targets": args.targets,
        "seed": args.seed,
        "actions": how.name(),
        "actor": acting.name(),
    });
    policy.write_into(&mut json);
    let mut line_json = serde_json::json!({});
    line.write_into(&mut line_json);
    json["straight_line"] = line_json;
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    let name = format!(
        "{}{}",
        agent.name(),
        if acting == armgym_rl::ActorWeights::Target {
            if agent.name() == "SAC" {
                " (averaged actor)"
            } else {
                " (target actor)"
            }
        } else {
            ""
        }
    );
    let dir = args.run_dir.display().to_string();
    writeln!(out, "{}", policy.markdown_row(&dir, &name))?;
    writeln!(
        out,
        "{}",
        line.markdown_row(&dir, "straight line (same targets)")
    )?;
    Ok(())
}
