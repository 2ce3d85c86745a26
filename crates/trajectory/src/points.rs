//! Input points of any dimension.
//!
//! Curves in this crate work in any dimension chosen at run time, so that the
//! same code smooths 3-D end-effector paths and n-joint paths. Points are
//! accepted through [`AsCoords`], implemented for plain arrays, slices,
//! vectors and the usual nalgebra vector and point types, and stored flat
//! (point `i` occupies `data[i * dim..(i + 1) * dim]`).

use nalgebra::{DVector, Point, SVector};

use crate::error::{Result, TrajectoryError};

/// Anything that can be viewed as the coordinates of one point.
///
/// Implemented for `[f64; N]`, `[f64]`, `Vec<f64>`, nalgebra's
/// `SVector<f64, D>`, `DVector<f64>` and `Point<f64, D>`, and references to
/// any of them.
pub trait AsCoords {
    /// The coordinates, in order.
    fn coords(&self) -> &[f64];
}

impl<const N: usize> AsCoords for [f64; N] {
    fn coords(&self) -> &[f64] {
        self
    }
}

impl AsCoords for [f64] {
    fn coords(&self) -> &[f64] {
        self
    }
}

impl AsCoords for Vec<f64> {
    fn coords(&self) -> &[f64] {
        self
    }
}

impl<const D: usize> AsCoords for SVector<f64, D> {
    fn coords(&self) -> &[f64] {
        self.as_slice()
    }
}

impl AsCoords for DVector<f64> {
    fn coords(&self) -> &[f64] {
        self.as_slice()
    }
}

impl<const D: usize> AsCoords for Point<f64, D> {
    fn coords(&self) -> &[f64] {
        self.coords.as_slice()
    }
}

impl<T: AsCoords + ?Sized> AsCoords for &T {
    fn coords(&self) -> &[f64] {
        (**self).coords()
    }
}

/// Copies `points` into one flat buffer, checking that there is at least one
/// point, that all have the same non-zero dimension and that every coordinate
/// is finite. Returns `(dim, data)`.
pub(crate) fn flatten<P: AsCoords>(points: &[P], what: &'static str) -> Result<(usize, Vec<f64>)> {
    let first = points.first().ok_or(TrajectoryError::EmptyPoints)?;
    let dim = first.coords().len();
    if dim == 0 {
        return Err(TrajectoryError::ZeroDimension);
    }
    let total = dim
        .checked_mul(points.len())
        .ok_or(TrajectoryError::Overflow)?;
    let mut data = Vec::with_capacity(total);
    for p in points {
        let c = p.coords();
        if c.len() != dim {
            return Err(TrajectoryError::LengthMismatch {
                what,
                expected: dim,
                got: c.len(),
            });
        }
        if c.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::NonFinite { what });
        }
        data.extend_from_slice(c);
    }
    Ok((dim, data))
}

/// Euclidean distance between two equally long coordinate slices.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    norm_iter(a.iter().zip(b).map(|(x, y)| y - x))
}

/// Euclidean norm of a slice.
pub(crate) fn norm(v: &[f64]) -> f64 {
    norm_iter(v.iter().copied())
}

fn norm_iter(it: impl Iterator<Item = f64>) -> f64 {
    // Scaled accumulation (as in LAPACK's dnrm2) so that very large or very
    // small coordinates neither overflow nor underflow.
    let mut scale = 0.0_f64;
    let mut ssq = 1.0_f64;
    for x in it {
        if x.is_nan() {
            return f64::NAN;
        }
        let a = x.abs();
        if a == 0.0 {
            continue;
        }
        if a.is_infinite() {
            return f64::INFINITY;
        }
        if scale < a {
            ssq = 1.0 + ssq * (scale / a) * (scale / a);
            scale = a;
        } else {
            ssq += (a / scale) * (a / scale);
        }
    }
    scale * ssq.sqrt()
}

/// Checks that an output buffer has length `dim`.
pub(crate) fn check_out(out: &[f64], dim: usize) -> Result<()> {
    if out.len() == dim {
        Ok(())
    } else {
        Err(TrajectoryError::LengthMismatch {
            what: "output buffer",
            expected: dim,
            got: out.len(),
        })
    }
}
