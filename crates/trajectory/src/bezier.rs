//! Bézier curves of any degree and dimension (thesis Eq. 4.7–4.8):
//! `C(t) = Σ_{i=0..n} B_{i,n}(t)·p_i` with the Bernstein polynomials
//! `B_{i,n}(t) = C(n, i)(1 − t)^(n−i) t^i`.

use nalgebra::SVector;

use crate::arc_length::integrate;
use crate::error::Result;
use crate::grid::{check_count, linspace_unchecked};
use crate::lerp::clamp01;
use crate::points::{check_out, flatten, norm, AsCoords};

/// The binomial coefficient `C(n, k)` as `f64`; 0 for `k > n`.
///
/// Computed multiplicatively (exact while the result stays below 2^53); it
/// overflows to infinity for very large `n` (around `n > 1020` near
/// `k = n/2`).
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut c = 1.0_f64;
    for j in 0..k {
        // C(n, j + 1) = C(n, j)·(n − j)/(j + 1): every partial result is an
        // integer, so this stays exact as long as it fits the mantissa.
        c = c * (n - j) as f64 / (j + 1) as f64;
    }
    c
}

/// The Bernstein polynomial `B_{i,n}(t) = C(n, i)(1 − t)^(n−i) t^i`
/// (Eq. 4.8), with `0⁰ = 1`; 0 for `i > n`.
///
/// `t` is not clamped (the polynomial is evaluated as written); NaN `t` gives
/// NaN.
pub fn bernstein(n: usize, i: usize, t: f64) -> f64 {
    if i > n {
        return 0.0;
    }
    binomial(n, i) * powu(1.0 - t, n - i) * powu(t, i)
}

/// `x^k` for any `usize` exponent (`powi` takes `i32`).
fn powu(x: f64, k: usize) -> f64 {
    match i32::try_from(k) {
        Ok(k) => x.powi(k),
        Err(_) => x.powf(k as f64),
    }
}

/// A Bézier curve: `n + 1` control points of one dimension give degree `n`.
///
/// The curve is defined on `t ∈ [0, 1]`; every evaluation clamps `t` to that
/// interval, and a NaN `t` gives NaN coordinates. Control points are stored
/// flat (see [`crate::AsCoords`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Bezier {
    dim: usize,
    points: Vec<f64>,
}

impl Bezier {
    /// A Bézier curve with the given control points (the first and last are
    /// the curve's end points).
    ///
    /// A single point gives the constant curve of degree 0.
    ///
    /// # Errors
    /// [`TrajectoryError::EmptyPoints`](crate::TrajectoryError::EmptyPoints), [`TrajectoryError::ZeroDimension`](crate::TrajectoryError::ZeroDimension),
    /// [`TrajectoryError::LengthMismatch`](crate::TrajectoryError::LengthMismatch) for points of differing
    /// dimension, [`TrajectoryError::NonFinite`](crate::TrajectoryError::NonFinite) for non-finite coordinates.
    pub fn new<P: AsCoords>(control_points: &[P]) -> Result<Self> {
        let (dim, points) = flatten(control_points, "control point")?;
        Ok(Self { dim, points })
    }

    /// Degree `n` (number of control points − 1).
    pub fn degree(&self) -> usize {
        self.num_control_points() - 1
    }

    /// Dimension of the points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of control points.
    pub fn num_control_points(&self) -> usize {
        self.points.len() / self.dim
    }

    /// Control point `i`, or `None` past the last.
    pub fn control_point(&self, i: usize) -> Option<&[f64]> {
        self.points.chunks_exact(self.dim).nth(i)
    }

