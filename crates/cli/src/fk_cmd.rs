//! `armgym fk`: forward kinematics of configurations read from a CSV file.

use crate::csv;
use crate::error::load_robot_file;
use armgym_kinematics::{fk, quaternion_wxyz};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym fk`.
#[derive(clap::Args, Debug)]
pub struct FkArgs {
    /// Robot file (TOML, e.g. robots/ur3.toml).
    pub robot: PathBuf,
    /// Joint configurations: CSV with header `q1,…,qn` (n = the robot's joint count), one
    /// configuration per row, radians for revolute and metres for prismatic joints. Values
    /// outside the joint limits are evaluated as given.
    #[arg(long, value_name = "Q.csv")]
    pub input: PathBuf,
}

/// Prints `x,y,z,qw,qx,qy,qz` (world frame, tool included, metres, unit quaternion with
/// `qw ≥ 0`) for every input row, on the library's fast FK path.
pub fn run(args: &FkArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let robot = load_robot_file(&args.robot)?;
    let table = csv::read_joints(&args.input, &robot)?;
    csv::write_header(out, &csv::pose_header())?;
    for row in &table.rows {
        // The reader already checked the column count, so this cannot fail; map it anyway
        // rather than unwrap, in case the library grows other errors.
        let pose = fk(&robot, &row.values).map_err(|e| table.row_error(row, e))?;
        let t = pose.translation.vector;
        let q = quaternion_wxyz(&pose);
        csv::write_row(out, &[], &[t.x, t.y, t.z, q[0], q[1], q[2], q[3]])?;
    }
    Ok(())
}
