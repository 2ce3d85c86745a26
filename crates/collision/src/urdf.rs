//! URDF of a robot, generated from its DH table and collision model (the thesis's procedure,
//! THESIS_CODE.md §8, done for every form a robot file can take).
//!
//! The tree is `base_link → joint1 → link1 → … → jointN → linkN → ee (fixed) → ee_link`:
//!
//! - `base_link` is the robot's base frame (`[base]` of the robot file); the URDF itself carries
//!   no world placement, so a simulator spawns it at [`Robot::base`] to match armgym's world.
//! - `link k` is armgym's link frame k ([`armgym_kinematics::link_frames`]: the modified-DH frame
//!   of joint k, the frame the collider boxes of `frame = k` are given in). Joint k's origin is
//!   `F_{k−1}⁻¹·F_k` of the frames at q = 0 (`base⁻¹·F_1` for joint 1), so every constant of the
//!   chain, θ offsets of revolute joints included, is in the origins and a URDF joint value of 0
//!   is armgym's q = 0.
//! - `ee_link` is the end-effector frame; the fixed joint `ee` holds `F_N⁻¹·EE` (the rest of the
//!   last DH row in standard form, and the tool), so FK through the URDF is armgym's [`fk`]
//!   (left-multiplied by the base).
//! - Axes (see [`joint_axis`]) carry the joint's direction, so URDF joint values are armgym's q
//!   unchanged, limits included.
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}`), so parsing them
//! back gives the same `f64`s, where the thesis rounds xyz to 5 and rpy to 10 decimals.
//!
//! [`fk`]: armgym_kinematics::fk

use crate::{Collider, ColliderFrame, CollisionModel};
use armgym_kinematics::{link_frames, rpy_from_rotation, JointKind, Pose, PrismaticAxis, Robot};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::fmt::Write;

/// Effort limit written for every joint [N·m or N]: the motor force the thesis's gym gives
/// PyBullet for every joint (THESIS_CODE.md §3.7). Per-robot values exist only for two arms.
pub const DEFAULT_EFFORT: f64 = 100.0;

/// Velocity limit written for every joint [rad/s or m/s]: the thesis's UR3 value for the
/// first three joints (THESIS_CODE.md §3.7), a conservative default for any arm.
/// (3.14 is the thesis's table value, not an approximation of π.)
#[allow(clippy::approx_constant)]
pub const DEFAULT_VELOCITY: f64 = 3.14;

/// Mass of each collider box [kg]: every box is a solid cuboid of this mass, so a link's mass is
/// this times its number of boxes. A documented placeholder (the robot files carry no masses);
/// it gives simulators a physically plausible inertia without claiming real values.
pub const BOX_MASS: f64 = 1.0;

/// Mass [kg] of a link without colliders, so that simulators (which reject or freeze massless
/// links) accept it.
pub const PLACEHOLDER_MASS: f64 = 1e-3;

/// Principal moments [kg·m²] of a link without colliders (with [`PLACEHOLDER_MASS`]).
pub const PLACEHOLDER_INERTIA: f64 = 1e-6;

/// Name of the base link.
pub const BASE_LINK: &str = "base_link";

/// Name of the end-effector link.
pub const EE_LINK: &str = "ee_link";

/// Name of the fixed joint from the last link to [`EE_LINK`].
pub const EE_JOINT: &str = "ee";

/// Name of link `k` (1-based joint index; 0 is [`BASE_LINK`]).
pub fn link_name(k: usize) -> String {
    if k == 0 {
        BASE_LINK.to_string()
    } else {
        format!("link{k}")
    }
}

/// Name of joint `k` (1-based).
pub fn joint_name(k: usize) -> String {
    format!("joint{k}")
}

/// The link a collider belongs to and the box's pose in that link: `Base` and `World` go to
/// [`BASE_LINK`] (`World` with its pose composed with `base⁻¹`, so that the box stays where it is
/// in the world when `base_link` is placed at the base), `Joint(k)` to link k, `Tool` to
/// [`EE_LINK`].
pub fn collider_link(robot: &Robot, c: &Collider) -> (String, Pose) {
    match c.frame {
        ColliderFrame::World => (BASE_LINK.to_string(), robot.base().inverse() * c.offset),
        ColliderFrame::Base => (BASE_LINK.to_string(), c.offset),
        ColliderFrame::Joint(k) => (link_name(k), c.offset),
        ColliderFrame::Tool => (EE_LINK.to_string(), c.offset),
    }
}

/// Unit axis of joint `i` (0-based) in its link frame, signed by the joint's direction: `±z` for
/// revolute and z-prismatic joints, `±x` for x-prismatic ones — exactly `±(1, 0, 0)` for every
/// table armgym can convert; in modified form with a θ offset the translation happens before
/// `Rot_z(θ)`, so the axis is `±(cos θ, −sin θ, 0)`.
pub fn joint_axis(robot: &Robot, i: usize) -> Vector3<f64> {
    let j = &robot.joints()[i];
    let axis = match (j.kind, j.axis) {
        (JointKind::Revolute, _) | (JointKind::Prismatic, PrismaticAxis::Z) => Vector3::z(),
        (JointKind::Prismatic, PrismaticAxis::X) => match robot.convention() {
            armgym_kinematics::Convention::Standard => Vector3::x(),
            armgym_kinematics::Convention::Modified => {
                let (s, c) = j.theta.sin_cos();
                Vector3::new(c, -s, 0.0)
            }
        },
    };
    axis * j.direction
}

/// Origins of the URDF joints: N movable ones (`F_{k−1}⁻¹·F_k` at q = 0, `F_0` = base), then the
/// fixed `ee` joint (`F_N⁻¹·EE`).
pub fn joint_origins(robot: &Robot) -> Vec<Pose> {
    let q = vec![0.0; robot.dof()];
    let frames = match link_frames(robot, &q) {
        Ok(f) => f,
        // q has the robot's length, the only failure of link_frames.
        Err(_) => unreachable!("q = 0 has the robot's joint count"),
    };
    let mut prev = *robot.base();
    let mut out = Vec::with_capacity(robot.dof() + 1);
    for f in frames.links() {
        out.push(prev.inverse() * f);
        prev = *f;
    }
    out.push(prev.inverse() * frames.ee());
    out
}

/// Principal moments `[I_xx, I_yy, I_zz]` of a solid cuboid of mass `m` and full edges `size`
/// about its centre: `I_xx = m·(y² + z²)/12`, …
pub fn box_inertia(m: f64, size: &Vector3<f64>) -> Vector3<f64> {
    let [x2, y2, z2] = [size.x * size.x, size.y * size.y, size.z * size.z];
    Vector3::new(
        m * (y2 + z2) / 12.0,
        m * (x2 + z2) / 12.0,
        m * (x2 + y2) / 12.0,
    )
}

/// Inertial of a link holding `boxes` (pose in the link, full edges), each a solid cuboid of
/// [`BOX_MASS`]: `(origin, mass, inertia tensor about the origin in the origin's axes)`.
///
/// One box: origin = the box's pose, tensor diagonal ([`box_inertia`]). Several: origin at the
/// common centre of mass with the link's axes, tensor summed with the parallel-axis theorem.
/// None: a [`PLACEHOLDER_MASS`] at the link origin.
pub fn link_inertial(boxes: &[(Pose, Vector3<f64>)]) -> (Pose, f64, Matrix3<f64>) {
    match boxes {
        [] => (
            Pose::identity(),
            PLACEHOLDER_MASS,
            Matrix3::from_diagonal_element(PLACEHOLDER_INERTIA),
        ),
        [(pose, size)] => (
            *pose,
            BOX_MASS,
            Matrix3::from_diagonal(&box_inertia(BOX_MASS, size)),
        ),
        _ => {
            let mass = BOX_MASS * boxes.len() as f64;
            let com = boxes
                .iter()
                .map(|(p, _)| p.translation.vector)
                .sum::<Vector3<f64>>()
                * (BOX_MASS / mass);
            let mut tensor = Matrix3::zeros();
            for (p, size) in boxes {
                let r = p.rotation.matrix();
                let d = p.translation.vector - com;
                tensor += r * Matrix3::from_diagonal(&box_inertia(BOX_MASS, size)) * r.transpose()
                    + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * BOX_MASS;
            }
            (
                Pose::from_parts(com.into(), Rotation3::identity()),
                mass,
                tensor,
            )
        }
    }
}

/// A number in shortest round-trip form, negative zero written as `0.0`.
fn num(x: f64) -> String {
    format!("{:?}", x + 0.0)
}

fn triple(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

fn origin(p: &Pose) -> String {
    let [r, pi, y] = rpy_from_rotation(&p.rotation);
    format!(
        "<origin xyz=\"{}\" rpy=\"{} {} {}\"/>",
        triple(&p.translation.vector),
        num(r),
        num(pi),
        num(y)
    )
}

/// Escapes text for an XML attribute value.
fn attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            c => out.push(c),
        }
    }
    out
}

