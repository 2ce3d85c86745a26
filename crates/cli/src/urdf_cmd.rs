//! `armgym urdf`: the URDF of a robot, generated from its DH table and collision boxes.

use crate::error::InputError;
use armgym_collision::CollisionModel;
use std::io::Write;
use std::path::{Path, PathBuf};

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
        Some(path) => write_atomic(path, &text),
        None => Ok(out.write_all(text.as_bytes())?),
    }
}

/// Writes `text` to `path` through a temporary file in the same directory and a rename, so a
/// reader (a simulator watching the file) never sees a half-written URDF.
fn write_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "robot.urdf".into());
    let tmp = dir.join(format!(".{name}.tmp.{}", std::process::id()));
    let written = std::fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(text.as_bytes())?;
        f.sync_all()
    });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow::anyhow!("{}: cannot write: {e}", tmp.display()));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::anyhow!("{}: cannot write: {e}", path.display())
    })
}
