//! Knot vectors: curve parameters for given points (uniformly spaced,
//! chord length, centripetal), de Boor averaging, and validation.
//!
//! [`generate_knot_vector`] follows the thesis's `Generate_Knot_Vector`
//! (THESIS_CODE §7.5) exactly: for `N_P` points and degree `n` the vector has
//! `N_P + n + 1` knots, the first `n + 1` are 0, those from index `N_P` on
//! are 1, and the interior ones are `t[i] = mean(u[i−n ..= i−1])` for
//! `n + 1 ≤ i < N_P`. These are also the knots of The NURBS Book's global
//! interpolation (Eq. 9.8).

use crate::error::{Result, TrajectoryError};
use crate::grid::linspace_unchecked;
use crate::points::{distance, flatten, AsCoords};

/// How curve parameters `u_k ∈ [0, 1]` are assigned to a sequence of points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KnotMethod {
    /// `u = linspace(0, 1, N_P)`, ignoring the geometry.
    UniformlySpaced,
    /// `u_k` proportional to the cumulative distance `Σ ‖P_j − P_{j−1}‖`.
    ChordLength,
    /// `u_k` proportional to the cumulative `Σ ‖P_j − P_{j−1}‖^½`.
    Centripetal,
}

/// The parameters `u_0 = 0 ≤ … ≤ u_{N−1} = 1` of `points` by `method`.
///
/// One point gives `[0]`. Consecutive coincident points give repeated
/// parameters (which [`crate::BSpline::interpolate`] rejects).
///
/// # Errors
/// Point errors as [`crate::Bezier::new`];
/// [`TrajectoryError::CoincidentPoints`] when all points coincide under
/// chord-length or centripetal parameters (total length 0);
/// [`TrajectoryError::NonFinite`] when the total length overflows.
pub fn parameters<P: AsCoords>(points: &[P], method: KnotMethod) -> Result<Vec<f64>> {
    let (dim, data) = flatten(points, "point")?;
    parameters_flat(dim, &data, method)
}

pub(crate) fn parameters_flat(dim: usize, data: &[f64], method: KnotMethod) -> Result<Vec<f64>> {
    let count = data.len() / dim;
    if count == 1 {
        return Ok(vec![0.0]);
    }
    let exponent = match method {
        KnotMethod::UniformlySpaced => return Ok(linspace_unchecked(0.0, 1.0, count)),
        KnotMethod::ChordLength => 1.0,
        KnotMethod::Centripetal => 0.5,
    };
    let mut u = Vec::with_capacity(count);
    u.push(0.0);
    let mut total = 0.0;
    let pts = data.chunks_exact(dim);
    for (a, b) in pts.clone().zip(pts.skip(1)) {
        total += distance(a, b).powf(exponent);
        u.push(total);
    }
    if !total.is_finite() {
        return Err(TrajectoryError::NonFinite {
            what: "total chord length",
        });
    }
    if total <= 0.0 {
        return Err(TrajectoryError::CoincidentPoints);
    }
    for x in &mut u {
        *x /= total;
    }
    // Exactly 1 at the end, as the averaging formula assumes.
    if let Some(last) = u.last_mut() {
        *last = 1.0;
    }
    Ok(u)
}

/// The clamped knot vector of degree `degree` for parameters `params` by de
/// Boor averaging: `degree + 1` copies of `params[0]`, the interior knots
/// `t[i] = mean(params[i−p ..= i−1])` for `p + 1 ≤ i < N`, then `degree + 1`
/// copies of `params[N − 1]` (`N + p + 1` knots in all; for the parameters
/// of [`parameters`] the ends are 0 and 1, as in the thesis).
///
/// `N == p + 1` gives the Bézier knot vector (no interior knots).
///
/// # Errors
/// [`TrajectoryError::DegreeTooLow`] for degree 0 (the average of no
/// parameters is undefined), [`TrajectoryError::DegreeTooHigh`] for
/// `N < p + 1`, [`TrajectoryError::NonFinite`] or
/// [`TrajectoryError::NonMonotoneKnots`] for non-finite or decreasing
/// parameters, [`TrajectoryError::EmptyKnotDomain`] if the first and last
/// parameter are equal.
pub fn knot_vector_by_averaging(params: &[f64], degree: usize) -> Result<Vec<f64>> {
    if degree == 0 {
        return Err(TrajectoryError::DegreeTooLow {
            what: "knot averaging",
            min: 1,
            degree,
        });
    }
    let count = params.len();
    let needed = degree.checked_add(1).ok_or(TrajectoryError::Overflow)?;
    if count < needed {
        return Err(TrajectoryError::DegreeTooHigh {
            degree,
            needed,
            points: count,
        });
    }
    if params.iter().any(|x| !x.is_finite()) {
        return Err(TrajectoryError::NonFinite { what: "parameters" });
    }
    if let Some(i) = (1..count).find(|&i| params[i] < params[i - 1]) {
        return Err(TrajectoryError::NonMonotoneKnots { index: i });
    }
    let (first, last) = (params[0], params[count - 1]);
    if first >= last {
        return Err(TrajectoryError::EmptyKnotDomain);
    }
    let mut knots = vec![first; count + degree + 1];
    for (i, k) in knots.iter_mut().enumerate().take(count).skip(degree + 1) {
        let window = &params[i - degree..i];
        *k = window.iter().sum::<f64>() / degree as f64;
    }
    for k in &mut knots[count..] {
        *k = last;
    }
    Ok(knots)
}

