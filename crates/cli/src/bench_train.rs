//! `armgym bench train [EXPERIMENT] [--steps N] [--threads T]`: trains an experiment (default:
//! the embedded UR3 / E1 / TD3 one, the thesis's settings) for a few thousand steps into a
//! temporary run directory, with evaluation, checkpoints and TensorBoard off, and reports where
//! the wall time of a training step went — acting, the environment, the replay buffer,
//! sampling, and the update's parts (targets, critics, actor, Polyak) — as JSON on stdout and as
//! `results/bench/train.md`.

use std::io::Write;
use std::path::PathBuf;

use armgym_rl::run;
use armgym_rl::schema::apply_override;
use armgym_rl::{TimeBreakdown, TrainSummary};

use crate::train_cmd::{input, read_experiment, run_error};

/// Arguments of `armgym bench train`.
#[derive(clap::Args, Debug)]
pub struct BenchTrainArgs {
    /// Experiment file (default: the embedded UR3 / E1 / TD3 experiment).
    pub experiment: Option<PathBuf>,
    /// Time steps to train (the first `learning_starts` are random and update nothing).
    #[arg(long, default_value_t = 3000)]
    pub steps: u64,
    /// Threads of the environments and Burn's CPU backend (default: the experiment's).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Extra overrides, as for `armgym train`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Also write the Markdown report to this file (directories are created), e.g.
    /// results/bench/train.md; without it the report only goes to stdout, after the JSON.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the benchmark and writes the report.
pub fn run(args: &BenchTrainArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let (mut doc, file) = read_experiment(args.experiment.as_deref())?;
    let mut sets = vec![
        format!("training.total_timesteps={}", args.steps),
        "training.eval_every=0".to_string(),
        "training.checkpoint_every=0".to_string(),
        "logging.tensorboard=false".to_string(),
    ];
    if let Some(t) = args.threads {
        sets.push(format!("training.threads={t}"));
    }
    sets.extend(args.set.iter().cloned());
    for s in &sets {
        apply_override(&mut doc, s).map_err(input)?;
    }
    let resolved = run::resolve(doc, &file).map_err(input)?;
    let threads = resolved.run.training.threads;
    run::set_threads(threads);
    let dir = std::env::temp_dir().join(format!("armgym-bench-train-{}", std::process::id()));
    let summary = run::train(&resolved, &dir, false, false).map_err(run_error);
    let _ = std::fs::remove_dir_all(&dir);
    let summary = summary?;
    let times = summary
        .time_breakdown
        .ok_or_else(|| anyhow::anyhow!("the trainer reported no time breakdown"))?;

    let json = serde_json::json!({
        "experiment": file.display().to_string(),
        "algorithm": summary_algorithm(&resolved),
        "steps": summary.total_timesteps,
        "updates": summary.n_updates,
        "threads": threads,
        "steps_per_second": summary.steps_per_s,
        "updates_per_second": summary.n_updates as f64 / times.update_s.max(1e-12),
        "ms_per_update": 1e3 * times.update_s / summary.n_updates.max(1) as f64,
        "seconds": times,
        "load_average": load_average(),
    });
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    let report = report(args, &file, &resolved, &summary, &times, threads);
    crate::bench_out::emit(
        "train",
        Ok(report),
        args.out.is_none(),
        out,
        args.out.as_deref(),
    )
}

fn summary_algorithm(resolved: &run::Resolved) -> String {
    resolved
        .document
        .get("agent")
        .and_then(|a| a.get("algorithm"))
        .and_then(|a| a.as_str())
        .unwrap_or("?")
        .to_uppercase()
}

/// The 1-, 5- and 15-minute load averages, if readable: a figure taken on a busy machine says
/// so.
fn load_average() -> Option<String> {
    armgym_bench::load_average().map(|l| l.join(" "))
}

fn report(
    args: &BenchTrainArgs,
    file: &std::path::Path,
    resolved: &run::Resolved,
    summary: &TrainSummary,
    t: &TimeBreakdown,
    threads: usize,
) -> String {
    let steps = summary.total_timesteps.max(1) as f64;
    let updates = summary.n_updates.max(1) as f64;
    let mut extra = String::new();
    for s in &args.set {
        extra.push_str(&format!(" --set {s}"));
    }
    let mut r = String::new();
    r.push_str("# Training speed: where a training step's time goes\n\n");
    r.push_str(&format!(
        "Command: `armgym bench train{} --steps {}{}{}` ({}, {} threads; load average {} \
         when it finished). A training run of the experiment with evaluation, checkpoints and \
         TensorBoard off; the first `learning_starts` steps act randomly and update nothing. \
         Times are wall time per environment step or per update, on this project's 2-core \
         machine.\n\n",
        args.experiment
            .as_ref()
            .map(|p| format!(" {}", p.display()))
            .unwrap_or_default(),
        args.steps,
        args.threads
            .map(|t| format!(" --threads {t}"))
            .unwrap_or_default(),
        extra,
        summary_algorithm(resolved),
        threads,
        load_average().unwrap_or_else(|| "unknown".into()),
    ));
    r.push_str(&format!(
        "- {} time steps, {} updates in {:.1} s: **{:.1} steps/s**, **{:.1} updates/s** \
         ({:.2} ms per update)\n",
        summary.total_timesteps,
        summary.n_updates,
        t.total_s,
        summary.steps_per_s,
        updates / t.update_s.max(1e-12),
        1e3 * t.update_s / updates
    ));
    r.push_str(&format!(
        "- experiment: `{}`\n\n",
        file.display().to_string().replace('\\', "/")
    ));
    r.push_str("| part | per environment step (ms) | per update (ms) | share of the run |\n");
    r.push_str("|---|---:|---:|---:|\n");
    let row = |name: &str, s: f64, per_update: bool| {
        format!(
            "| {name} | {:.3} | {} | {:.1} % |\n",
            1e3 * s / steps,
            if per_update {
                format!("{:.3}", 1e3 * s / updates)
            } else {
                String::new()
            },
            100.0 * s / t.total_s.max(1e-12)
        )
    };
    r.push_str(&row("acting (actor forward, noise)", t.act_s, false));
    r.push_str(&row("environment step", t.env_s, false));
    r.push_str(&row("replay buffer add", t.replay_add_s, false));
    r.push_str(&row("minibatch sampling", t.sample_s, true));
    r.push_str(&row("update: targets y", t.update.targets_s, true));
    r.push_str(&row(
        "update: critics (forward, backward, Adam)",
        t.update.critic_s,
        true,
    ));
    r.push_str(&row(
        "update: actor (through the critic, backward, Adam)",
        t.update.actor_s,
        true,
    ));
    r.push_str(&row("update: Polyak", t.update.polyak_s, true));
    let parts = t.update.targets_s + t.update.critic_s + t.update.actor_s + t.update.polyak_s;
    r.push_str(&row(
        "update: the rest (batch to tensors, loss reads)",
        (t.update_s - parts).max(0.0),
        true,
    ));
    let accounted = t.act_s + t.env_s + t.replay_add_s + t.sample_s + t.update_s;
    r.push_str(&row(
        "logging, episode bookkeeping",
        (t.total_s - accounted - t.eval_s - t.checkpoint_s).max(0.0),
        false,
    ));
    r.push_str(&format!(
        "| **total** | {:.3} | | 100 % |\n",
        1e3 * t.total_s / steps
    ));
    r
}
