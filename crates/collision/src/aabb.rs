//! Axis-aligned boxes in the world frame: external obstacles and task spaces.

use nalgebra::Vector3;

/// An axis-aligned box `[min, max]` (inclusive) in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vector3<f64>,
    /// Upper corner.
    pub max: Vector3<f64>,
}

impl Aabb {
    /// The box with centre `center` and full edge lengths `size` (each ≥ 0; a zero edge gives a
    /// flat box, which still overlaps what touches it).
    pub fn from_center_size(center: Vector3<f64>, size: Vector3<f64>) -> Aabb {
        let h = size * 0.5;
        Aabb {
            min: center - h,
            max: center + h,
        }
    }

    /// Centre of the box.
    pub fn center(&self) -> Vector3<f64> {
        (self.min + self.max) * 0.5
    }

    /// Half edge lengths.
    pub fn half_extents(&self) -> Vector3<f64> {
        (self.max - self.min) * 0.5
    }

    /// The box grown by `margin` on every side (a negative margin shrinks it; the result is
    /// not checked for min ≤ max).
    pub fn inflated(&self, margin: f64) -> Aabb {
        let m = Vector3::repeat(margin);
        Aabb {
            min: self.min - m,
            max: self.max + m,
        }
    }

    /// Whether `p` lies in the box, faces included (the thesis's point-in-AABB is inclusive).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }

    /// Whether two boxes overlap or touch (interval test per axis).
    pub fn intersects(&self, other: &Aabb) -> bool {
        (0..3).all(|i| self.min[i] <= other.max[i] && other.min[i] <= self.max[i])
    }

    /// Signed distance from `p` to the box surface: positive outside (Euclidean distance to
    /// the nearest point of the box), negative inside (minus the distance to the nearest face),
    /// zero on the surface.
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        let c = self.center();
        let h = self.half_extents();
        let d = (p - c).abs() - h;
        let outside = d.map(|v| v.max(0.0)).norm();
        let inside = d.max().min(0.0);
        outside + inside
    }
}
