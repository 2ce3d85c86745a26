//! The robot model and its precomputed fast chain ("simplified DH", done generally).

use crate::dh::{rot_x, rot_z, trans};
use crate::{
    Convention, Joint, JointKind, JointVector, KinematicsError, Pose, PrismaticAxis, MAX_JOINTS,
};
use nalgebra::Vector3;
use std::path::Path;

/// The variable factor of a link transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Var {
    /// `Rot_z(offset + direction·q)`.
    RotZ,
    /// `Trans_z(direction·q)`.
    TransZ,
    /// `Trans_x(direction·q)`.
    TransX,
}

/// One link transform factored as `A = lead · V(q) · mid · tail`, where only `V` depends on
/// the joint value and the link frame is the one after `mid` (see [`crate::link_frames`]).
#[derive(Clone, Debug)]
pub(crate) struct Link {
    pub var: Var,
    /// θ offset, folded into `V` for revolute joints (0 otherwise).
    pub offset: f64,
    pub direction: f64,
    /// `mid` is `Trans_z(mid_d)` when `mid_z_only`, else the general `mid`.
    pub mid_z_only: bool,
    pub mid_d: f64,
    pub mid: Pose,
    /// Joint axis (unit) expressed in the link frame.
    pub axis_local: Vector3<f64>,
}

/// A constant factor of the fast chain, `f ← f·K`, in the cheapest form that is exact for it.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Factor {
    /// `K = Trans(t)·Rot_x(α)` (`rot` false when α = 0): what every DH link reduces to between
    /// two joint variables. 9 + 12 flops instead of a full rigid product's 63.
    TransRotX {
        t: Vector3<f64>,
        c: f64,
        s: f64,
        rot: bool,
    },
    /// Any other rigid transform (base, tool, θ offsets of prismatic joints, …).
    General(Pose),
}

impl Factor {
    fn new(k: &Pose) -> Factor {
        let m = k.rotation.matrix();
        let is_rot_x = m[(0, 0)] == 1.0
            && m[(0, 1)] == 0.0
            && m[(0, 2)] == 0.0
            && m[(1, 0)] == 0.0
            && m[(2, 0)] == 0.0
            && m[(1, 1)] == m[(2, 2)]
            && m[(1, 2)] == -m[(2, 1)];
        if is_rot_x {
            Factor::TransRotX {
                t: k.translation.vector,
                c: m[(1, 1)],
                s: m[(2, 1)],
                rot: !(m[(1, 1)] == 1.0 && m[(2, 1)] == 0.0),
            }
        } else {
            Factor::General(*k)
        }
    }

    /// `f ← f·K`.
    #[inline(always)]
    pub(crate) fn apply(&self, f: &mut Pose) {
        match self {
            Factor::TransRotX { t, c, s, rot } => {
                let m = f.rotation.matrix();
                f.translation.vector += m * t;
                if *rot {
                    let m = f.rotation.matrix_mut_unchecked();
                    for r in 0..3 {
                        let y = m[(r, 1)];
                        let z = m[(r, 2)];
                        m[(r, 1)] = c * y + s * z;
                        m[(r, 2)] = c * z - s * y;
                    }
                }
            }
            Factor::General(k) => *f *= k,
        }
    }
}

/// A serial robot: DH table (standard or modified), joint kinds, limits and directions, base
/// and tool frames, named home configurations.
///
/// End-effector pose = `base · A_1(q_1) ⋯ A_n(q_n) · tool`. Construction validates every value
/// and precomputes the constant factors of the chain, so the kinematics functions do no
/// trigonometry on constants and no allocation.
#[derive(Clone, Debug)]
pub struct Robot {
    name: String,
    convention: Convention,
    joints: Vec<Joint>,
    base: Pose,
    tool: Pose,
    homes: Vec<(String, JointVector)>,
    pub(crate) links: Vec<Link>,
    /// `g[0] = base·lead_1`, `g[i] = tail_i·lead_{i+1}`, `g[n] = tail_n·tool`.
    pub(crate) g: Vec<Pose>,
    /// `g[1..]` as factors (for the link frames).
    pub(crate) g_fast: Vec<Factor>,
    /// End-effector chain: `k[i] = mid_i·g[i+1]`, applied after joint i's variable.
    pub(crate) k: Vec<Factor>,
}

fn finite_pose(p: &Pose) -> bool {
    p.rotation.matrix().iter().all(|v| v.is_finite())
        && p.translation.vector.iter().all(|v| v.is_finite())
}

fn orthonormal(p: &Pose) -> bool {
    let r = p.rotation.matrix();
    (r.transpose() * r - nalgebra::Matrix3::identity())
        .abs()
        .max()
        < 1e-9
        && (r.determinant() - 1.0).abs() < 1e-9
}

