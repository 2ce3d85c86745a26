//! Colliders generated from the DH geometry, so that an arm whose robot file has no
//! `[[colliders]]` is still checked.

use crate::{Collider, ColliderFrame};
use armgym_kinematics::{link_frames, JointKind, Pose, Robot};
use nalgebra::Vector3;

/// One box per segment of the kinematic chain, `thickness` thick:
///
/// - `base` (frame [`ColliderFrame::Base`]): around the segment from the base origin to the
///   first joint's frame origin;
/// - `link k` (frame [`ColliderFrame::Joint`]`(k)`): around the segment from joint k's frame
///   origin to joint k+1's (for the last joint: to the end-effector origin, tool included).
///
/// The segment between two consecutive modified-DH frames is `a` along x then `d` along the
/// next z axis, so the box is the bounding box, in the frame it rides on, of the segment's
/// end points and its corner, grown by `thickness / 2` on every side (a zero-length segment
/// gives a cube of edge `thickness` around the joint). Where the next joint is prismatic the
/// segment is taken at both ends of its travel, so the box covers the guide the joint slides
/// in. The boxes of neighbouring links overlap at the joints by construction, which is why
/// neighbours are excluded from the pair list (offset 2).
pub fn generate_colliders(robot: &Robot, thickness: f64) -> Vec<Collider> {
    let n = robot.dof();
    let mut out = Vec::with_capacity(n + 1);
    // Relative frames depend only on the next joint's value, so the others are left at zero.
    let configs = |k: usize| -> Vec<Vec<f64>> {
        let j = &robot.joints()[k];
        match j.kind {
            JointKind::Revolute => vec![vec![0.0; n]],
            JointKind::Prismatic => j
                .limits
                .iter()
                .map(|&v| {
                    let mut q = vec![0.0; n];
                    q[k] = v;
                    q
                })
                .collect(),
        }
    };
    // Segment end points (in the frame `from`), for each value of the next joint.
    let mut segment = |name: String, frame: ColliderFrame, ends: Vec<(Pose, Pose)>| {
        let mut pts: Vec<Vector3<f64>> = vec![Vector3::zeros()];
        for (from, to) in &ends {
            let rel = from.inverse() * to;
            let end = rel.translation.vector;
            // The corner of the `a`-then-`d` path: the end point less its part along the next
            // joint's z axis.
            let d_dir = rel.rotation * Vector3::z();
            let d = end.dot(&d_dir);
            let a_part = end - d_dir * d;
            pts.push(end);
            pts.push(a_part);
        }
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in &pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let center = (lo + hi) * 0.5;
        let size = (hi - lo).add_scalar(thickness);
        out.push(Collider::new(&name, frame, center, size));
    };
    let base_ends = configs(0)
        .iter()
        .filter_map(|q| link_frames(robot, q).ok())
        .map(|f| (*robot.base(), f.links()[0]))
        .collect();
    segment("base".into(), ColliderFrame::Base, base_ends);
    for k in 0..n {
        let ends = if k + 1 < n {
            configs(k + 1)
                .iter()
                .filter_map(|q| link_frames(robot, q).ok())
                .map(|f| (f.links()[k], f.links()[k + 1]))
                .collect()
        } else {
            link_frames(robot, &vec![0.0; n])
                .ok()
                .map(|f| vec![(f.links()[k], *f.ee())])
                .unwrap_or_default()
        };
        segment(format!("link{}", k + 1), ColliderFrame::Joint(k + 1), ends);
    }
    out
}
