//! `armgym urdf export|import`: a robot file's URDF (from its DH table and collision boxes),
//! and a robot file from a URDF serial chain. `armgym urdf ROBOT.toml` (no subcommand) is the
//! older spelling of `export` and still works.

use crate::error::InputError;
use armgym_collision::CollisionModel;
use armgym_kinematics::robot_file_text;
use armgym_kinematics::urdf::{import_urdf_file, ImportOptions, IMPORT_TOLERANCE};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym urdf`: a subcommand, or a robot file to export (the older form).
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct UrdfArgs {
    #[command(subcommand)]
    pub command: Option<UrdfCommand>,
    /// Robot file (TOML) to export, as `armgym urdf export ROBOT.toml` does.
    pub robot: Option<PathBuf>,
    /// Write the URDF to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `armgym urdf …` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum UrdfCommand {
    /// URDF of a robot from its DH table, with its collision boxes (stdout or --out FILE).
    Export(ExportArgs),
    /// Robot file (TOML) from a URDF serial chain: one exact modified-DH row per joint, base and
    /// tool frames, the URDF's limits (stdout, or --out FILE with a JSON summary on stdout).
    Import(ImportArgs),
}

/// Arguments of `armgym urdf export`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// Robot file (TOML, e.g. robots/ur3.toml); its `[[colliders]]` become the links' collision
    /// and visual boxes (generated ones when it has none).
    pub robot: PathBuf,
    /// Write the URDF to this file (through a temporary file and a rename) instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Arguments of `armgym urdf import`.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// URDF file (plain URDF; run xacro on .xacro files first).
    pub urdf: PathBuf,
    /// First link of the chain (default: the URDF's root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Last link of the chain; the end-effector frame (default: the end of the only branch
    /// below the base; needed when the tree branches, e.g. at a gripper's fingers).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// The robot's `name` (default: the URDF's robot name).
    #[arg(long)]
    pub name: Option<String>,
    /// Write the robot file here (through a temporary file and a rename) and print a JSON
    /// summary, instead of printing the robot file.
    #[arg(long, value_name = "ROBOT.toml")]
    pub out: Option<PathBuf>,
}

/// Runs `armgym urdf`.
pub fn run(args: &UrdfArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    match (&args.command, &args.robot) {
        (Some(UrdfCommand::Export(e)), _) => export(&e.robot, e.out.as_ref(), out),
        (Some(UrdfCommand::Import(i)), _) => import(i, out),
        (None, Some(robot)) => export(robot, args.out.as_ref(), out),
        (None, None) => Err(InputError(
            "armgym urdf: expected `export ROBOT.toml`, `import ROBOT.urdf` or a robot file \
             (see `armgym urdf --help`)"
                .into(),
        )
        .into()),
    }
}

/// Prints (or writes to `out_file`) the URDF of [`armgym_collision::urdf::urdf`]: links
/// `base_link`, `link1`..`linkN`, `ee_link`; joint values and limits as armgym's; FK through it
/// equal to armgym's (with `base_link` placed at the robot's base).
fn export(
    robot: &std::path::Path,
    out_file: Option<&PathBuf>,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let (robot, model) = CollisionModel::load(robot).map_err(|e| InputError(e.to_string()))?;
    let text = armgym_collision::urdf::urdf(&robot, &model);
    match out_file {
        // A reader (a simulator watching the file) never sees a half-written URDF.
        Some(path) => Ok(crate::files::write_atomic(path, text.as_bytes())?),
        None => Ok(out.write_all(text.as_bytes())?),
    }
}

/// Imports the chain ([`armgym_kinematics::urdf::import_urdf`]) and prints or writes its robot
/// file, with the provenance in `source` and each joint's URDF name in a comment.
fn import(args: &ImportArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let opts = ImportOptions {
        base: args.base.clone(),
        tip: args.tip.clone(),
    };
    let imported = import_urdf_file(&args.urdf, &opts).map_err(|e| InputError(e.to_string()))?;
    let chain = &imported.chain;
    let mut robot = imported.robot.clone();
    if let Some(name) = &args.name {
        if name.trim().is_empty() {
            return Err(InputError("--name: expected a non-empty name".into()).into());
        }
        robot = armgym_kinematics::Robot::new(
            name,
            robot.convention(),
            robot.joints().to_vec(),
            *robot.base(),
            *robot.tool(),
        )?;
    }
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    let fixed = if chain.fixed.is_empty() {
        "none".to_string()
    } else {
        chain.fixed.join(", ")
    };
    let source = format!(
        "Imported by `armgym urdf import` from {file}:\nthe chain from link `{base}` to link \
         `{tip}`: {n} moving joints (each row's comment names its URDF joint);\nfixed joints \
         folded in: {fixed}.\nEach joint is one \
         modified-DH row computed exactly from the URDF's <origin> and <axis>;\nbase and tool \
         frames hold the rest. FK equals the URDF's to {err:.1e} m (largest difference on 64\n\
         seeded random configurations within the limits; the import refuses above {tol:e}).\n\
         Limits: the URDF's <limit lower upper>. The import writes no homes, tasks or colliders: \
         see README,\n\"Bring your own arm\".",
        file = args.urdf.display(),
        base = chain.base,
        tip = chain.tip,
        n = names.len(),
        err = imported.max_fk_error,
        tol = IMPORT_TOLERANCE,
    );
    let notes: Vec<String> = chain
        .joints
        .iter()
        .map(|j| {
            let kind = match j.kind {
                armgym_kinematics::JointKind::Revolute => "revolute",
                armgym_kinematics::JointKind::Prismatic => "prismatic",
            };
            format!(
                "URDF joint `{}` ({kind}, axis [{}, {}, {}])",
                j.name, j.axis.x, j.axis.y, j.axis.z
            )
        })
        .collect();
    let text = robot_file_text(&robot, &source, &notes);
    match &args.out {
        Some(path) => {
            crate::files::write_atomic(path, text.as_bytes())?;
            let summary = json!({
                "urdf": args.urdf.display().to_string(),
                "robot_file": path.display().to_string(),
                "name": robot.name(),
                "base_link": chain.base,
                "tip_link": chain.tip,
                "joints": names,
                "fixed_joints": chain.fixed,
                "dof": robot.dof(),
                "prismatic": robot
                    .joints()
                    .iter()
                    .filter(|j| j.kind == armgym_kinematics::JointKind::Prismatic)
                    .count(),
                "convention": "modified",
                "max_fk_error": imported.max_fk_error,
            });
            writeln!(out, "{}", serde_json::to_string(&summary)?)?;
            Ok(())
        }
        None => Ok(out.write_all(text.as_bytes())?),
    }
}
