//! What a view shows besides the episodes: the robot's DH table, base and tool, its collision
//! boxes, and the task's Search and Target boxes and obstacle — as plain, serialisable data.

use armgym_collision::{Aabb, ColliderFrame, CollisionModel, Obstacle};
use armgym_env::{EnvSpec, Task};
use armgym_kinematics::{Convention, JointKind, Pose, PrismaticAxis, Robot};
use serde::Serialize;

/// A rigid transform as its 4 × 4 homogeneous matrix, row-major (`m[4 * r + c]`).
pub type Matrix = [f64; 16];

/// The homogeneous matrix of `pose`, row-major.
pub fn matrix(pose: &Pose) -> Matrix {
    let h = pose.to_homogeneous();
    let mut m = [0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            m[4 * r + c] = h[(r, c)];
        }
    }
    m
}

/// One DH row with its joint, as the page's forward kinematics reads it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointData {
    /// `"revolute"` or `"prismatic"`.
    pub kind: &'static str,
    /// Translation axis of a prismatic joint, `"z"` or `"x"` (always `"z"` for revolute).
    pub axis: &'static str,
    /// θ offset [rad].
    pub theta: f64,
    /// a [m].
    pub a: f64,
    /// d [m].
    pub d: f64,
    /// α [rad].
    pub alpha: f64,
    /// ±1, multiplies the joint value.
    pub direction: f64,
    /// Joint limits.
    pub limits: [f64; 2],
}

/// The robot as the page sees it: everything its forward kinematics needs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotData {
    /// The robot's name.
    pub name: String,
    /// `"standard"` (Eq. 3.16) or `"modified"` (Craig, Eq. 3.17).
    pub convention: &'static str,
    /// The DH table, base to tip.
    pub joints: Vec<JointData>,
    /// Base frame in the world.
    pub base: Matrix,
    /// Tool frame in the last link's frame.
    pub tool: Matrix,
}

impl RobotData {
    /// The DH table, base and tool of `robot`.
    pub fn of(robot: &Robot) -> RobotData {
        RobotData {
            name: robot.name().to_string(),
            convention: match robot.convention() {
                Convention::Standard => "standard",
                Convention::Modified => "modified",
            },
            joints: robot
                .joints()
                .iter()
                .map(|j| JointData {
                    kind: match j.kind {
                        JointKind::Revolute => "revolute",
                        JointKind::Prismatic => "prismatic",
                    },
                    axis: match j.axis {
                        PrismaticAxis::Z => "z",
                        PrismaticAxis::X => "x",
                    },
                    theta: j.theta,
                    a: j.a,
                    d: j.d,
                    alpha: j.alpha,
                    direction: j.direction,
                    limits: j.limits,
                })
                .collect(),
            base: matrix(robot.base()),
            tool: matrix(robot.tool()),
        }
    }
}

/// The frame a collision box rides on (see [`ColliderFrame`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameRef {
    /// Fixed in the world.
    World,
    /// The robot's base frame.
    Base,
    /// The link frame of joint k, 1-based.
    Joint(usize),
    /// The end-effector frame.
    Tool,
}

/// One collision box: its frame, its pose in that frame, its full edge lengths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BoxData {
    /// The collider's name.
    pub name: String,
    /// The frame it rides on.
    pub frame: FrameRef,
    /// Pose of the box centre in `frame`.
    pub offset: Matrix,
    /// Full edge lengths [m].
    pub size: [f64; 3],
}

/// An axis-aligned box in the world, by its corners.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AabbData {
    /// Lower corner [m].
    pub min: [f64; 3],
    /// Upper corner [m].
    pub max: [f64; 3],
}

impl From<&Aabb> for AabbData {
    fn from(b: &Aabb) -> Self {
        AabbData {
            min: b.min.into(),
            max: b.max.into(),
        }
    }
}

/// An obstacle in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ObstacleData {
    /// An axis-aligned box.
    Box {
        /// Lower corner [m].
        min: [f64; 3],
        /// Upper corner [m].
        max: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Centre [m].
        center: [f64; 3],
        /// Radius [m].
        radius: f64,
    },
}

impl From<&Obstacle> for ObstacleData {
    fn from(o: &Obstacle) -> Self {
        match o {
            Obstacle::Box(b) => ObstacleData::Box {
                min: b.min.into(),
                max: b.max.into(),
            },
            Obstacle::Sphere { center, radius } => ObstacleData::Sphere {
                center: (*center).into(),
                radius: *radius,
            },
        }
    }
}

/// A task's geometry.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskData {
    /// The task's name.
    pub name: String,
    /// The box the end-effector may move in.
    pub search: AabbData,
    /// The box targets are drawn from.
    pub target: AabbData,
    /// The obstacle, if any.
    pub obstacle: Option<ObstacleData>,
}

impl From<&Task> for TaskData {
    fn from(t: &Task) -> Self {
        TaskData {
            name: t.name.clone(),
            search: (&t.search).into(),
            target: (&t.target).into(),
            obstacle: t.obstacle.as_ref().map(ObstacleData::from),
        }
    }
}

/// Everything static in a view.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    /// The robot.
    pub robot: RobotData,
    /// Its collision boxes.
    pub colliders: Vec<BoxData>,
    /// The task, when there is one (a robot file may have none).
    pub task: Option<TaskData>,
}

impl Scene {
    /// The scene of a robot, its collision model and optionally a task.
    pub fn new(robot: &Robot, model: &CollisionModel, task: Option<&Task>) -> Scene {
        Scene {
            robot: RobotData::of(robot),
            colliders: model
                .colliders
                .iter()
                .map(|c| BoxData {
                    name: c.name.clone(),
                    frame: match c.frame {
                        ColliderFrame::World => FrameRef::World,
                        ColliderFrame::Base => FrameRef::Base,
                        ColliderFrame::Joint(k) => FrameRef::Joint(k),
                        ColliderFrame::Tool => FrameRef::Tool,
                    },
                    offset: matrix(&c.offset),
                    size: c.size.into(),
                })
                .collect(),
            task: task.map(TaskData::from),
        }
    }

    /// The scene of an environment: its robot, collision model and task.
    pub fn of_env(spec: &EnvSpec) -> Scene {
        Scene::new(spec.robot(), spec.model(), Some(spec.task()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armgym_kinematics::pose_from_rpy;

    #[test]
    fn matrices_are_row_major_homogeneous() {
        let p = pose_from_rpy([1.0, 2.0, 3.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let m = matrix(&p);
        // Translation in the last column, bottom row 0 0 0 1.
        assert_eq!([m[3], m[7], m[11]], [1.0, 2.0, 3.0]);
        assert_eq!(&m[12..], &[0.0, 0.0, 0.0, 1.0]);
        // Rot_z(90°) maps x to y: first column (m[0], m[4], m[8]) = (0, 1, 0).
        assert!((m[0]).abs() < 1e-15 && (m[4] - 1.0).abs() < 1e-15 && m[8].abs() < 1e-15);
    }

    #[test]
    fn frames_serialise_as_the_page_reads_them() {
        let j =
            serde_json::to_string(&[FrameRef::World, FrameRef::Joint(3), FrameRef::Tool]).unwrap();
        assert_eq!(j, r#"["world",{"joint":3},"tool"]"#);
        let o = ObstacleData::Sphere {
            center: [0.1, 0.2, 0.3],
            radius: 0.015,
        };
        assert_eq!(
            serde_json::to_string(&o).unwrap(),
            r#"{"kind":"sphere","center":[0.1,0.2,0.3],"radius":0.015}"#
        );
    }
}
