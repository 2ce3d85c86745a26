//! Joints and fixed-capacity joint vectors.

use crate::MAX_JOINTS;
use std::ops::{Deref, DerefMut};

/// Kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint's z axis; the joint value is added to θ.
    Revolute,
    /// Translation; the joint value is added to d (axis z) or to a (axis x).
    Prismatic,
}

/// Axis along which a prismatic joint translates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrismaticAxis {
    /// The value is added to d (translation along z), the usual DH prismatic joint.
    Z,
    /// The value is added to a (translation along x), as for linear axes modelled in the
    /// thesis's code.
    X,
}

/// One row of a DH table with the joint it moves.
///
/// The effective DH parameters for joint value `q` are `theta + direction·q` (revolute),
/// `d + direction·q` (prismatic, axis z) or `a + direction·q` (prismatic, axis x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ offset [rad].
    pub theta: f64,
    /// a [m] (a_i in standard form, a_{i−1} in modified form).
    pub a: f64,
    /// d [m].
    pub d: f64,
    /// α [rad] (α_i in standard form, α_{i−1} in modified form).
    pub alpha: f64,
    /// Lower and upper limit of the raw joint value ([rad] or [m]); lower ≤ upper.
    pub limits: [f64; 2],
    /// +1 or −1; the joint value is multiplied by it before it enters the DH row.
    pub direction: f64,
    /// Translation axis of a prismatic joint; ignored (always `Z`) for revolute joints.
    pub axis: PrismaticAxis,
}

impl Joint {
    /// A revolute joint with direction +1.
    pub fn revolute(theta: f64, a: f64, d: f64, alpha: f64, limits: [f64; 2]) -> Self {
        Joint {
            kind: JointKind::Revolute,
            theta,
            a,
            d,
            alpha,
            limits,
            direction: 1.0,
            axis: PrismaticAxis::Z,
        }
    }

    /// A prismatic joint along z with direction +1.
    pub fn prismatic(theta: f64, a: f64, d: f64, alpha: f64, limits: [f64; 2]) -> Self {
        Joint {
            kind: JointKind::Prismatic,
            ..Joint::revolute(theta, a, d, alpha, limits)
        }
    }

    /// Whether `q` lies within the limits (inclusive). NaN is never within.
    #[inline]
    pub fn within_limits(&self, q: f64) -> bool {
        q >= self.limits[0] && q <= self.limits[1]
    }

    /// The DH parameters `(theta, a, d, alpha)` with joint value `q` applied.
    #[inline]
    pub fn effective(&self, q: f64) -> (f64, f64, f64, f64) {
        let v = self.direction * q;
        match (self.kind, self.axis) {
            (JointKind::Revolute, _) => (self.theta + v, self.a, self.d, self.alpha),
            (JointKind::Prismatic, PrismaticAxis::Z) => {
                (self.theta, self.a, self.d + v, self.alpha)
            }
            (JointKind::Prismatic, PrismaticAxis::X) => {
                (self.theta, self.a + v, self.d, self.alpha)
            }
        }
    }
}

/// A joint vector of up to [`MAX_JOINTS`] values, stored inline (no heap).
///
/// Dereferences to `[f64]` of its length, so it indexes, iterates and slices like a slice.
#[derive(Clone, Copy, PartialEq)]
pub struct JointVector {
    values: [f64; MAX_JOINTS],
    len: usize,
}

impl JointVector {
    /// `n` zeros. `n` is clamped to [`MAX_JOINTS`].
    pub fn zeros(n: usize) -> Self {
        JointVector {
            values: [0.0; MAX_JOINTS],
            len: n.min(MAX_JOINTS),
        }
    }

    /// Copy of a slice; `None` when it is longer than [`MAX_JOINTS`].
    pub fn from_slice(q: &[f64]) -> Option<Self> {
        if q.len() > MAX_JOINTS {
            return None;
        }
        let mut v = JointVector::zeros(q.len());
        v.values[..q.len()].copy_from_slice(q);
        Some(v)
    }

    /// Number of joints.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds no joints.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The values as a slice.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl Deref for JointVector {
    type Target = [f64];
    #[inline]
    fn deref(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl DerefMut for JointVector {
    #[inline]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.values[..self.len]
    }
}

impl std::fmt::Debug for JointVector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}
