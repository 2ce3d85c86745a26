//! `armgym check`: self-collision, obstacle and singularity flags per configuration.

use crate::csv;
use crate::error::{load_robot_and_model, InputError};
use armgym_collision::{
    check_configuration, CollisionScratch, InformedIkOptions, Obstacles, THESIS_SINGULAR_THRESHOLD,
};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// Robot file (TOML) with its collision model.
    pub robot: PathBuf,
    /// Joint configurations: CSV with header `q1,…,qn`.
    #[arg(long, value_name = "Q.csv")]
    pub input: PathBuf,
    /// Obstacle file (TOML, `[[obstacles]]` of kind "box" or "sphere"); none by default.
    #[arg(long, value_name = "FILE")]
    pub obstacles: Option<PathBuf>,
    /// Singular when the smallest singular value of J is below this (the thesis: 1e-10).
    #[arg(long, default_value_t = THESIS_SINGULAR_THRESHOLD)]
    pub singular_threshold: f64,
}

/// Prints `self_collision,obstacle,singular` (0/1) per input row: self-collision on the
/// model's pair list, any collider touching an obstacle, J's smallest singular value below
/// the threshold.
pub fn run(args: &CheckArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let (robot, model) = load_robot_and_model(&args.robot)?;
    if !(args.singular_threshold.is_finite() && args.singular_threshold >= 0.0) {
        return Err(InputError(format!(
            "--singular-threshold: expected a finite number >= 0, got {}",
            args.singular_threshold
        ))
        .into());
    }
    let obstacles = match &args.obstacles {
        Some(p) => Obstacles::load(p).map_err(|e| InputError(e.to_string()))?,
        None => Obstacles::default(),
    };
    let table = csv::read_joints(&args.input, &robot)?;
    let opts = InformedIkOptions {
        singular_threshold: args.singular_threshold,
        ..InformedIkOptions::default()
    };
    let mut scratch = CollisionScratch::default();
    csv::write_header(
        out,
        &[
            "self_collision".into(),
            "obstacle".into(),
            "singular".into(),
        ],
    )?;
    for row in &table.rows {
        let c = check_configuration(&robot, &model, &obstacles, &row.values, &opts, &mut scratch)
            .map_err(|e| table.row_error(row, e))?;
        writeln!(
            out,
            "{},{},{}",
            u8::from(c.self_collision.is_some()),
            u8::from(c.obstacle.is_some()),
            u8::from(c.singular)
        )?;
    }
    Ok(())
}