/// The thesis's `Generate_Knot_Vector`: [`knot_vector_by_averaging`] of
/// [`parameters`]`(points, method)`.
///
/// # Errors
/// Those of both functions (degree checked first).
pub fn generate_knot_vector<P: AsCoords>(
    points: &[P],
    degree: usize,
    method: KnotMethod,
) -> Result<Vec<f64>> {
    let (dim, data) = flatten(points, "point")?;
    generate_knot_vector_flat(dim, &data, degree, method)
}

pub(crate) fn generate_knot_vector_flat(
    dim: usize,
    data: &[f64],
    degree: usize,
    method: KnotMethod,
) -> Result<Vec<f64>> {
    check_degree_for_points(degree, data.len() / dim)?;
    let u = parameters_flat(dim, data, method)?;
    knot_vector_by_averaging(&u, degree)
}

/// Degree ≥ 1 and at least `degree + 1` points.
pub(crate) fn check_degree_for_points(degree: usize, points: usize) -> Result<()> {
    if degree == 0 {
        return Err(TrajectoryError::DegreeTooLow {
            what: "knot averaging",
            min: 1,
            degree,
        });
    }
    let needed = degree.checked_add(1).ok_or(TrajectoryError::Overflow)?;
    if points < needed {
        return Err(TrajectoryError::DegreeTooHigh {
            degree,
            needed,
            points,
        });
    }
    Ok(())
}

/// The clamped knot vector with equally spaced interior knots on `[0, 1]`:
/// `p + 1` zeros, `(i − p)/(n − p)` for `p < i < n`, `p + 1` ones.
///
/// (This differs from [`KnotMethod::UniformlySpaced`] with averaging, whose
/// first and last interior gaps are wider; see [`generate_knot_vector`].)
///
/// # Errors
/// [`TrajectoryError::DegreeTooHigh`] if `num_control < degree + 1`.
pub fn clamped_uniform_knots(num_control: usize, degree: usize) -> Result<Vec<f64>> {
    let needed = degree.checked_add(1).ok_or(TrajectoryError::Overflow)?;
    if num_control < needed {
        return Err(TrajectoryError::DegreeTooHigh {
            degree,
            needed,
            points: num_control,
        });
    }
    let len = num_control
        .checked_add(needed)
        .ok_or(TrajectoryError::Overflow)?;
    let spans = (num_control - degree) as f64;
    Ok((0..len)
        .map(|i| {
            if i <= degree {
                0.0
            } else if i >= num_control {
                1.0
            } else {
                (i - degree) as f64 / spans
            }
        })
        .collect())
}

/// Checks that `knots` fits a B-spline of `num_control` control points and
/// degree `degree`: length `num_control + degree + 1`, all finite,
/// non-decreasing, and a non-empty domain `t_p < t_n`
/// (`n = num_control`).
///
/// # Errors
/// [`TrajectoryError::DegreeTooHigh`] if `num_control < degree + 1`,
/// [`TrajectoryError::KnotCount`], [`TrajectoryError::NonFinite`],
/// [`TrajectoryError::NonMonotoneKnots`] or
/// [`TrajectoryError::EmptyKnotDomain`].
pub fn validate_knots(knots: &[f64], degree: usize, num_control: usize) -> Result<()> {
    let needed = degree.checked_add(1).ok_or(TrajectoryError::Overflow)?;
    if num_control < needed {
        return Err(TrajectoryError::DegreeTooHigh {
            degree,
            needed,
            points: num_control,
        });
    }
    let expected = num_control
        .checked_add(needed)
        .ok_or(TrajectoryError::Overflow)?;
    if knots.len() != expected {
        return Err(TrajectoryError::KnotCount {
            expected,
            got: knots.len(),
        });
    }
    if knots.iter().any(|x| !x.is_finite()) {
        return Err(TrajectoryError::NonFinite { what: "knots" });
    }
    if let Some(i) = (1..knots.len()).find(|&i| knots[i] < knots[i - 1]) {
        return Err(TrajectoryError::NonMonotoneKnots { index: i });
    }
    if knots[degree] >= knots[num_control] {
        return Err(TrajectoryError::EmptyKnotDomain);
    }
    Ok(())
}
