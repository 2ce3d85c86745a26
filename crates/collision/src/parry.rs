//! The conversion layer to parry3d (glam, f32): the only place this crate touches parry's
//! types. Used as the general reference for the specialised box tests and for queries they do
//! not answer (distance between boxes).

use crate::Obb;
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::shape::{Ball, Cuboid};

/// A vector as parry's (f32).
pub fn to_parry_vector(v: &nalgebra::Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A box as parry's pose and cuboid (f32; the rotation re-normalised after the cast).
pub fn to_parry_box(b: &Obb) -> (Pose, Cuboid) {
    let m = b.axes;
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
    let quat = Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize();
    (
        Pose::from_parts(to_parry_vector(&b.center), quat),
        Cuboid::new(to_parry_vector(&b.half)),
    )
}

/// Whether two boxes intersect, by parry's general query.
pub fn parry_intersects(a: &Obb, b: &Obb) -> bool {
    let (pa, ca) = to_parry_box(a);
    let (pb, cb) = to_parry_box(b);
    parry3d::query::intersection_test(&pa, &ca, &pb, &cb)
        .map(|r| r.intersecting)
        .unwrap_or(false)
}

/// Distance between two boxes by parry (0 when they overlap), in f32 precision.
pub fn parry_distance(a: &Obb, b: &Obb) -> f64 {
    let (pa, ca) = to_parry_box(a);
    let (pb, cb) = to_parry_box(b);
    parry3d::query::distance(&pa, &ca, &pb, &cb)
        .map(|r| f64::from(r.distance))
        .unwrap_or(f64::NAN)
}

/// Whether a box and a ball intersect, by parry.
pub fn parry_ball_intersects(a: &Obb, center: &nalgebra::Vector3<f64>, radius: f64) -> bool {
    let (pa, ca) = to_parry_box(a);
    let pb = Pose::from_translation(to_parry_vector(center));
    parry3d::query::intersection_test(&pa, &ca, &pb, &Ball::new(radius as f32))
        .map(|r| r.intersecting)
        .unwrap_or(false)
}
