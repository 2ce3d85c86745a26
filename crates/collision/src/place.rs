//! Placing a model's boxes in the world for one configuration.

use crate::{CollisionModel, Obb, MAX_COLLIDERS};
use armgym_kinematics::{Frames, Robot};
use nalgebra::{Matrix3, Vector3};

/// A model's boxes placed in the world, in collider order. Fixed size, no heap: keep one and
/// refill it with [`place_into`].
#[derive(Clone, Copy, Debug)]
pub struct PlacedBoxes {
    boxes: [Obb; MAX_COLLIDERS],
    n: usize,
}

impl Default for PlacedBoxes {
    fn default() -> Self {
        PlacedBoxes::new()
    }
}

impl PlacedBoxes {
    /// An empty set, to be filled by [`place_into`].
    pub fn new() -> PlacedBoxes {
        PlacedBoxes {
            boxes: [Obb {
                center: Vector3::zeros(),
                axes: Matrix3::identity(),
                half: Vector3::zeros(),
            }; MAX_COLLIDERS],
            n: 0,
        }
    }

    /// The boxes, in collider order.
    pub fn boxes(&self) -> &[Obb] {
        &self.boxes[..self.n]
    }

    /// Number of boxes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

/// Places every collider of `model` by the link frames `frames` of `robot` (from
/// [`armgym_kinematics::link_frames_into`]). A collider on joint `k` is placed by the k-th
/// link frame; the model must belong to this robot (built from its file), otherwise a joint
/// index past the robot's joint count would be out of range — [`CollisionModel`] checks that
/// when it is parsed.
pub fn place_into(robot: &Robot, model: &CollisionModel, frames: &Frames, out: &mut PlacedBoxes) {
    let n = model.colliders.len().min(MAX_COLLIDERS);
    for (slot, c) in out.boxes[..n].iter_mut().zip(&model.colliders) {
        let f = c.frame.pose(robot, frames);
        let r = f.rotation.matrix();
        let local = c.offset.rotation.matrix();
        // Most boxes are aligned with their frame: skip the 3×3 product for them.
        let axes = if *local == nalgebra::Matrix3::identity() {
            *r
        } else {
            r * local
        };
        *slot = Obb {
            center: r * c.offset.translation.vector + f.translation.vector,
            axes,
            half: c.size * 0.5,
        };
    }
    out.n = n;
}
