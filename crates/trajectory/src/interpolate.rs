//! Global B-spline interpolation through given points (The NURBS Book,
//! Algorithm A9.1).

use nalgebra::DMatrix;

use crate::basis::{basis_at_span, find_span_n, with_scratch};
use crate::bspline::BSpline;
use crate::error::{Result, TrajectoryError};
use crate::knots::{
    check_degree_for_points, knot_vector_by_averaging, parameters_flat, KnotMethod,
};
use crate::points::{flatten, AsCoords};

impl BSpline {
    /// The clamped B-spline of degree `degree` that passes through every one
    /// of `points` (global interpolation, The NURBS Book A9.1).
    ///
    /// 1. Parameters `u_k` by `method` ([`crate::parameters`]);
    /// 2. knots by de Boor averaging ([`crate::knot_vector_by_averaging`]),
    ///    the same vector as [`crate::generate_knot_vector`];
    /// 3. control points from the `N × N` system `Σ_i N_{i,p}(u_k)·P_i = Q_k`,
    ///    solved by LU decomposition with partial pivoting.
    ///
    /// `C(u_k) = Q_k` then holds to rounding error, and exactly at the two
    /// ends (the first and last control points are the first and last
    /// points). `N == degree + 1` gives the interpolating Bézier curve.
    ///
    /// # Errors
    /// Point errors as [`crate::Bezier::new`];
    /// [`TrajectoryError::DegreeTooLow`] for degree 0;
    /// [`TrajectoryError::DegreeTooHigh`] for fewer than `degree + 1`
    /// points; [`TrajectoryError::CoincidentPoints`] if two consecutive
    /// points coincide under chord-length or centripetal parameters (repeated
    /// parameters make the system singular);
    /// [`TrajectoryError::SingularSystem`] if the solve fails or gives
    /// non-finite control points.
    pub fn interpolate<P: AsCoords>(
        points: &[P],
        degree: usize,
        method: KnotMethod,
    ) -> Result<Self> {
        let (dim, data) = flatten(points, "point")?;
        let count = data.len() / dim;
        check_degree_for_points(degree, count)?;
        let u = parameters_flat(dim, &data, method)?;
        if u.windows(2).any(|w| w[1] <= w[0]) {
            return Err(TrajectoryError::CoincidentPoints);
        }
        let knots = knot_vector_by_averaging(&u, degree)?;

        let mut a = DMatrix::<f64>::zeros(count, count);
        with_scratch(degree, |basis, left, right| {
            for (row, &uk) in u.iter().enumerate() {
                // `uk` lies in the (non-empty) domain, so a span exists.
                if let Some(span) = find_span_n(&knots, degree, count, uk) {
                    basis_at_span(&knots, degree, span, uk, basis, left, right);
                    for (j, &b) in basis.iter().enumerate() {
                        a[(row, span - degree + j)] = b;
                    }
                }
            }
        });
        let rhs = DMatrix::<f64>::from_row_slice(count, dim, &data);
        let singular = TrajectoryError::SingularSystem {
            what: "interpolation",
        };
        let x = a.lu().solve(&rhs).ok_or(singular.clone())?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(singular);
        }
        let mut control = Vec::with_capacity(count * dim);
        for i in 0..count {
            control.extend(x.row(i).iter());
        }
        // The end rows of the system are unit vectors (clamped knots), so
        // these are the exact solution; pin them against rounding.
        control[..dim].copy_from_slice(&data[..dim]);
        let last = (count - 1) * dim;
        control[last..].copy_from_slice(&data[last..]);
        Ok(Self::from_parts_unchecked(degree, knots, dim, control))
    }
}