pub(crate) type Invalid = (String, String);

pub(crate) fn validate_joints(joints: &[Joint]) -> Result<(), Invalid> {
    if joints.is_empty() || joints.len() > MAX_JOINTS {
        return Err((
            "joints".into(),
            format!("1 to {MAX_JOINTS} joints, got {}", joints.len()),
        ));
    }
    for (i, j) in joints.iter().enumerate() {
        for (key, v) in [
            ("theta", j.theta),
            ("a", j.a),
            ("d", j.d),
            ("alpha", j.alpha),
        ] {
            if !v.is_finite() {
                return Err((
                    format!("joints[{i}].{key}"),
                    format!("a finite number, got {v}"),
                ));
            }
        }
        let [lo, hi] = j.limits;
        if !lo.is_finite() || !hi.is_finite() || lo > hi {
            return Err((
                format!("joints[{i}].limits"),
                format!("two finite numbers [lower, upper] with lower <= upper, got [{lo}, {hi}]"),
            ));
        }
        if j.direction != 1.0 && j.direction != -1.0 {
            return Err((
                format!("joints[{i}].direction"),
                format!("1 or -1, got {}", j.direction),
            ));
        }
        if j.kind == JointKind::Revolute && j.axis != PrismaticAxis::Z {
            return Err((
                format!("joints[{i}].axis"),
                "no axis on a revolute joint (axis is for prismatic joints)".into(),
            ));
        }
    }
    Ok(())
}

impl Robot {
    /// Builds and validates a robot.
    ///
    /// # Errors
    /// [`KinematicsError::Invalid`] (file `<robot>`) naming the joint and key when a value is
    /// non-finite, limits are unordered, a direction is not ±1, the joint count is outside
    /// 1..=[`MAX_JOINTS`], or base/tool are not rigid transforms.
    pub fn new(
        name: &str,
        convention: Convention,
        joints: Vec<Joint>,
        base: Pose,
        tool: Pose,
    ) -> Result<Robot, KinematicsError> {
        Robot::build(name, convention, joints, base, tool).map_err(|(key, expected)| {
            KinematicsError::Invalid {
                file: Path::new("<robot>").to_path_buf(),
                key,
                expected,
            }
        })
    }

    pub(crate) fn build(
        name: &str,
        convention: Convention,
        joints: Vec<Joint>,
        base: Pose,
        tool: Pose,
    ) -> Result<Robot, Invalid> {
        validate_joints(&joints)?;
        for (key, p) in [("base", &base), ("tool", &tool)] {
            if !finite_pose(p) || !orthonormal(p) {
                return Err((
                    key.into(),
                    "a finite rigid transform (orthonormal rotation, det +1)".into(),
                ));
            }
        }
        let n = joints.len();
        let mut links = Vec::with_capacity(n);
        let mut leads = Vec::with_capacity(n);
        let mut tails = Vec::with_capacity(n);
        for j in &joints {
            // lead · V · mid · tail, per convention and joint kind (see module docs of dh.rs).
            let (lead, var, offset, mid, tail) = match (convention, j.kind, j.axis) {
                (Convention::Standard, JointKind::Revolute, _) => (
                    Pose::identity(),
                    Var::RotZ,
                    j.theta,
                    trans(0.0, 0.0, j.d),
                    trans(j.a, 0.0, 0.0) * rot_x(j.alpha),
                ),
                (Convention::Standard, JointKind::Prismatic, PrismaticAxis::Z) => (
                    rot_z(j.theta),
                    Var::TransZ,
                    0.0,
                    trans(0.0, 0.0, j.d),
                    trans(j.a, 0.0, 0.0) * rot_x(j.alpha),
                ),
                (Convention::Standard, JointKind::Prismatic, PrismaticAxis::X) => (
                    rot_z(j.theta) * trans(0.0, 0.0, j.d),
                    Var::TransX,
                    0.0,
                    Pose::identity(),
                    trans(j.a, 0.0, 0.0) * rot_x(j.alpha),
                ),
                (Convention::Modified, JointKind::Revolute, _) => (
                    rot_x(j.alpha) * trans(j.a, 0.0, 0.0),
                    Var::RotZ,
                    j.theta,
                    trans(0.0, 0.0, j.d),
                    Pose::identity(),
                ),
                (Convention::Modified, JointKind::Prismatic, PrismaticAxis::Z) => (
                    rot_x(j.alpha) * trans(j.a, 0.0, 0.0) * rot_z(j.theta),
                    Var::TransZ,
                    0.0,
                    trans(0.0, 0.0, j.d),
                    Pose::identity(),
                ),
                (Convention::Modified, JointKind::Prismatic, PrismaticAxis::X) => (
                    rot_x(j.alpha) * trans(j.a, 0.0, 0.0),
                    Var::TransX,
                    0.0,
                    rot_z(j.theta) * trans(0.0, 0.0, j.d),
                    Pose::identity(),
                ),
            };
            let e_var = if var == Var::TransX {
                Vector3::x()
            } else {
                Vector3::z()
            };
            let mid_z_only = mid.rotation == nalgebra::Rotation3::identity()
                && mid.translation.vector.x == 0.0
                && mid.translation.vector.y == 0.0;
            links.push(Link {
                var,
                offset,
                direction: j.direction,
                mid_z_only,
                mid_d: mid.translation.vector.z,
                axis_local: mid.rotation.inverse() * e_var,
                mid,
            });
            leads.push(lead);
            tails.push(tail);
        }
        let mut g = Vec::with_capacity(n + 1);
        g.push(base * leads[0]);
        for i in 1..n {
            g.push(tails[i - 1] * leads[i]);
        }
        g.push(tails[n - 1] * tool);
        let k = (0..n)
            .map(|i| Factor::new(&(links[i].mid * g[i + 1])))
            .collect();
        let g_fast = g[1..].iter().map(Factor::new).collect();
        Ok(Robot {
            name: name.to_string(),
            convention,
            joints,
            base,
            tool,
            homes: Vec::new(),
            links,
            g,
            g_fast,
            k,
        })
    }

