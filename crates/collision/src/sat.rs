//! Separating-axis tests between boxes (Gottschalk et al. 1996; Ericson, *Real-Time Collision
//! Detection*, §4.4.1). Specialised for boxes, they are several times cheaper than a general
//! convex query and are checked against parry3d in the tests.

use crate::{Aabb, Obb};

/// Added to the absolute rotation terms so that near-parallel edge pairs, whose cross product
/// is close to zero, cannot fake a separation through rounding. It makes the test conservative
/// by at most about `1e-12 ×` the box sizes.
const PARALLEL_EPS: f64 = 1e-12;

/// Whether two oriented boxes overlap or touch: none of the 15 candidate axes (3 + 3 face
/// normals, 9 edge cross products) separates them. Boxes with zero edges are handled (they
/// are flat or degenerate boxes, not empty ones).
pub fn obb_intersects(a: &Obb, b: &Obb) -> bool {
    let ha = &a.half;
    let hb = &b.half;
    // B's axes and centre in A's frame.
    let r = a.axes.tr_mul(&b.axes);
    let t = a.axes.tr_mul(&(b.center - a.center));
    let abs_r = r.abs().add_scalar(PARALLEL_EPS);

    // A's face normals.
    for i in 0..3 {
        let rb = hb[0] * abs_r[(i, 0)] + hb[1] * abs_r[(i, 1)] + hb[2] * abs_r[(i, 2)];
        if t[i].abs() > ha[i] + rb {
            return false;
        }
    }
    // B's face normals.
    for j in 0..3 {
        let ra = ha[0] * abs_r[(0, j)] + ha[1] * abs_r[(1, j)] + ha[2] * abs_r[(2, j)];
        let tj = t[0] * r[(0, j)] + t[1] * r[(1, j)] + t[2] * r[(2, j)];
        if tj.abs() > ra + hb[j] {
            return false;
        }
    }
    // Edge cross products A_i × B_j.
    for i in 0..3 {
        let i1 = (i + 1) % 3;
        let i2 = (i + 2) % 3;
        for j in 0..3 {
            let j1 = (j + 1) % 3;
            let j2 = (j + 2) % 3;
            let ra = ha[i1] * abs_r[(i2, j)] + ha[i2] * abs_r[(i1, j)];
            let rb = hb[j1] * abs_r[(i, j2)] + hb[j2] * abs_r[(i, j1)];
            let tl = t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)];
            if tl.abs() > ra + rb {
                return false;
            }
        }
    }
    true
}

/// Whether an oriented box and a world-axis-aligned box overlap or touch. The AABB's face
/// normals are tested first: for boxes far apart (the common case for an obstacle) the
/// cheap interval test of the OBB's bounding box already separates them.
pub fn obb_aabb_intersects(a: &Obb, b: &Aabb) -> bool {
    if !a.aabb().intersects(b) {
        return false;
    }
    obb_intersects(a, &Obb::from_aabb(b))
}

/// Whether a ball (centre, radius) and an oriented box overlap or touch, exactly: the closest
/// point of the box lies within the radius.
pub fn obb_ball_intersects(a: &Obb, center: &nalgebra::Vector3<f64>, radius: f64) -> bool {
    (a.closest_point(center) - center).norm_squared() <= radius * radius
}
