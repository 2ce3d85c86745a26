//! `armgym collision reduce`: the self-collision pair list of a robot from random
//! configurations, written into its robot file.

use crate::error::{load_robot_and_model, InputError};
use crate::files::write_atomic;
use armgym_collision::reduce_pairs;
use rand::{rngs::StdRng, SeedableRng};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// `armgym collision …` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum CollisionCommand {
    /// Finds the collider pairs that ever overlap in uniformly sampled configurations
    /// (neighbours and second neighbours excluded; pairs overlapping in every sample, which
    /// touch by construction, dropped), writes them as `[collision] pairs` into the robot file
    /// and prints a JSON summary.
    Reduce(ReduceArgs),
}

/// Arguments of `armgym collision reduce`.
#[derive(clap::Args, Debug)]
pub struct ReduceArgs {
    /// Robot file (TOML). Its comments and layout are kept; only `[collision]` keys change.
    pub robot: PathBuf,
    /// Random configurations drawn (the thesis: 100 000).
    #[arg(long, default_value_t = 100_000)]
    pub samples: usize,
    /// Seed of the draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print the summary only; leave the file alone.
    #[arg(long)]
    pub dry_run: bool,
}

/// Runs a collision subcommand.
pub fn run(cmd: &CollisionCommand, out: &mut dyn Write) -> anyhow::Result<()> {
    match cmd {
        CollisionCommand::Reduce(args) => reduce(args, out),
    }
}

fn reduce(args: &ReduceArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.samples == 0 {
        return Err(InputError("--samples: expected at least 1".into()).into());
    }
    let (robot, model) = load_robot_and_model(&args.robot)?;
    let mut rng = StdRng::seed_from_u64(args.seed);
    let r = reduce_pairs(&robot, &model, args.samples, &mut rng);
    let mut written = false;
    if !args.dry_run {
        let text = std::fs::read_to_string(&args.robot)
            .map_err(|e| InputError(format!("{}: cannot read: {e}", args.robot.display())))?;
        let mut doc: toml_edit::DocumentMut = text
            .parse()
            .map_err(|e| InputError(format!("{}: {e}", args.robot.display())))?;
        let section = doc
            .entry("collision")
            .or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
        let table = section.as_table_mut().ok_or_else(|| {
            InputError(format!(
                "{}: key `collision`: expected a table [collision]",
                args.robot.display()
            ))
        })?;
        let mut pairs = toml_edit::Array::new();
        for [i, j] in &r.kept {
            let mut p = toml_edit::Array::new();
            p.push(i64::from(*i));
            p.push(i64::from(*j));
            pairs.push(p);
        }
        table["offset"] = toml_edit::value(model.offset as i64);
        table["pairs"] = toml_edit::value(pairs);
        table["source"] = toml_edit::value(format!(
            "pairs: `armgym collision reduce --samples {} --seed {}` (pairs overlapping in some \
             but not all of the samples; neighbours within offset {} excluded)",
            args.samples, args.seed, model.offset
        ));
        write_atomic(&args.robot, doc.to_string().as_bytes())?;
        written = true;
    }
    let fmt = |v: &[[u16; 2]]| v.iter().map(|p| [p[0], p[1]]).collect::<Vec<_>>();
    let summary = json!({
        "robot": robot.name(),
        "file": args.robot.display().to_string(),
        "samples": args.samples,
        "seed": args.seed,
        "colliders": r.colliders,
        "all_pairs": r.all_pairs,
        "candidate_pairs": r.candidates.len(),
        "kept_pairs": r.kept.len(),
        "pairs": fmt(&r.kept),
        "always_touching": fmt(&r.always),
        "previous_pairs": fmt(&model.pairs),
        "written": written,
    });
    writeln!(out, "{}", serde_json::to_string(&summary)?)?;
    Ok(())
}
