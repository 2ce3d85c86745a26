//! Spherical linear interpolation (SLERP) of orientations, thesis Eq. 4.5:
//! `SLERP(Q0, Q1; t) = (Q1·Q0⁻¹)^t·Q0`.

use nalgebra::{Quaternion, UnitQuaternion};

use crate::lerp::clamp01;

/// Below this angle between the two quaternions (as 4-vectors, radians)
/// [`slerp`] uses normalised linear interpolation: `sin θ` is then too small
/// to divide by accurately, and the chord and the arc agree to well below
/// `f64` precision of the result.
pub const SLERP_NLERP_THRESHOLD: f64 = 1e-6;

/// Interpolates between two orientations along the shortest great arc at
/// constant angular speed.
///
/// * `t` is clamped to `[0, 1]`; `t = 0` returns `q0` and `t = 1` returns `q1`
///   exactly (the very values passed in, even when `q1` had to be negated
///   internally to take the shorter way).
/// * `q` and `−q` are the same rotation; if `q0·q1 < 0`, `q1` is negated so
///   that the path turns by at most π.
/// * When the quaternions are nearly parallel (angle below
///   [`SLERP_NLERP_THRESHOLD`]) the result is the normalised linear
///   interpolation, which is then equal to SLERP to rounding error.
/// * The result is re-normalised, so it has unit norm to rounding error.
/// * A NaN `t` or a non-finite quaternion component gives a quaternion of
///   NaN components (no panic).
pub fn slerp(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    let t = clamp01(t);
    if t.is_nan() {
        return nan_quaternion();
    }
    if t == 0.0 {
        return *q0;
    }
    if t == 1.0 {
        return *q1;
    }
    let a = q0.quaternion().coords;
    let mut b = q1.quaternion().coords;
    let dot = a.dot(&b);
    if !dot.is_finite() {
        return nan_quaternion();
    }
    if dot < 0.0 {
        b = -b;
    }
    // The angle from the chord length, which (unlike acos of the dot product)
    // stays accurate for nearly parallel quaternions.
    let theta = 2.0 * ((b - a).norm() / 2.0).clamp(0.0, 1.0).asin();
    let mixed = if theta < SLERP_NLERP_THRESHOLD {
        a * (1.0 - t) + b * t
    } else {
        let s = theta.sin();
        a * (((1.0 - t) * theta).sin() / s) + b * ((t * theta).sin() / s)
    };
    let n = mixed.norm();
    if !(n > 0.0 && n.is_finite()) {
        return nan_quaternion();
    }
    UnitQuaternion::new_unchecked(Quaternion::from(mixed / n))
}

/// The angle (radians, in `[0, π]`) of the rotation that takes `q0` to `q1`;
/// the total angle a [`slerp`] between them turns through. NaN for
/// non-finite input.
pub fn rotation_angle_between(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>) -> f64 {
    let a = q0.quaternion().coords;
    let b = q1.quaternion().coords;
    let d = (b - a).norm().min((b + a).norm());
    if d.is_nan() {
        return f64::NAN;
    }
    4.0 * (d / 2.0).clamp(0.0, 1.0).asin()
}

fn nan_quaternion() -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, f64::NAN, f64::NAN, f64::NAN))
}