    /// The control points in order.
    pub fn control_points(&self) -> impl Iterator<Item = &[f64]> + '_ {
        self.points.chunks_exact(self.dim)
    }

    /// All control-point coordinates, point after point.
    pub fn control_points_flat(&self) -> &[f64] {
        &self.points
    }

    /// The point at `t` by the de Casteljau algorithm (repeated LERP of the
    /// control polygon), the numerically stable method. Allocates one
    /// scratch copy of the control points; use [`Bezier::eval_into`] to avoid
    /// allocation.
    pub fn eval(&self, t: f64) -> Vec<f64> {
        self.eval_de_casteljau(t)
    }

    /// The point at `t` by de Casteljau's algorithm (allocates scratch).
    pub fn eval_de_casteljau(&self, t: f64) -> Vec<f64> {
        let t = clamp01(t);
        let mut work = self.points.clone();
        let n = self.num_control_points();
        let d = self.dim;
        for level in 1..n {
            for i in 0..n - level {
                for k in 0..d {
                    let a = work[i * d + k];
                    let b = work[(i + 1) * d + k];
                    work[i * d + k] = (1.0 - t) * a + t * b;
                }
            }
        }
        work.truncate(d);
        work
    }

    /// The point at `t` as the explicit Bernstein sum of Eq. 4.7, written into
    /// `out` without allocating.
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`](crate::TrajectoryError::LengthMismatch) if `out.len() != dim`.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        check_out(out, self.dim)?;
        let t = clamp01(t);
        out.fill(0.0);
        let n = self.degree();
        // Running binomial coefficient and power of t; (1 − t)^(n − i) by powu.
        let mut binom = 1.0;
        let mut t_pow = 1.0;
        for (i, p) in self.points.chunks_exact(self.dim).enumerate() {
            let b = binom * t_pow * powu(1.0 - t, n - i);
            for (o, &c) in out.iter_mut().zip(p) {
                *o += b * c;
            }
            binom = binom * (n - i) as f64 / (i + 1) as f64;
            t_pow *= t;
        }
        Ok(())
    }

    /// Allocating form of [`Bezier::eval_into`] (the Bernstein sum).
    pub fn eval_bernstein(&self, t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.dim];
        // Cannot fail: `out` has the curve's dimension.
        let _ = self.eval_into(t, &mut out);
        out
    }

    /// The point at `t` as a fixed-size vector (e.g. `D = 3`).
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`](crate::TrajectoryError::LengthMismatch) if `D != dim`.
    pub fn eval_vector<const D: usize>(&self, t: f64) -> Result<SVector<f64, D>> {
        let mut v = SVector::<f64, D>::zeros();
        self.eval_into(t, v.as_mut_slice())?;
        Ok(v)
    }

    /// The hodograph: the degree-`(n − 1)` Bézier curve `C'(t)` with control
    /// points `n·(p_{i+1} − p_i)`. The derivative of a degree-0 curve is the
    /// constant zero curve (degree 0).
    pub fn derivative(&self) -> Bezier {
        let n = self.num_control_points();
        let d = self.dim;
        if n == 1 {
            return Bezier {
                dim: d,
                points: vec![0.0; d],
            };
        }
        let scale = (n - 1) as f64;
        let points = (0..(n - 1) * d)
            .map(|j| scale * (self.points[j + d] - self.points[j]))
            .collect();
        Bezier { dim: d, points }
    }

    /// The `order`-th derivative at `t` (order 0 is the point itself; orders
    /// above the degree give zeros).
    pub fn eval_derivative(&self, t: f64, order: usize) -> Vec<f64> {
        let mut curve = self.clone();
        for _ in 0..order.min(self.degree() + 1) {
            curve = curve.derivative();
        }
        curve.eval(t)
    }

    /// `n` points at `t = linspace(0, 1, n)`, as the thesis samples curves.
    ///
    /// # Errors
    /// [`TrajectoryError::TooManySamples`](crate::TrajectoryError::TooManySamples) above [`crate::MAX_SAMPLES`].
    pub fn sample(&self, n: usize) -> Result<Vec<Vec<f64>>> {
        check_count(n)?;
        Ok(linspace_unchecked(0.0, 1.0, n)
            .into_iter()
            .map(|t| self.eval(t))
            .collect())
    }

    /// Arc length over `[0, 1]` with the default tolerance
    /// ([`crate::DEFAULT_ARC_LENGTH_TOLERANCE`]).
    pub fn arc_length(&self) -> f64 {
        self.arc_length_with_tolerance(crate::DEFAULT_ARC_LENGTH_TOLERANCE)
    }

    /// Arc length `∫_0^1 ‖C'(t)‖ dt` by [`crate::integrate`] with absolute
    /// tolerance `tol` (see there for its exact meaning and NaN cases).
    pub fn arc_length_with_tolerance(&self, tol: f64) -> f64 {
        let hodograph = self.derivative();
        let mut buf = vec![0.0; self.dim];
        integrate(
            |t| {
                let _ = hodograph.eval_into(t, &mut buf);
                norm(&buf)
            },
            0.0,
            1.0,
            tol,
        )
    }

    /// The same curve as a clamped B-spline (knots `n + 1` zeros then `n + 1`
    /// ones).
    pub fn to_bspline(&self) -> crate::BSpline {
        let n = self.degree();
        let mut knots = vec![0.0; n + 1];
        knots.resize(2 * n + 2, 1.0);
        crate::BSpline::from_parts_unchecked(n, knots, self.dim, self.points.clone())
    }
}
