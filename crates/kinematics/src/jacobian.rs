//! The geometric Jacobian (SPEC Eq. 3.24).

use crate::{link_frames_into, Frames, JointKind, KinematicsError, Robot, MAX_JOINTS};
use nalgebra::SMatrix;

/// A 6 × [`MAX_JOINTS`] geometric Jacobian in the world frame: rows are linear velocity (3)
/// then angular velocity (3); only the first `n` columns (the robot's joints) are used, the
/// rest are zero.
pub type Jacobian = SMatrix<f64, 6, MAX_JOINTS>;

/// Geometric Jacobian of the end-effector (tool included) at `q`, in the world frame.
///
/// Revolute column `[z × (p_e − p_i); z]`, prismatic column `[u; 0]`, where `z`/`u` is the joint
/// axis (times the joint's direction) and `p_i` a point on it. Columns past the joint count are
/// zero.
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q.len()` differs from the robot's joint count.
#[inline]
pub fn jacobian(robot: &Robot, q: &[f64]) -> Result<Jacobian, KinematicsError> {
    let mut frames = Frames::new();
    link_frames_into(robot, q, &mut frames)?;
    Ok(jacobian_from_frames(robot, &frames))
}

/// The Jacobian from frames already computed by [`crate::link_frames`] (saves the FK when both
/// are needed, as in every IK iteration). `frames` must come from this robot.
#[inline]
pub fn jacobian_from_frames(robot: &Robot, frames: &Frames) -> Jacobian {
    let mut jac = Jacobian::zeros();
    let pe = frames.ee().translation.vector;
    for (i, ((j, link), f)) in robot
        .joints()
        .iter()
        .zip(&robot.links)
        .zip(frames.links())
        .enumerate()
    {
        let u = f.rotation * link.axis_local * link.direction;
        match j.kind {
            JointKind::Revolute => {
                let lin = u.cross(&(pe - f.translation.vector));
                jac.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
                jac.fixed_view_mut::<3, 1>(3, i).copy_from(&u);
            }
            JointKind::Prismatic => {
                jac.fixed_view_mut::<3, 1>(0, i).copy_from(&u);
            }
        }
    }
    jac
}
