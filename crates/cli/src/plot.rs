//! `armgym plot RUN_DIR`: the learning curves of a run, `RUN_DIR/curves.svg`, drawn by
//! [`armgym_report::curves_svg`]. [`write_curves`] is what `armgym plot` and the end of
//! `armgym train` call.
//!
//! The success panel carries the summary criterion as a dashed line: `training.criterion` of
//! the run's `config.toml`, else 0.98 for E1 and 0.80 for E2.

use crate::error::InputError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The success criterion of a run directory: the resolved experiment's (`training.criterion`,
/// else 0.98 E1 / 0.80 E2 by the environment's reward), or, when the experiment cannot be
/// resolved (a robot file moved), read from `config.toml` directly (`training.criterion`, else
/// by `environment.task`). `None` without a readable `config.toml`.
pub fn run_criterion(run_dir: &Path) -> Option<f64> {
    let file = run_dir.join("config.toml");
    let text = std::fs::read_to_string(&file).ok()?;
    let doc: toml::Table = toml::from_str(&text).ok()?;
    if let Ok(resolved) = armgym_rl::run::resolve(doc.clone(), &file) {
        if let Ok(spec) = armgym_rl::run::env_spec(&resolved) {
            return Some(armgym_rl::run::criterion(&resolved, &spec));
        }
    }
    let training = doc.get("training").and_then(|t| t.as_table());
    if let Some(c) = training.and_then(|t| t.get("criterion")) {
        return c.as_float().or_else(|| c.as_integer().map(|i| i as f64));
    }
    let task = doc
        .get("environment")
        .and_then(|e| e.get("task"))
        .and_then(|t| t.as_str())
        .unwrap_or("e1");
    Some(if task == "e2" { 0.80 } else { 0.98 })
}

/// Writes `RUN_DIR/curves.svg` (see [`armgym_report::curves_svg`]) and returns its path.
///
/// # Errors
/// [`InputError`] naming `progress.csv` when it cannot be read or has no rows; drawing and
/// write errors.
pub fn write_curves(run_dir: &Path) -> anyhow::Result<PathBuf> {
    let svg = armgym_report::curves_svg(run_dir, run_criterion(run_dir)).map_err(|e| {
        if e.is_input() {
            anyhow::Error::from(InputError(e.to_string()))
        } else {
            e.into()
        }
    })?;
    let path = run_dir.join("curves.svg");
    crate::files::write_atomic(&path, svg.as_bytes())?;
    Ok(path)
}

/// Arguments of `armgym plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// A run directory written by `armgym train` (reads progress.csv, eval.csv, config.toml).
    pub run_dir: PathBuf,
}

/// Runs `armgym plot`: writes the curves and prints `{"curves": PATH}`.
pub fn run(args: &PlotArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if !args.run_dir.is_dir() {
        return Err(InputError(format!(
            "RUN_DIR {}: not a directory",
            args.run_dir.display()
        ))
        .into());
    }
    let path = write_curves(&args.run_dir)?;
    let json = serde_json::json!({ "curves": path.display().to_string() });
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    Ok(())
}