/// Name of the material of the collider boxes' visuals.
const MATERIAL: &str = "armgym_collider";

fn write_link(out: &mut String, name: &str, boxes: &[(&Collider, Pose)]) {
    let geometry: Vec<(Pose, Vector3<f64>)> = boxes.iter().map(|(c, p)| (*p, c.size)).collect();
    let (o, mass, i) = link_inertial(&geometry);
    let _ = writeln!(out, "  <link name=\"{}\">", attr(name));
    if boxes.is_empty() {
        out.push_str(
            "    <!-- no collider: placeholder inertial so that simulators accept the link -->\n",
        );
    }
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(out, "      {}", origin(&o));
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(mass));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        num(i[(0, 0)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 1)]),
        num(i[(1, 2)]),
        num(i[(2, 2)])
    );
    let _ = writeln!(out, "    </inertial>");
    for (tag, material) in [("visual", true), ("collision", false)] {
        for (c, p) in boxes {
            let _ = writeln!(out, "    <{tag} name=\"{}\">", attr(&c.name));
            let _ = writeln!(out, "      {}", origin(p));
            let _ = writeln!(
                out,
                "      <geometry><box size=\"{}\"/></geometry>",
                triple(&c.size)
            );
            if material {
                let _ = writeln!(out, "      <material name=\"{MATERIAL}\"/>");
            }
            let _ = writeln!(out, "    </{tag}>");
        }
    }
    let _ = writeln!(out, "  </link>");
}