    /// Adds a named configuration (e.g. `"e1"`), replacing one of the same name.
    ///
    /// # Errors
    /// [`KinematicsError::JointCount`] for a wrong length; [`KinematicsError::Invalid`] when a
    /// value is outside its joint's limits or not finite.
    pub fn with_home(mut self, name: &str, q: &[f64]) -> Result<Robot, KinematicsError> {
        self.check_home(name, q)
            .map_err(|(key, expected)| KinematicsError::Invalid {
                file: Path::new("<robot>").to_path_buf(),
                key,
                expected,
            })?;
        self.insert_home(name, q);
        Ok(self)
    }

    pub(crate) fn check_home(&self, name: &str, q: &[f64]) -> Result<(), Invalid> {
        if q.len() != self.dof() {
            return Err((
                format!("homes.{name}"),
                format!("{} joint values, got {}", self.dof(), q.len()),
            ));
        }
        for (i, (&v, j)) in q.iter().zip(&self.joints).enumerate() {
            if !j.within_limits(v) {
                return Err((
                    format!("homes.{name}[{i}]"),
                    format!(
                        "a value within joint {i}'s limits [{}, {}], got {v}",
                        j.limits[0], j.limits[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn copy_homes(&mut self, other: &Robot) {
        self.homes = other.homes.clone();
    }

    pub(crate) fn insert_home(&mut self, name: &str, q: &[f64]) {
        let v = JointVector::from_slice(q).unwrap_or(JointVector::zeros(0));
        self.homes.retain(|(n, _)| n != name);
        self.homes.push((name.to_string(), v));
    }

    /// Name of the robot.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// DH convention of the table.
    pub fn convention(&self) -> Convention {
        self.convention
    }
    /// The joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// World ← robot base.
    pub fn base(&self) -> &Pose {
        &self.base
    }
    /// Last link frame → tool (end-effector) frame.
    pub fn tool(&self) -> &Pose {
        &self.tool
    }
    /// Named configurations, in file order.
    pub fn homes(&self) -> &[(String, JointVector)] {
        &self.homes
    }
    /// A named configuration, `None` if there is none of that name.
    pub fn home(&self, name: &str) -> Option<&JointVector> {
        self.homes.iter().find(|(n, _)| n == name).map(|(_, q)| q)
    }
    /// Whether every value of `q` is within its joint's limits (inclusive); false for a wrong
    /// length or NaN.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof() && q.iter().zip(&self.joints).all(|(&v, j)| j.within_limits(v))
    }
    /// Same robot with another base frame.
    pub fn with_base(&self, base: Pose) -> Result<Robot, KinematicsError> {
        let mut r = Robot::new(
            &self.name,
            self.convention,
            self.joints.clone(),
            base,
            self.tool,
        )?;
        r.copy_homes(self);
        Ok(r)
    }
    /// Same robot with another tool frame.
    pub fn with_tool(&self, tool: Pose) -> Result<Robot, KinematicsError> {
        let mut r = Robot::new(
            &self.name,
            self.convention,
            self.joints.clone(),
            self.base,
            tool,
        )?;
        r.copy_homes(self);
        Ok(r)
    }
    pub(crate) fn check_len(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.dof() {
            return Err(KinematicsError::JointCount {
                expected: self.dof(),
                got: q.len(),
            });
        }
        Ok(())
    }
}
