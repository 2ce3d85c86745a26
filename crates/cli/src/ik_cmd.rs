//! `armgym ik`: numerical inverse kinematics of poses read from a CSV file.

use crate::csv::{self, Row, Table};
use crate::error::{load_robot_file, InputError};
use armgym_kinematics::{ik, IkMethod, IkOptions, JointVector, Pose, Robot};
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use std::io::Write;
use std::path::PathBuf;

/// Update rule, as named on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Levenberg–Marquardt with Sugihara's damping (the thesis's solver).
    Lm,
    /// Newton–Raphson with the pseudo-inverse.
    Nr,
    /// Gauss–Newton on the normal equations.
    Gn,
    /// Jacobian transpose with Buss's step length.
    Jt,
}

impl From<Method> for IkMethod {
    fn from(m: Method) -> Self {
        match m {
            Method::Lm => IkMethod::LevenbergMarquardt,
            Method::Nr => IkMethod::NewtonRaphson,
            Method::Gn => IkMethod::GaussNewton,
            Method::Jt => IkMethod::JacobianTranspose,
        }
    }
}

/// Arguments of `armgym ik`.
#[derive(clap::Args, Debug)]
pub struct IkArgs {
    /// Robot file (TOML, e.g. robots/ur3.toml).
    pub robot: PathBuf,
    /// Target poses: CSV with header `x,y,z,qw,qx,qy,qz` (world frame, metres; quaternion
    /// w first, normalised here, so it need not be exactly unit; a zero quaternion is an error).
    #[arg(long, value_name = "POSES.csv")]
    pub input: PathBuf,
    /// Start configurations: CSV with header `q1,…,qn`, either one row per pose or a single
    /// row used for every pose. Values must lie within the joint limits.
    #[arg(long, value_name = "Q.csv")]
    pub start: PathBuf,
    /// Update rule.
    #[arg(long, value_enum, default_value_t = Method::Lm)]
    pub method: Method,
    /// Solve for position only (orientation weights 0).
    #[arg(long)]
    pub position_only: bool,
    /// Most updates per waypoint.
    #[arg(long, default_value_t = 100)]
    pub max_iterations: usize,
    /// Converged when E = ½·eᵀ·W·e is strictly below this.
    #[arg(long, default_value = "1e-30")]
    pub tolerance: f64,
    /// Intermediate waypoints including the start pose (1 goes straight to the target; the
    /// thesis's environment uses 5).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub waypoints: u64,
    /// Warm-start each pose from the previous pose's solution (converged or not, as the
    /// thesis's trajectory tests do); the start file must then hold a single row, the start of
    /// the first pose.
    #[arg(long)]
    pub chain: bool,
}

/// Pose of one `x,y,z,qw,qx,qy,qz` row, the quaternion normalised.
fn pose_of_row(table: &Table, row: &Row) -> Result<Pose, InputError> {
    let v = &row.values;
    let q = Quaternion::new(v[3], v[4], v[5], v[6]);
    let norm = q.norm();
    // Below ~1e-9 the direction of the quaternion is mostly rounding noise: refuse rather than
    // normalise garbage into an arbitrary rotation. (Huge components can overflow the norm.)
    if !norm.is_finite() || norm <= 1e-9 {
        return Err(table.row_error(
            row,
            format!(
                "quaternion (qw,qx,qy,qz) = ({}, {}, {}, {}) has norm {norm}, cannot be \
                 normalised to a rotation",
                v[3], v[4], v[5], v[6]
            ),
        ));
    }
    let rot = UnitQuaternion::new_normalize(q).to_rotation_matrix();
    Ok(Pose::from_parts(Translation3::new(v[0], v[1], v[2]), rot))
}

/// A start row as a joint vector, checked against the joint limits (the solver keeps a joint
/// that would leave its range at its last valid value, so a start outside the range would
/// freeze that joint).
fn start_of_row(robot: &Robot, table: &Table, row: &Row) -> Result<JointVector, InputError> {
    for (i, (&v, j)) in row.values.iter().zip(robot.joints()).enumerate() {
        if !j.within_limits(v) {
            return Err(table.row_error(
                row,
                format!(
                    "q{} = {v} is outside the joint limits [{}, {}]",
                    i + 1,
                    j.limits[0],
                    j.limits[1]
                ),
            ));
        }
    }
    JointVector::from_slice(&row.values)
        .ok_or_else(|| table.row_error(row, "too many joint values"))
}

/// Prints `ok,iterations,error,q1,…,qn` per pose: ok 1/0 (converged), updates applied, final
/// E, and the configuration reached (also when not converged: the best the solver found).
pub fn run(args: &IkArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let robot = load_robot_file(&args.robot)?;
    if !args.tolerance.is_finite() || args.tolerance < 0.0 {
        return Err(InputError(format!(
            "--tolerance: expected a finite number >= 0, got {}",
            args.tolerance
        ))
        .into());
    }
    let poses = csv::read(&args.input, &csv::pose_header())?;
    let starts = csv::read_joints(&args.start, &robot)?;
    let targets = poses
        .rows
        .iter()
        .map(|r| pose_of_row(&poses, r))
        .collect::<Result<Vec<_>, _>>()?;
    let q0s = starts
        .rows
        .iter()
        .map(|r| start_of_row(&robot, &starts, r))
        .collect::<Result<Vec<_>, _>>()?;
    let n_poses = targets.len();
    let single = q0s.len() == 1;
    if args.chain && !single {
        return Err(InputError(format!(
            "{}: --chain takes a single start row, the file has {}",
            args.start.display(),
            q0s.len()
        ))
        .into());
    }
    if !single && q0s.len() != n_poses {
        return Err(InputError(format!(
            "{}: has {} start configurations but {} has {} poses: give one start row per pose \
             or a single row for all",
            args.start.display(),
            q0s.len(),
            args.input.display(),
            n_poses
        ))
        .into());
    }
    let mut opts = IkOptions {
        method: args.method.into(),
        max_iterations: args.max_iterations,
        tolerance: args.tolerance,
        waypoints: usize::try_from(args.waypoints).unwrap_or(usize::MAX),
        ..IkOptions::default()
    };
    if args.position_only {
        opts = opts.position_only();
    }

    let mut header = vec!["ok".to_string(), "iterations".into(), "error".into()];
    header.extend(csv::joint_header(robot.dof()));
    csv::write_header(out, &header)?;
    let mut previous: Option<JointVector> = None;
    for (k, target) in targets.iter().enumerate() {
        let q0 = match (args.chain, previous, single) {
            (true, Some(p), _) => p,
            (_, _, true) => q0s[0],
            _ => q0s[k],
        };
        let r = ik(&robot, target, &q0, &opts).map_err(|e| poses.row_error(&poses.rows[k], e))?;
        previous = Some(r.q);
        csv::write_row(
            out,
            &[
                if r.converged { "1" } else { "0" }.to_string(),
                r.iterations.to_string(),
            ],
            &std::iter::once(r.error)
                .chain(r.q.iter().copied())
                .collect::<Vec<_>>(),
        )?;
    }
    Ok(())
}