/// The URDF (XML text) of `robot` with the boxes of `model` (its collision model, whose joint
/// indices must be the robot's) as collision and visual geometry. See the module docs for the
/// tree, names, origins and axes; limits are the robot's, effort and velocity
/// [`DEFAULT_EFFORT`] and [`DEFAULT_VELOCITY`]; links with boxes get the inertial of
/// [`link_inertial`].
pub fn urdf(robot: &Robot, model: &CollisionModel) -> String {
    let n = robot.dof();
    let origins = joint_origins(robot);
    // Boxes per link: 0 = base_link, 1..=n = links, n + 1 = ee_link.
    let mut boxes: Vec<Vec<(&Collider, Pose)>> = vec![Vec::new(); n + 2];
    for c in &model.colliders {
        let (_, pose) = collider_link(robot, c);
        let slot = match c.frame {
            ColliderFrame::World | ColliderFrame::Base => 0,
            ColliderFrame::Joint(k) => k.min(n),
            ColliderFrame::Tool => n + 1,
        };
        boxes[slot].push((c, pose));
    }
    let base = robot.base();
    let [br, bp, by] = rpy_from_rotation(&base.rotation);
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str(
        "<!-- Generated by armgym from the robot's DH table (thesis procedure, URDF from DH).\n\
         \x20    Link k is armgym's link frame k (the modified-DH frame of joint k); joint origins\n\
         \x20    are the zero-configuration frames relative to each other, so a joint value 0 here\n\
         \x20    is armgym's q = 0 and joint values and limits are armgym's, direction in the axis.\n\
         \x20    Numbers are full f64 precision (shortest round-trip form), not the thesis's\n\
         \x20    5-decimal rounding. rpy: R = Rz(yaw)*Ry(pitch)*Rx(roll).\n",
    );
    let _ = writeln!(
        out,
        "     base_link is the robot's base frame: place it in the world at xyz=\"{}\" rpy=\"{} {} {}\".\n\
         \x20    Colliders fixed in the world are in base_link with their pose composed with base^-1,\n\
         \x20    so they stay put. Boxes are solid cuboids of {} kg each (placeholder masses);\n\
         \x20    effort {} and velocity {} are defaults for every joint. -->",
        triple(&base.translation.vector),
        num(br),
        num(bp),
        num(by),
        num(BOX_MASS),
        num(DEFAULT_EFFORT),
        num(DEFAULT_VELOCITY),
    );
    let _ = writeln!(out, "<robot name=\"{}\">", attr(robot.name()));
    let _ = writeln!(
        out,
        "  <material name=\"{MATERIAL}\"><color rgba=\"0.6 0.6 0.65 1.0\"/></material>"
    );
    write_link(&mut out, BASE_LINK, &boxes[0]);
    for (i, j) in robot.joints().iter().enumerate() {
        let k = i + 1;
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(out, "  <joint name=\"{}\" type=\"{kind}\">", joint_name(k));
        let _ = writeln!(out, "    <parent link=\"{}\"/>", link_name(k - 1));
        let _ = writeln!(out, "    <child link=\"{}\"/>", link_name(k));
        let _ = writeln!(out, "    {}", origin(&origins[i]));
        let _ = writeln!(out, "    <axis xyz=\"{}\"/>", triple(&joint_axis(robot, i)));
        let _ = writeln!(
            out,
            "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
            num(j.limits[0]),
            num(j.limits[1]),
            num(DEFAULT_EFFORT),
            num(DEFAULT_VELOCITY)
        );
        let _ = writeln!(out, "  </joint>");
        write_link(&mut out, &link_name(k), &boxes[k]);
    }
    let _ = writeln!(out, "  <joint name=\"{EE_JOINT}\" type=\"fixed\">");
    let _ = writeln!(out, "    <parent link=\"{}\"/>", link_name(n));
    let _ = writeln!(out, "    <child link=\"{EE_LINK}\"/>");
    let _ = writeln!(out, "    {}", origin(&origins[n]));
    let _ = writeln!(out, "  </joint>");
    write_link(&mut out, EE_LINK, &boxes[n + 1]);
    out.push_str("</robot>\n");
    out
}
