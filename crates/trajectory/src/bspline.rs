//! B-spline curves of any degree and dimension (thesis Eq. 4.9):
//! `C(t) = Σ_j N_{j,p}(t)·P_j`.

use nalgebra::SVector;

use crate::arc_length::integrate;
use crate::basis::{basis_derivatives_at_span, basis_function, find_span_n, with_scratch};
use crate::error::{Result, TrajectoryError};
use crate::grid::{check_count, linspace_unchecked};
use crate::knots::{generate_knot_vector_flat, validate_knots, KnotMethod};
use crate::points::{check_out, flatten, norm, AsCoords};

/// A B-spline curve: degree `p`, knots `t_0 ≤ … ≤ t_{n+p}` and `n` control
/// points of one dimension.
///
/// The curve is defined on its domain `[t_p, t_n]` (`[0, 1]` for the knot
/// vectors this crate generates). Every evaluation clamps the parameter to
/// the domain; a NaN parameter gives NaN coordinates. Basis conventions
/// (half-open spans, closed at the domain end, `0/0 := 0`) are those of
/// [`crate::basis_function`]. Knot vectors need not be clamped; any
/// non-decreasing vector with a non-empty domain is accepted.
///
/// The fast evaluation methods ([`BSpline::eval_into`],
/// [`BSpline::eval_derivative_into`]) do not allocate for degrees up to
/// [`crate::MAX_STACK_DEGREE`].
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline {
    degree: usize,
    knots: Vec<f64>,
    dim: usize,
    points: Vec<f64>,
}

impl BSpline {
    /// A B-spline from its degree, knot vector and control points.
    ///
    /// # Errors
    /// Point errors as [`crate::Bezier::new`]; knot errors as
    /// [`crate::validate_knots`] (too few control points for the degree,
    /// wrong knot count, non-finite or decreasing knots, empty domain).
    pub fn new<P: AsCoords>(degree: usize, knots: Vec<f64>, control_points: &[P]) -> Result<Self> {
        let (dim, points) = flatten(control_points, "control point")?;
        Self::from_flat(degree, knots, dim, points)
    }

