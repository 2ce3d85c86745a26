//! Poses, roll–pitch–yaw angles, quaternions and the pose error vector.

use nalgebra::{
    IsometryMatrix3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

/// A rigid transform (rotation matrix + translation), f64. Products compose frames:
/// `a * b` is `b` expressed in the frame of `a`.
pub type Pose = IsometryMatrix3<f64>;

/// Pose from a translation [m] and roll, pitch, yaw [rad] with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
pub fn pose_from_rpy(translation: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(translation[0], translation[1], translation[2]),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Roll, pitch, yaw of a rotation, the inverse of [`pose_from_rpy`]'s convention, stable at
/// and near pitch ±π/2: yaw is taken from the first column, the yaw rotation is removed, and
/// roll and pitch are read from what is left — so `pose_from_rpy` of the result reproduces
/// `r` to rounding everywhere (at exact gimbal lock, where only yaw ± roll is defined, yaw is
/// `atan2(R₁₀, R₀₀)` of the rounded first column, or 0 when that column is ±z).
pub fn rpy_from_rotation(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let yaw = if m[(0, 0)] == 0.0 && m[(1, 0)] == 0.0 {
        0.0
    } else {
        m[(1, 0)].atan2(m[(0, 0)])
    };
    let (sy, cy) = yaw.sin_cos();
    // Rz(yaw)ᵀ·R = Ry(pitch)·Rx(roll) = [[cp, sp·sr, sp·cr], [0, cr, −sr], [−sp, cp·sr, cp·cr]].
    let m00 = cy * m[(0, 0)] + sy * m[(1, 0)];
    let m11 = cy * m[(1, 1)] - sy * m[(0, 1)];
    let m12 = cy * m[(1, 2)] - sy * m[(0, 2)];
    [(-m12).atan2(m11), (-m[(2, 0)]).atan2(m00), yaw]
}

/// Unit quaternion `[w, x, y, z]` of a pose's rotation, with the sign chosen so that `w ≥ 0`.
pub fn quaternion_wxyz(pose: &Pose) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// Angle-axis (Euler) vector `α(R)` of a rotation matrix as Sugihara defines it for IK, exact
/// also near a half turn.
///
/// With `l = (R₂₁ − R₁₂, R₀₂ − R₂₀, R₁₀ − R₀₁)`: if `|l|` is not tiny, `atan2(|l|, tr R − 1)·l/|l|`;
/// otherwise the rotation is the identity (zero vector) or a half turn, for which
/// `(π/2)·(diag R + 1)` is returned (thesis code, SPEC Eq. 5.1).
#[inline]
pub fn angle_axis(r: &Matrix3<f64>) -> Vector3<f64> {
    let l = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let ln = l.norm();
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    if ln > f64::EPSILON {
        l * (ln.atan2(tr - 1.0) / ln)
    } else if tr > 0.0 {
        Vector3::zeros()
    } else {
        Vector3::new(r[(0, 0)] + 1.0, r[(1, 1)] + 1.0, r[(2, 2)] + 1.0)
            * std::f64::consts::FRAC_PI_2
    }
}

/// The IK error vector `v_e = [p_d − p ; α(R_d·Rᵀ)]` (SPEC Eq. 5.1), target first.
#[inline]
pub fn pose_error(target: &Pose, current: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = target.rotation.matrix() * current.rotation.matrix().transpose();
    let w = angle_axis(&dr);
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}
