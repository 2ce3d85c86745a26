//! The serial chain between two links of a URDF, as plain data.

use super::{ImportOptions, UrdfProblem};
use crate::{pose_from_rpy, JointKind, Pose, MAX_JOINTS};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// One moving joint of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// The URDF joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Previous moving joint's child link (the base link for the first) → this joint's frame at
    /// zero: the URDF `<origin>`s of the fixed joints in between and of this joint, composed.
    pub origin: Pose,
    /// Unit axis in the joint frame (the URDF `<axis>`, normalised).
    pub axis: Vector3<f64>,
    /// `<limit lower upper>` [rad] or [m].
    pub limits: [f64; 2],
}

/// The moving joints from a base link to a tip link, base to tip.
///
/// FK is `origin_1·M_1(q_1) ⋯ origin_n·M_n(q_n)·tip`, with `M_i` the rotation about (or the
/// translation along) joint i's axis by `q_i` ([`chain_fk`]).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfChain {
    /// Base link.
    pub base: String,
    /// Tip link.
    pub tip: String,
    /// Moving joints, base to tip.
    pub joints: Vec<ChainJoint>,
    /// Last moving joint's child link → tip link (fixed joints composed; identity if none).
    pub tip_pose: Pose,
    /// Names of the fixed joints folded into origins or `tip_pose`, base to tip.
    pub fixed: Vec<String>,
}

/// FK through the chain's own origins and axes (the URDF's definition). `q` must have one
/// value per joint; extra values are ignored, missing ones read as zero.
pub fn chain_fk(chain: &UrdfChain, q: &[f64]) -> Pose {
    let mut f = Pose::identity();
    for (i, j) in chain.joints.iter().enumerate() {
        let v = q.get(i).copied().unwrap_or(0.0);
        f *= j.origin;
        f *= match j.kind {
            JointKind::Revolute => Pose::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_scaled_axis(j.axis * v).to_rotation_matrix(),
            ),
            JointKind::Prismatic => Pose::from_parts(
                Translation3::from(j.axis * v),
                nalgebra::Rotation3::identity(),
            ),
        };
    }
    f * chain.tip_pose
}

fn origin_pose(joint: &urdf_rs::Joint) -> Result<Pose, UrdfProblem> {
    let xyz = joint.origin.xyz.0;
    let rpy = joint.origin.rpy.0;
    if xyz.iter().chain(&rpy).any(|v| !v.is_finite()) {
        return Err(UrdfProblem::Origin {
            joint: joint.name.clone(),
        });
    }
    Ok(pose_from_rpy(xyz, rpy))
}

