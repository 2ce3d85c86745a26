//! Linear interpolation (LERP) of points, thesis Eq. 4.4:
//! `LERP(p0, p1; t) = (1 − t)·p0 + t·p1`.
//!
//! Three entry points cover the crate's uses: a scalar (one joint), a
//! fixed-size nalgebra vector (3-D positions) and slices of any length
//! (n-joint configurations).

use nalgebra::SVector;

use crate::error::{Result, TrajectoryError};

/// Clamps an interpolation parameter to `[0, 1]`, leaving NaN as NaN.
pub(crate) fn clamp01(t: f64) -> f64 {
    // `f64::clamp` keeps NaN, which is what we want (a NaN result, no panic).
    t.clamp(0.0, 1.0)
}

/// Interpolates two scalars.
///
/// `t` is clamped to `[0, 1]`. The form `(1 − t)·a + t·b` makes both ends
/// exact: `t = 0` returns `a` and `t = 1` returns `b` bit for bit (for finite
/// inputs). A NaN `t`, or a NaN endpoint, gives NaN.
pub fn lerp(a: f64, b: f64, t: f64) -> f64 {
    let t = clamp01(t);
    (1.0 - t) * a + t * b
}

/// Interpolates two fixed-size points (e.g. 3-D positions); see [`lerp`] for
/// the clamping, exact endpoints and NaN behaviour, applied per coordinate.
pub fn lerp_point<const D: usize>(
    p0: &SVector<f64, D>,
    p1: &SVector<f64, D>,
    t: f64,
) -> SVector<f64, D> {
    p0.zip_map(p1, |a, b| lerp(a, b, t))
}

/// Interpolates two points of any dimension into `out`; see [`lerp`] for the
/// clamping, exact endpoints and NaN behaviour, applied per coordinate.
///
/// # Errors
/// [`TrajectoryError::LengthMismatch`] if `p1` or `out` is not as long as
/// `p0` (nothing is written then).
pub fn lerp_into(p0: &[f64], p1: &[f64], t: f64, out: &mut [f64]) -> Result<()> {
    for (what, len) in [("p1", p1.len()), ("output buffer", out.len())] {
        if len != p0.len() {
            return Err(TrajectoryError::LengthMismatch {
                what,
                expected: p0.len(),
                got: len,
            });
        }
    }
    for ((o, &a), &b) in out.iter_mut().zip(p0).zip(p1) {
        *o = lerp(a, b, t);
    }
    Ok(())
}

/// Allocating form of [`lerp_into`].
///
/// # Errors
/// [`TrajectoryError::LengthMismatch`] if `p0` and `p1` differ in length.
pub fn lerp_slice(p0: &[f64], p1: &[f64], t: f64) -> Result<Vec<f64>> {
    let mut out = vec![0.0; p0.len()];
    lerp_into(p0, p1, t, &mut out)?;
    Ok(out)
}
