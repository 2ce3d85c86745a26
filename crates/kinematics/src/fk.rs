//! Forward kinematics: the fast path (end-effector alone or every link frame) and the plain
//! product of DH matrices that serves as the reference.

use crate::robot::Var;
use crate::sincos::sin_cos_array;
use crate::{
    modified_matrix, standard_matrix, Convention, KinematicsError, Pose, Robot, MAX_JOINTS,
};
use nalgebra::{Matrix4, Rotation3, Translation3};

/// Every link frame of one configuration, in the world frame, plus the end-effector.
///
/// Link frame `i` (0-based) is the frame that moves with joint `i` and has its z axis (x for a
/// prismatic joint along x in modified form) on that joint's axis — the
/// modified-DH frame of the joint, whatever form the robot's table is written in. Colliders and
/// the Jacobian are placed by these frames.
///
/// It is a plain value of fixed size (no heap). To avoid initialising and copying it on every
/// call in a loop, keep one and refill it with [`link_frames_into`].
#[derive(Clone, Copy, Debug)]
pub struct Frames {
    frames: [Pose; MAX_JOINTS],
    ee: Pose,
    n: usize,
}

impl Default for Frames {
    fn default() -> Self {
        Frames::new()
    }
}

impl Frames {
    /// An empty set (length 0), to be filled by [`link_frames_into`].
    pub fn new() -> Frames {
        Frames {
            frames: [Pose::identity(); MAX_JOINTS],
            ee: Pose::identity(),
            n: 0,
        }
    }
    /// Number of link frames (the robot's joint count).
    pub fn len(&self) -> usize {
        self.n
    }
    /// Whether there are no frames (never true for a valid robot).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// The link frames, base to tip.
    pub fn links(&self) -> &[Pose] {
        &self.frames[..self.n]
    }
    /// End-effector pose (the last frame times the tool).
    pub fn ee(&self) -> &Pose {
        &self.ee
    }
}

/// Sines and cosines of every revolute joint's angle (offset + direction·q), in one
/// branch-free pass; entries of prismatic joints and padding are unused.
#[inline(always)]
fn joint_trig(robot: &Robot, q: &[f64]) -> ([f64; MAX_JOINTS], [f64; MAX_JOINTS]) {
    let mut angles = [0.0; MAX_JOINTS];
    for ((a, link), &qi) in angles.iter_mut().zip(&robot.links).zip(q) {
        *a = link.offset + link.direction * qi;
    }
    sin_cos_array(&angles)
}

/// `f ← f · V(value)` in place, the one joint-dependent factor of a link; `(s, c)` are the
/// sine and cosine of the joint angle for `RotZ`.
#[inline(always)]
fn apply_var(f: &mut Pose, var: Var, value: f64, s: f64, c: f64) {
    match var {
        Var::RotZ => {
            let m = f.rotation.matrix_mut_unchecked();
            for r in 0..3 {
                let x = m[(r, 0)];
                let y = m[(r, 1)];
                m[(r, 0)] = c * x + s * y;
                m[(r, 1)] = c * y - s * x;
            }
        }
        Var::TransZ => {
            let z = f.rotation.matrix().column(2).into_owned();
            f.translation.vector += z * value;
        }
        Var::TransX => {
            let x = f.rotation.matrix().column(0).into_owned();
            f.translation.vector += x * value;
        }
    }
}

/// End-effector pose of configuration `q` (world frame, tool included), on the fast path:
/// one `sin_cos` and one rigid product per joint, no allocation.
///
/// Values outside the limits are evaluated as given (limits are the IK's business); NaN in `q`
/// gives a NaN pose.
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q.len()` differs from the robot's joint count.
#[inline]
pub fn fk(robot: &Robot, q: &[f64]) -> Result<Pose, KinematicsError> {
    robot.check_len(q)?;
    let (s, c) = joint_trig(robot, q);
    let mut f = robot.g[0];
    for (i, ((link, k), &qi)) in robot.links.iter().zip(&robot.k).zip(q).enumerate() {
        apply_var(&mut f, link.var, link.direction * qi, s[i], c[i]);
        k.apply(&mut f);
    }
    Ok(f)
}

/// Every link frame and the end-effector pose of configuration `q` (see [`Frames`]), on the
/// fast path. NaN in `q` gives NaN frames.
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q.len()` differs from the robot's joint count.
#[inline]
pub fn link_frames(robot: &Robot, q: &[f64]) -> Result<Frames, KinematicsError> {
    let mut out = Frames::new();
    link_frames_into(robot, q, &mut out)?;
    Ok(out)
}

/// [`link_frames`] into an existing [`Frames`], overwriting it: the allocation- and copy-free
/// form for loops (IK iterations, collision checks).
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q.len()` differs from the robot's joint count; `out`
/// is then left unchanged.
#[inline]
pub fn link_frames_into(robot: &Robot, q: &[f64], out: &mut Frames) -> Result<(), KinematicsError> {
    robot.check_len(q)?;
    out.n = q.len();
    let (s, c) = joint_trig(robot, q);
    let mut f = robot.g[0];
    for (i, ((link, g), &qi)) in robot.links.iter().zip(&robot.g_fast).zip(q).enumerate() {
        apply_var(&mut f, link.var, link.direction * qi, s[i], c[i]);
        if link.mid_z_only {
            let z = f.rotation.matrix().column(2).into_owned();
            f.translation.vector += z * link.mid_d;
        } else {
            f *= link.mid;
        }
        out.frames[i] = f;
        g.apply(&mut f);
    }
    out.ee = f;
    Ok(())
}

/// End-effector pose as the plain product `base · A_1 ⋯ A_n · tool` of 4×4 DH matrices in the
/// robot's own convention (Eq. 3.16 or 3.17). Slower than [`fk`]; it is the reference the fast
/// path is tested against and the "standard"/"modified" rows of the benchmark.
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q.len()` differs from the robot's joint count.
pub fn fk_dh(robot: &Robot, q: &[f64]) -> Result<Pose, KinematicsError> {
    robot.check_len(q)?;
    let mut t: Matrix4<f64> = robot.base().to_homogeneous();
    for (j, &qi) in robot.joints().iter().zip(q) {
        let (theta, a, d, alpha) = j.effective(qi);
        t *= match robot.convention() {
            Convention::Standard => standard_matrix(theta, a, d, alpha),
            Convention::Modified => modified_matrix(theta, a, d, alpha),
        };
    }
    t *= robot.tool().to_homogeneous();
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    Ok(Pose::from_parts(
        Translation3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
        Rotation3::from_matrix_unchecked(r),
    ))
}