    /// A B-spline from control points stored flat (point `i` at
    /// `points[i * dim..(i + 1) * dim]`).
    ///
    /// # Errors
    /// [`TrajectoryError::ZeroDimension`], [`TrajectoryError::EmptyPoints`],
    /// [`TrajectoryError::LengthMismatch`] if `points.len()` is not a
    /// multiple of `dim`, [`TrajectoryError::NonFinite`], and the knot
    /// errors of [`BSpline::new`].
    pub fn from_flat(degree: usize, knots: Vec<f64>, dim: usize, points: Vec<f64>) -> Result<Self> {
        if dim == 0 {
            return Err(TrajectoryError::ZeroDimension);
        }
        if points.is_empty() {
            return Err(TrajectoryError::EmptyPoints);
        }
        let count = points.len() / dim;
        if count * dim != points.len() {
            return Err(TrajectoryError::LengthMismatch {
                what: "flat control points",
                expected: (count + 1) * dim,
                got: points.len(),
            });
        }
        if points.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                what: "control point",
            });
        }
        validate_knots(&knots, degree, count)?;
        Ok(Self::from_parts_unchecked(degree, knots, dim, points))
    }

    /// The thesis's B-spline object: `control_points` with the knot vector
    /// generated from them by `method` ([`crate::generate_knot_vector`]).
    /// The curve approximates the control points; it passes through the first
    /// and last.
    ///
    /// # Errors
    /// Those of [`crate::generate_knot_vector`] (degree 0, too few points,
    /// coincident points for chord-length/centripetal, ...).
    pub fn with_knot_method<P: AsCoords>(
        degree: usize,
        control_points: &[P],
        method: KnotMethod,
    ) -> Result<Self> {
        let (dim, points) = flatten(control_points, "control point")?;
        let knots = generate_knot_vector_flat(dim, &points, degree, method)?;
        Ok(Self::from_parts_unchecked(degree, knots, dim, points))
    }

    /// Assembles a spline whose parts are already known to be valid.
    pub(crate) fn from_parts_unchecked(
        degree: usize,
        knots: Vec<f64>,
        dim: usize,
        points: Vec<f64>,
    ) -> Self {
        Self {
            degree,
            knots,
            dim,
            points,
        }
    }

    /// Degree `p`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knot vector.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Dimension of the control points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of control points `n`.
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

    /// The parametric domain `(t_p, t_n)`.
    pub fn domain(&self) -> (f64, f64) {
        (
            self.knots[self.degree],
            self.knots[self.num_control_points()],
        )
    }

    /// Whether the first `p + 1` knots are equal and so are the last `p + 1`
    /// (then the curve starts at the first control point and ends at the
    /// last).
    pub fn is_clamped(&self) -> bool {
        let p = self.degree;
        let m = self.knots.len();
        self.knots[..=p].iter().all(|&k| k == self.knots[0])
            && self.knots[m - p - 1..]
                .iter()
                .all(|&k| k == self.knots[m - 1])
    }

    /// The point at `t`, written into `out` without allocating (for degrees up
    /// to [`crate::MAX_STACK_DEGREE`]): knot-span search and the `p + 1`
    /// non-zero basis functions (de Boor's triangular scheme).
    ///
    /// `t` is clamped to the domain; a NaN `t` fills `out` with NaN.
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`] if `out.len() != dim`.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        self.eval_derivative_into(t, 0, out)
    }

    /// The `order`-th derivative `C^{(k)}(t)` into `out` (order 0 is the
    /// point), without allocating for degrees up to
    /// [`crate::MAX_STACK_DEGREE`].
    ///
    /// Orders above the degree give zeros. At an interior knot where the
    /// derivative is discontinuous the right-hand value is returned (the
    /// left-hand one at the domain end). `t` is clamped to the domain; a NaN
    /// `t` fills `out` with NaN.
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`] if `out.len() != dim`.
    pub fn eval_derivative_into(&self, t: f64, order: usize, out: &mut [f64]) -> Result<()> {
        check_out(out, self.dim)?;
        let n = self.num_control_points();
        let Some(span) = find_span_n(&self.knots, self.degree, n, t) else {
            // The domain is non-empty by construction, so only NaN gets here.
            out.fill(f64::NAN);
            return Ok(());
        };
        let (start, end) = self.domain();
        let t = t.clamp(start, end);
        let p = self.degree;
        let d = self.dim;
        with_scratch(p, |w, left, right| {
            basis_derivatives_at_span(&self.knots, p, span, t, order, w, left, right);
            out.fill(0.0);
            let first = span - p;
            for (j, &b) in w.iter().enumerate() {
                let base = (first + j) * d;
                for (o, &c) in out.iter_mut().zip(&self.points[base..base + d]) {
                    *o += b * c;
                }
            }
        });
        Ok(())
    }

    /// Allocating form of [`BSpline::eval_into`].
    pub fn eval(&self, t: f64) -> Vec<f64> {
        self.eval_derivative(t, 0)
    }

    /// Allocating form of [`BSpline::eval_derivative_into`].
    pub fn eval_derivative(&self, t: f64, order: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.dim];
        // Cannot fail: `out` has the curve's dimension.
        let _ = self.eval_derivative_into(t, order, &mut out);
        out
    }

    /// The point at `t` as a fixed-size vector (e.g. `D = 3`).
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`] if `D != dim`.
    pub fn eval_vector<const D: usize>(&self, t: f64) -> Result<SVector<f64, D>> {
        let mut v = SVector::<f64, D>::zeros();
        self.eval_into(t, v.as_mut_slice())?;
        Ok(v)
    }

    /// The point at `t` as the literal sum of Eq. 4.9 over all control
    /// points with each `N_{j,p}(t)` from the Cox–de Boor recursion
    /// ([`crate::basis_function`]): the thesis's method, `O(n·p²)` per
    /// point. Same clamping and NaN behaviour as [`BSpline::eval_into`];
    /// equal to it to rounding error.
    pub fn eval_cox_de_boor(&self, t: f64) -> Vec<f64> {
        if t.is_nan() {
            return vec![f64::NAN; self.dim];
        }
        let (start, end) = self.domain();
        let t = t.clamp(start, end);
        let mut out = vec![0.0; self.dim];
        for (j, p) in self.control_points().enumerate() {
            let b = basis_function(&self.knots, j, self.degree, t);
            if b != 0.0 {
                for (o, &c) in out.iter_mut().zip(p) {
                    *o += b * c;
                }
            }
        }
        out
    }

    /// The derivative curve: degree `p − 1`, the knot vector without its
    /// first and last knot, and control points
    /// `Q_i = p/(t_{i+p+1} − t_{i+1})·(P_{i+1} − P_i)` (`0/0 := 0` for
    /// repeated knots). The derivative of a degree-0 spline is the zero
    /// spline on the same knots.
    pub fn derivative(&self) -> BSpline {
        let p = self.degree;
        let d = self.dim;
        let n = self.num_control_points();
        if p == 0 {
            return Self::from_parts_unchecked(0, self.knots.clone(), d, vec![0.0; n * d]);
        }
        let mut points = Vec::with_capacity((n - 1) * d);
        for i in 0..n - 1 {
            let denom = self.knots[i + p + 1] - self.knots[i + 1];
            let c = if denom > 0.0 { p as f64 / denom } else { 0.0 };
            for k in 0..d {
                points.push(c * (self.points[(i + 1) * d + k] - self.points[i * d + k]));
            }
        }
        let knots = self.knots[1..self.knots.len() - 1].to_vec();
        Self::from_parts_unchecked(p - 1, knots, d, points)
    }

    /// The `order`-th derivative curve ([`BSpline::derivative`] applied
    /// `order` times; order 0 is a copy).
    pub fn derivative_of_order(&self, order: usize) -> BSpline {
        let mut c = self.clone();
        for _ in 0..order {
            if c.degree == 0 && c.points.iter().all(|&x| x == 0.0) {
                break;
            }
            c = c.derivative();
        }
        c
    }

    /// `n` points at `linspace(t_p, t_n, n)`, as the thesis samples its
    /// curves (its `N`).
    ///
    /// # Errors
    /// [`TrajectoryError::TooManySamples`] above [`crate::MAX_SAMPLES`].
    pub fn sample(&self, n: usize) -> Result<Vec<Vec<f64>>> {
        check_count(n)?;
        let (a, b) = self.domain();
        Ok(linspace_unchecked(a, b, n)
            .into_iter()
            .map(|t| self.eval(t))
            .collect())
    }

    /// Arc length over the domain with the default tolerance
    /// ([`crate::DEFAULT_ARC_LENGTH_TOLERANCE`]).
    pub fn arc_length(&self) -> f64 {
        self.arc_length_with_tolerance(crate::DEFAULT_ARC_LENGTH_TOLERANCE)
    }

    /// Arc length `∫ ‖C'(t)‖ dt` over the domain, integrated knot span by
    /// knot span (the speed is smooth inside each) with [`crate::integrate`];
    /// `tol` is the absolute tolerance for the whole curve, shared among the
    /// spans in proportion to their width.
    pub fn arc_length_with_tolerance(&self, tol: f64) -> f64 {
        let (start, end) = self.domain();
        let width = end - start;
        let n = self.num_control_points();
        let mut buf = vec![0.0; self.dim];
        let mut total = 0.0;
        for k in self.degree..n {
            let (a, b) = (self.knots[k], self.knots[k + 1]);
            if b <= a {
                continue;
            }
            total += integrate(
                |t| {
                    // Evaluate inside the span so that a derivative jump at
                    // its ends is seen from the inside.
                    let t = t.clamp(a, b);
                    let _ = self.eval_derivative_into(t, 1, &mut buf);
                    norm(&buf)
                },
                a,
                b,
                tol * (b - a) / width,
            );
        }
        total
    }
}
