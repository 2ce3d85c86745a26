//! `armgym deliver RUN_DIR`: chooses the actor a trained run delivers — the Polyak-averaged
//! one, unless the trained one succeeds on significantly more of 200 validation targets of
//! their own seed ([`armgym_rl::delivery`]) — and writes it to `RUN_DIR/policy/delivered.json`, which
//! `eval`, `predict`, `view` and the Python package then load by default. `armgym train`
//! does this at the end of every run; this command does it for runs trained before it did.
//! JSON on stdout: the delivery, or `{"actor": …, "validated": false}` for a run with only one
//! actor (SAC with `actor_average_tau = 0`, or a policy from before the average was kept).

use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym deliver`.
#[derive(clap::Args, Debug)]
pub struct DeliverArgs {
    /// A run directory written by `armgym train`, trained to its end (it has `policy/`).
    pub run_dir: PathBuf,
}

/// Runs the command.
pub fn run(args: &DeliverArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    armgym_rl::delivery::require_final_policy(&args.run_dir)
        .map_err(crate::train_cmd::run_error)?;
    // The run's own thread count, as `armgym eval` acts with it: the same figures.
    let threads = armgym_rl::run::read_run_config(&args.run_dir)
        .map_err(crate::train_cmd::run_error)?
        .run
        .training
        .threads;
    armgym_rl::run::set_threads(threads);
    let json =
        match armgym_rl::delivery::deliver(&args.run_dir).map_err(crate::train_cmd::run_error)? {
            Some(delivery) => {
                eprintln!(
                "armgym deliver: {} delivers its {} actor ({} of {} validation targets against \
                 the {} actor's {}; {} reached by the trained actor alone, {} by the averaged \
                 one, sign test p = {:.3e}; {})",
                args.run_dir.display(),
                delivery.actor,
                chosen(&delivery).successes,
                delivery.targets,
                if delivery.actor == "online" { "target" } else { "online" },
                other(&delivery).successes,
                delivery.online_only,
                delivery.target_only,
                delivery.p_value,
                armgym_rl::delivery::delivery_file(&args.run_dir).display()
            );
                serde_json::to_value(&delivery)?
            }
            None => serde_json::json!({ "actor": "online", "validated": false }),
        };
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    Ok(())
}

fn chosen(d: &armgym_rl::delivery::Delivery) -> &armgym_rl::delivery::ValidationScore {
    if d.actor == "online" {
        &d.online
    } else {
        &d.target
    }
}

fn other(d: &armgym_rl::delivery::Delivery) -> &armgym_rl::delivery::ValidationScore {
    if d.actor == "online" {
        &d.target
    } else {
        &d.online
    }
}