fn kind_name(t: &urdf_rs::JointType) -> &'static str {
    match t {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

/// The serial chain from `options.base` (default: the root link) to `options.tip` (default:
/// the end of the only branch below the base).
///
/// # Errors
/// The [`UrdfProblem`] naming the link or joint: a link that does not exist; no or several root
/// links (without `base`); a link that is the child of two joints; a branch below the base
/// without `tip`; a tip not below the base; a mimic, continuous, floating, planar or spherical
/// joint on the chain; limits missing (`lower = upper = 0`, URDF's default), not finite or
/// unordered; a zero axis; no moving joint or more than [`MAX_JOINTS`].
pub fn serial_chain(
    urdf: &urdf_rs::Robot,
    options: &ImportOptions,
) -> Result<UrdfChain, UrdfProblem> {
    let links: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    let known = || links.join(", ");
    let check_link = |name: &str| -> Result<(), UrdfProblem> {
        if links.contains(&name) {
            Ok(())
        } else {
            Err(UrdfProblem::NoSuchLink {
                link: name.to_string(),
                known: known(),
            })
        }
    };
    let mut parent_of: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &urdf.joints {
        check_link(&j.parent.link)?;
        check_link(&j.child.link)?;
        if let Some(other) = parent_of.insert(&j.child.link, j) {
            return Err(UrdfProblem::NotSerial(format!(
                "link `{}` is the child of two joints, `{}` and `{}`",
                j.child.link, other.name, j.name
            )));
        }
        children.entry(&j.parent.link).or_default().push(j);
    }
    let base = match &options.base {
        Some(b) => {
            check_link(b)?;
            b.clone()
        }
        None => {
            let roots: Vec<&str> = links
                .iter()
                .copied()
                .filter(|l| !parent_of.contains_key(l))
                .collect();
            match roots.as_slice() {
                [r] => r.to_string(),
                [] => {
                    return Err(UrdfProblem::Root(
                        "every link is some joint's child (a loop): no root link".into(),
                    ))
                }
                many => {
                    return Err(UrdfProblem::Root(format!(
                        "several root links ({}): pass --base LINK",
                        many.join(", ")
                    )))
                }
            }
        }
    };
    let tip = match &options.tip {
        Some(t) => {
            check_link(t)?;
            t.clone()
        }
        None => {
            let mut link = base.as_str();
            loop {
                match children.get(link).map(Vec::as_slice).unwrap_or(&[]) {
                    [] => break link.to_string(),
                    [j] => link = &j.child.link,
                    many => {
                        let names: Vec<&str> = many.iter().map(|j| j.name.as_str()).collect();
                        return Err(UrdfProblem::NotSerial(format!(
                            "link `{link}` has {} child joints ({}); pass --tip LINK to choose \
                             the chain's end",
                            many.len(),
                            names.join(", ")
                        )));
                    }
                }
            }
        }
    };
    // Walk up from the tip to the base.
    let mut path: Vec<&urdf_rs::Joint> = Vec::new();
    let mut link = tip.as_str();
    while link != base {
        match parent_of.get(link) {
            Some(j) => {
                path.push(j);
                link = &j.parent.link;
            }
            None => {
                return Err(UrdfProblem::NotBelow {
                    base: base.clone(),
                    tip: tip.clone(),
                })
            }
        }
        if path.len() > urdf.joints.len() {
            return Err(UrdfProblem::NotSerial("the joints form a loop".into()));
        }
    }
    path.reverse();

    let mut joints = Vec::new();
    let mut fixed = Vec::new();
    let mut pending = Pose::identity();
    for j in path {
        let origin = origin_pose(j)?;
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => {
                pending *= origin;
                fixed.push(j.name.clone());
                continue;
            }
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Continuous => {
                return Err(UrdfProblem::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: "continuous".into(),
                    why: "it has no limits and a robot file's joints need them; make it \
                          `revolute` with a <limit lower upper>"
                        .into(),
                })
            }
            ref other => {
                return Err(UrdfProblem::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: kind_name(other).into(),
                    why: "a serial arm's joints are revolute or prismatic (one degree of \
                          freedom each)"
                        .into(),
                })
            }
        };
        if let Some(m) = &j.mimic {
            return Err(UrdfProblem::Mimic {
                joint: j.name.clone(),
                of: m.joint.clone(),
            });
        }
        let [lo, hi] = [j.limit.lower, j.limit.upper];
        if !lo.is_finite() || !hi.is_finite() {
            return Err(UrdfProblem::Limits {
                joint: j.name.clone(),
                why: format!("<limit> lower/upper must be finite, got [{lo}, {hi}]"),
            });
        }
        if lo == 0.0 && hi == 0.0 {
            return Err(UrdfProblem::Limits {
                joint: j.name.clone(),
                why: "no <limit lower=… upper=…> (or both 0): a robot file needs each \
                      joint's range"
                    .into(),
            });
        }
        if lo >= hi {
            return Err(UrdfProblem::Limits {
                joint: j.name.clone(),
                why: format!("<limit> lower {lo} is not below upper {hi}"),
            });
        }
        let a = Vector3::from(j.axis.xyz.0);
        let norm = a.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(UrdfProblem::Axis {
                joint: j.name.clone(),
                axis: j.axis.xyz.0,
            });
        }
        joints.push(ChainJoint {
            name: j.name.clone(),
            kind,
            origin: pending * origin,
            axis: a / norm,
            limits: [lo, hi],
        });
        pending = Pose::identity();
    }
    if joints.is_empty() {
        return Err(UrdfProblem::JointCount(format!(
            "no revolute or prismatic joint between links `{base}` and `{tip}`"
        )));
    }
    if joints.len() > MAX_JOINTS {
        return Err(UrdfProblem::JointCount(format!(
            "{} moving joints between links `{base}` and `{tip}`; a robot has at most \
             {MAX_JOINTS} (choose a shorter chain with --base/--tip)",
            joints.len()
        )));
    }
    Ok(UrdfChain {
        base,
        tip,
        joints,
        tip_pose: pending,
        fixed,
    })
}
