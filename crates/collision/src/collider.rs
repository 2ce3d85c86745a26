//! One box of a robot's collision model and the frame it rides on.

use armgym_kinematics::{Frames, Pose, Robot};
use nalgebra::Vector3;

/// The frame a collider is attached to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColliderFrame {
    /// Fixed in the world (e.g. the YuMi body): never moves, not even with the robot's base.
    World,
    /// The robot's base frame (`[base]` of the robot file).
    Base,
    /// The link frame of joint `k`, **1-based** as in the robot file (`frame = 3` is the third
    /// joint): the modified-DH frame of that joint, which moves with it (see
    /// [`armgym_kinematics::Frames`]). The thesis gives its boxes in exactly these frames.
    Joint(usize),
    /// The end-effector frame (last link frame times the tool).
    Tool,
}

impl ColliderFrame {
    /// The frame's world pose in a configuration whose link frames are `frames`.
    #[inline]
    pub fn pose(&self, robot: &Robot, frames: &Frames) -> Pose {
        match *self {
            ColliderFrame::World => Pose::identity(),
            ColliderFrame::Base => *robot.base(),
            ColliderFrame::Joint(k) => frames.links()[k - 1],
            ColliderFrame::Tool => *frames.ee(),
        }
    }

    /// Whether the frame moves with the joints.
    pub fn moves(&self) -> bool {
        matches!(self, ColliderFrame::Joint(_) | ColliderFrame::Tool)
    }
}

/// A box attached to a frame: `offset` is the box's pose in that frame (centre and
/// orientation), `size` its full edge lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct Collider {
    /// Name, for messages and reports (e.g. `"base"`, `"J3"`).
    pub name: String,
    /// The frame it rides on.
    pub frame: ColliderFrame,
    /// Pose of the box centre in `frame`.
    pub offset: Pose,
    /// Full edge lengths [m].
    pub size: Vector3<f64>,
}

impl Collider {
    /// An axis-aligned (in its frame) box with centre `center` and full edge lengths `size`.
    pub fn new(name: &str, frame: ColliderFrame, center: Vector3<f64>, size: Vector3<f64>) -> Self {
        Collider {
            name: name.to_string(),
            frame,
            offset: Pose::from_parts(center.into(), nalgebra::Rotation3::identity()),
            size,
        }
    }
}
