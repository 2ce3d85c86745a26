//! Oriented boxes: the robot's colliders placed in the world.

use crate::Aabb;
use armgym_kinematics::Pose;
use nalgebra::{Matrix3, Vector3};

/// An oriented box in the world frame: centre, orientation (columns = the box's axes in world
/// coordinates, orthonormal) and half edge lengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obb {
    /// Centre [m].
    pub center: Vector3<f64>,
    /// Box axes as columns (a rotation matrix).
    pub axes: Matrix3<f64>,
    /// Half edge lengths [m], each ≥ 0.
    pub half: Vector3<f64>,
}

impl Obb {
    /// The box with pose `pose` (centre = translation, axes = rotation) and full edge lengths
    /// `size`.
    pub fn new(pose: &Pose, size: Vector3<f64>) -> Obb {
        Obb {
            center: pose.translation.vector,
            axes: *pose.rotation.matrix(),
            half: size * 0.5,
        }
    }

    /// An axis-aligned box as an oriented one.
    pub fn from_aabb(b: &Aabb) -> Obb {
        Obb {
            center: b.center(),
            axes: Matrix3::identity(),
            half: b.half_extents(),
        }
    }

    /// The eight corners (for plotting and tests).
    pub fn corners(&self) -> [Vector3<f64>; 8] {
        let mut out = [Vector3::zeros(); 8];
        for (k, c) in out.iter_mut().enumerate() {
            let s = Vector3::new(
                if k & 1 == 0 { -1.0 } else { 1.0 },
                if k & 2 == 0 { -1.0 } else { 1.0 },
                if k & 4 == 0 { -1.0 } else { 1.0 },
            );
            *c = self.center + self.axes * self.half.component_mul(&s);
        }
        out
    }

    /// The smallest world-axis-aligned box holding this one.
    pub fn aabb(&self) -> Aabb {
        let r = self.axes.abs() * self.half;
        Aabb {
            min: self.center - r,
            max: self.center + r,
        }
    }

    /// The closest point of the box (solid) to `p`; `p` itself when inside.
    pub fn closest_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let local = self.axes.tr_mul(&(p - self.center));
        let clamped = Vector3::from_fn(|i, _| local[i].clamp(-self.half[i], self.half[i]));
        self.center + self.axes * clamped
    }
}
