//! Sampling grids: NumPy-style `arange` time grids and `linspace` parameters.

use crate::error::{Result, TrajectoryError};

/// The largest number of samples any sampling function of this crate will
/// allocate; larger requests return [`TrajectoryError::TooManySamples`]
/// rather than exhausting memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// The time grid the thesis's code uses, NumPy's `arange(t0, tf + dt, dt)`.
///
/// The grid has `ceil((tf + dt − t0) / dt)` samples `t0 + k·dt`, computed the
/// way NumPy computes them, so `(0, 0.1, 0.001)` gives the 101 samples of the
/// gym's per-step motion. Because of rounding the last sample can lie slightly
/// beyond `tf` (by less than `dt`); every profile in this crate clamps time
/// to its end, so such a sample evaluates to the final state.
///
/// `tf == t0` gives the single sample `[t0]`, or, exactly as NumPy does
/// when `(tf + dt − t0)/dt` rounds above 1, also `t0 + dt`
/// (`arange(2, 2.1, 0.1)` is `[2.0, 2.1]`).
///
/// # Errors
/// [`TrajectoryError::NonFinite`] if `t0` or `tf` is not finite,
/// [`TrajectoryError::InvalidTimeStep`] if `dt` is not finite and > 0,
/// [`TrajectoryError::NonPositiveDuration`] if `tf < t0`, and
/// [`TrajectoryError::TooManySamples`] if the grid would exceed
/// [`MAX_SAMPLES`].
pub fn time_grid(t0: f64, tf: f64, dt: f64) -> Result<Vec<f64>> {
    if !t0.is_finite() || !tf.is_finite() {
        return Err(TrajectoryError::NonFinite {
            what: "grid bounds",
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajectoryError::InvalidTimeStep(dt));
    }
    if tf < t0 {
        return Err(TrajectoryError::NonPositiveDuration {
            what: "tf - t0",
            value: tf - t0,
        });
    }
    let count = ((tf + dt - t0) / dt).ceil();
    // Finite inputs cannot give NaN here, only +inf on overflow.
    if count.is_nan() || count > MAX_SAMPLES as f64 {
        return Err(TrajectoryError::TooManySamples {
            requested: count,
            max: MAX_SAMPLES,
        });
    }
    // `count >= 1` because tf + dt - t0 >= dt > 0; the cast is exact here.
    let n = (count as usize).max(1);
    Ok((0..n).map(|k| t0 + k as f64 * dt).collect())
}

/// `n` evenly spaced values from `a` to `b` inclusive, like NumPy's
/// `linspace(a, b, n)`: the first value is exactly `a` and the last exactly
/// `b`. `n == 1` gives `[a]`, `n == 0` gives an empty vector.
///
/// Non-finite bounds are not rejected; they propagate into the values.
///
/// # Errors
/// [`TrajectoryError::TooManySamples`] if `n >` [`MAX_SAMPLES`].
pub fn linspace(a: f64, b: f64, n: usize) -> Result<Vec<f64>> {
    check_count(n)?;
    Ok(linspace_unchecked(a, b, n))
}

pub(crate) fn check_count(n: usize) -> Result<()> {
    if n > MAX_SAMPLES {
        Err(TrajectoryError::TooManySamples {
            requested: n as f64,
            max: MAX_SAMPLES,
        })
    } else {
        Ok(())
    }
}

pub(crate) fn linspace_unchecked(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![a],
        _ => {
            let step = (b - a) / (n - 1) as f64;
            let mut v: Vec<f64> = (0..n).map(|k| a + k as f64 * step).collect();
            // Pin the end so that closed-interval conventions (the B-spline
            // basis at its last knot) see exactly `b`.
            v[n - 1] = b;
            v
        }
    }
}
