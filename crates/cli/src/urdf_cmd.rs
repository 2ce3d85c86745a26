//! `armgym urdf`: the URDF of a robot, generated from its DH table and collision boxes.

use crate::error::InputError;
use armgym_collision::CollisionModel;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym urdf`.
#[derive(clap::Args, Debug)]
pub struct UrdfArgs {
    /// Robot file (TOML, e.g. robots/ur3.toml); its `[[colliders]]` become the links' collision
    /// and visual boxes (generated ones when it has none).
    pub robot: PathBuf,
    /// Write the URDF to this file (through a temporary file and a rename) instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Prints (or writes to `--out`) the URDF of [`armgym_collision::urdf::urdf`]: links
/// `base_link`, `link1`..`linkN`, `ee_link`; joint values and limits as armgym's; FK through it
/// equal to armgym's (with `base_link` placed at the robot's base).
pub fn run(args: &UrdfArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let (robot, model) =
        CollisionModel::load(&args.robot).map_err(|e| InputError(e.to_string()))?;
    let text = armgym_collision::urdf::urdf(&robot, &model);
    match &args.out {
        // A reader (a simulator watching the file) never sees a half-written URDF.
        Some(path) => Ok(crate::files::write_atomic(path, text.as_bytes())?),
        None => Ok(out.write_all(text.as_bytes())?),
    }
}
