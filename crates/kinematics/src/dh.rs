//! Denavit–Hartenberg conventions: the link matrices and conversion between the two forms.

use crate::{Joint, JointKind, KinematicsError, Pose, PrismaticAxis, Robot};
use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3};

/// Which DH form a table is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// `A = Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α)` (SPEC Eq. 3.16).
    Standard,
    /// Craig's form `A = Rot_x(α_{i−1})·Trans_x(a_{i−1})·Rot_z(θ_i)·Trans_z(d_i)` (Eq. 3.17);
    /// row i holds a_{i−1} and α_{i−1}.
    Modified,
}

/// DH parameters of one row, `(θ, a, d, α)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// θ [rad].
    pub theta: f64,
    /// a [m].
    pub a: f64,
    /// d [m].
    pub d: f64,
    /// α [rad].
    pub alpha: f64,
}

/// The standard DH matrix (Eq. 3.16), written out entry by entry as in the thesis.
pub fn standard_matrix(theta: f64, a: f64, d: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The modified (Craig) DH matrix (Eq. 3.17), written out entry by entry as in the thesis.
pub fn modified_matrix(theta: f64, a: f64, d: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st,
        0.0,
        a,
        st * ca,
        ct * ca,
        -sa,
        -sa * d,
        st * sa,
        ct * sa,
        ca,
        ca * d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// `Rot_x(α)` with exact zeros and ones, so that the fast chain can recognise it.
pub(crate) fn rot_x(alpha: f64) -> Pose {
    let (s, c) = alpha.sin_cos();
    let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_matrix_unchecked(m),
    )
}

/// `Rot_z(θ)` with exact zeros and ones.
pub(crate) fn rot_z(theta: f64) -> Pose {
    let (s, c) = theta.sin_cos();
    let m = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_matrix_unchecked(m),
    )
}

pub(crate) fn trans(x: f64, y: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, y, z), Rotation3::identity())
}

/// Whether an x-prismatic joint can move between rows: its translation must commute with the
/// row's rotation about z, which holds for θ = 0 exactly.
fn check_x_prismatic(i: usize, j: &Joint) -> Result<(), KinematicsError> {
    if j.kind == JointKind::Prismatic && j.axis == PrismaticAxis::X && j.theta != 0.0 {
        return Err(KinematicsError::Conversion {
            joint: i,
            reason: "a prismatic joint along x converts only with θ offset 0".into(),
        });
    }
    Ok(())
}

/// The same robot in modified DH form; poses of the end-effector are unchanged.
///
/// Row i of the modified table takes θ_i, d_i of standard row i and a, α of standard row i−1
/// (zero for the first row); the last standard row's `Tx(a_n)·Rx(α_n)` moves into the tool.
/// A robot already in modified form is returned as is.
///
/// # Errors
/// [`KinematicsError::Conversion`] for a prismatic joint along x with a non-zero θ offset,
/// whose translation would not stay attached to its own row.
pub fn to_modified(robot: &Robot) -> Result<Robot, KinematicsError> {
    if robot.convention() == Convention::Modified {
        return Ok(robot.clone());
    }
    let src = robot.joints();
    let mut joints = Vec::with_capacity(src.len());
    for (i, j) in src.iter().enumerate() {
        check_x_prismatic(i, j)?;
        let (a, alpha) = if i == 0 {
            (0.0, 0.0)
        } else {
            (src[i - 1].a, src[i - 1].alpha)
        };
        joints.push(Joint { a, alpha, ..*j });
    }
    let last = src[src.len() - 1];
    let tool = trans(last.a, 0.0, 0.0) * rot_x(last.alpha) * robot.tool();
    let mut out = Robot::new(
        robot.name(),
        Convention::Modified,
        joints,
        *robot.base(),
        tool,
    )?;
    out.copy_homes(robot);
    Ok(out)
}

/// The same robot in standard DH form; poses of the end-effector are unchanged.
///
/// Standard row i takes θ_i, d_i of modified row i and a, α of modified row i+1 (zero for the
/// last row); the first modified row's `Rx(α_0)·Tx(a_0)` moves into the base.
/// A robot already in standard form is returned as is.
///
/// # Errors
/// As [`to_modified`].
pub fn to_standard(robot: &Robot) -> Result<Robot, KinematicsError> {
    if robot.convention() == Convention::Standard {
        return Ok(robot.clone());
    }
    let src = robot.joints();
    let n = src.len();
    let mut joints = Vec::with_capacity(n);
    for (i, j) in src.iter().enumerate() {
        check_x_prismatic(i, j)?;
        let (a, alpha) = if i + 1 < n {
            (src[i + 1].a, src[i + 1].alpha)
        } else {
            (0.0, 0.0)
        };
        joints.push(Joint { a, alpha, ..*j });
    }
    let base = robot.base() * rot_x(src[0].alpha) * trans(src[0].a, 0.0, 0.0);
    let mut out = Robot::new(
        robot.name(),
        Convention::Standard,
        joints,
        base,
        *robot.tool(),
    )?;
    out.copy_homes(robot);
    Ok(out)
}
