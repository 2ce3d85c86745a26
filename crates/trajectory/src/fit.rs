//! Least-squares fit of a B-spline with fewer control points than data
//! points: the thesis's `Optimize_Control_Points(M)` (THESIS_CODE §7.5),
//! after geometrictools' "B-Spline Curve Least Squares Fit".

use nalgebra::DMatrix;

use crate::basis::{basis_at_span, find_span_n, with_scratch};
use crate::bspline::BSpline;
use crate::error::{Result, TrajectoryError};
use crate::grid::linspace_unchecked;
use crate::knots::{generate_knot_vector_flat, knot_vector_by_averaging, KnotMethod};
use crate::points::{flatten, AsCoords};

impl BSpline {
    /// A degree-`degree` B-spline with `num_control` (= M) control points
    /// fitted to `points` (N_P of them) by least squares, exactly as the
    /// thesis's code does it:
    ///
    /// 1. knots for the M unknowns: [`KnotMethod::UniformlySpaced`]
    ///    parameters with de Boor averaging;
    /// 2. sample parameters `x_i = linspace(t_0, t_last, N_P)` (uniform,
    ///    whatever the spacing of the points);
    /// 3. `Q = argmin ‖A·Q − P‖` with `A_ij = N_{j,p}(x_i)`, solved by QR
    ///    decomposition (the same solution as the thesis's normal equations
    ///    `(AᵀA)⁻¹AᵀP`, better conditioned);
    /// 4. `Q_0 := P_0` and `Q_{M−1} := P_{N_P−1}`, so the curve starts and
    ///    ends at the data's end points.
    ///
    /// The result keeps the knots of step 1. With `degree = 3` and `M = 4`
    /// these are `[0,0,0,0,1,1,1,1]`: the fit is a cubic Bézier curve.
    ///
    /// # Errors
    /// Point errors as [`crate::Bezier::new`];
    /// [`TrajectoryError::DegreeTooLow`] for degree 0;
    /// [`TrajectoryError::ControlPointCountOutOfRange`] unless
    /// `max(degree + 1, 2) ≤ M ≤ N_P − 1` (the thesis's `M < N_P`, `M > n`,
    /// `M ≠ 1`); [`TrajectoryError::SingularSystem`] if `A` is
    /// rank-deficient or the solution is not finite.
    pub fn least_squares_fit<P: AsCoords>(
        points: &[P],
        degree: usize,
        num_control: usize,
    ) -> Result<Self> {
        let (dim, data) = flatten(points, "point")?;
        let (knots, control) = fit_flat(dim, &data, degree, num_control)?;
        Ok(Self::from_parts_unchecked(degree, knots, dim, control))
    }

    /// [`BSpline::least_squares_fit`] followed, as in the thesis's
    /// `Optimize_Control_Points`, by building the returned spline from the
    /// fitted control points with *the original curve's knot method*:
    /// its knot vector is [`crate::generate_knot_vector`]`(Q, degree,
    /// method)`, not the uniform knots the fit was computed on.
    ///
    /// For `M = degree + 1` (no interior knots) both are the Bézier knot
    /// vector and the result equals [`BSpline::least_squares_fit`]. For larger
    /// `M` and a method other than [`KnotMethod::UniformlySpaced`] the curve
    /// is no longer the least-squares optimum for its own knots; this
    /// reproduces the thesis's path smoothing (`n = 3`, `M = 4`,
    /// chord length).
    ///
    /// # Errors
    /// As [`BSpline::least_squares_fit`], plus those of
    /// [`crate::generate_knot_vector`] for the fitted points (e.g.
    /// [`TrajectoryError::CoincidentPoints`]).
    pub fn optimize_control_points<P: AsCoords>(
        points: &[P],
        degree: usize,
        num_control: usize,
        method: KnotMethod,
    ) -> Result<Self> {
        let (dim, data) = flatten(points, "point")?;
        let (_, control) = fit_flat(dim, &data, degree, num_control)?;
        let knots = generate_knot_vector_flat(dim, &control, degree, method)?;
        Ok(Self::from_parts_unchecked(degree, knots, dim, control))
    }
}

/// Returns the uniform knots and the fitted control points (flat).
fn fit_flat(dim: usize, data: &[f64], degree: usize, m: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    if degree == 0 {
        return Err(TrajectoryError::DegreeTooLow {
            what: "least-squares fit",
            min: 1,
            degree,
        });
    }
    let count = data.len() / dim;
    let min = degree.saturating_add(1).max(2);
    let max = count.saturating_sub(1);
    if m < min || m > max {
        return Err(TrajectoryError::ControlPointCountOutOfRange { m, min, max });
    }
    let knots = knot_vector_by_averaging(&linspace_unchecked(0.0, 1.0, m), degree)?;
    let xs = linspace_unchecked(knots[0], knots[knots.len() - 1], count);

    let mut a = DMatrix::<f64>::zeros(count, m);
    with_scratch(degree, |basis, left, right| {
        for (row, &x) in xs.iter().enumerate() {
            if let Some(span) = find_span_n(&knots, degree, m, x) {
                basis_at_span(&knots, degree, span, x, basis, left, right);
                for (j, &b) in basis.iter().enumerate() {
                    a[(row, span - degree + j)] = b;
                }
            }
        }
    });
    let mut rhs = DMatrix::<f64>::from_row_slice(count, dim, data);
    let singular = TrajectoryError::SingularSystem {
        what: "least-squares",
    };
    let qr = a.qr();
    let r = qr.r();
    let diag_max = r.diagonal().iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
    let rank_tol = diag_max * (m as f64) * f64::EPSILON;
    // A is finite, so R is too; non-finite solutions are caught below.
    if diag_max <= 0.0 || r.diagonal().iter().any(|x| x.abs() <= rank_tol) {
        return Err(singular);
    }
    qr.q_tr_mul(&mut rhs);
    let top = rhs.rows(0, m).into_owned();
    let q = r.solve_upper_triangular(&top).ok_or(singular.clone())?;
    if q.iter().any(|v| !v.is_finite()) {
        return Err(singular);
    }
    let mut control = Vec::with_capacity(m * dim);
    for i in 0..m {
        control.extend(q.row(i).iter());
    }
    control[..dim].copy_from_slice(&data[..dim]);
    let last = (m - 1) * dim;
    control[last..].copy_from_slice(&data[(count - 1) * dim..]);
    Ok((knots, control))
}
