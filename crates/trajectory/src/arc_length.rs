//! Numerical arc length, thesis Eq. 4.6: `L = ∫ ‖C'(t)‖ dt`.
//!
//! The integral is computed by adaptive Gauss–Legendre quadrature (5 nodes
//! per panel, exact for polynomials up to degree 9). A panel is split in two
//! until the two-halves estimate agrees with the whole-panel estimate to
//! within that panel's share of the tolerance; the total number of panels is
//! capped so that every call terminates quickly, whatever the integrand.

use crate::points::{distance, AsCoords};

/// Default absolute tolerance of the arc-length functions of this crate.
pub const DEFAULT_ARC_LENGTH_TOLERANCE: f64 = 1e-10;

/// Most panels one call of [`integrate`] evaluates before it accepts what it
/// has (each panel costs 5 integrand evaluations).
pub const MAX_PANELS: usize = 1 << 14;

// Nodes and weights of 5-point Gauss–Legendre quadrature on [-1, 1].
const GL_NODES: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
const GL_WEIGHTS: [f64; 5] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];

fn gauss_legendre<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> f64 {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut sum = 0.0;
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
        sum += w * f(mid + half * x);
    }
    sum * half
}

/// `∫_a^b f(x) dx` by adaptive Gauss–Legendre quadrature.
///
/// * The estimate is accepted panel by panel when the difference between the
///   panel's estimate and the sum of its halves is at most
///   `tol · (panel width)/(b − a)`, or at most `4ε` relative to the panel's
///   value (so that a tolerance below rounding level cannot force endless
///   refinement). The absolute error is then typically far below `tol`
///   for smooth integrands.
/// * At most [`MAX_PANELS`] panels are evaluated; past that the current
///   estimates are accepted as they are.
/// * `a == b` gives 0 and `b < a` gives the negated integral from `b` to `a`.
/// * A non-finite bound, a NaN `tol`, or an integrand that returns a
///   non-finite value anywhere it is evaluated gives NaN (infinite values are
///   not propagated as infinities). A non-positive `tol` asks for the most
///   accuracy the panel budget allows.
pub fn integrate<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, tol: f64) -> f64 {
    if !a.is_finite() || !b.is_finite() || tol.is_nan() {
        return f64::NAN;
    }
    if a == b {
        return 0.0;
    }
    if b < a {
        return -integrate(f, b, a, tol);
    }
    let width = b - a;
    if !width.is_finite() {
        return f64::NAN;
    }
    let tol = tol.max(0.0);
    let whole = gauss_legendre(&mut f, a, b);
    if !whole.is_finite() {
        return f64::NAN;
    }
    let mut stack = vec![(a, b, whole)];
    let mut panels = 1_usize;
    let mut total = 0.0;
    while let Some((l, r, estimate)) = stack.pop() {
        let m = 0.5 * (l + r);
        let left = gauss_legendre(&mut f, l, m);
        let right = gauss_legendre(&mut f, m, r);
        panels += 2;
        let refined = left + right;
        if !refined.is_finite() {
            return f64::NAN;
        }
        let diff = (refined - estimate).abs();
        let local = tol * ((r - l) / width);
        let converged = diff <= local || diff <= 4.0 * f64::EPSILON * refined.abs();
        // Panels that can no longer be halved are accepted as well.
        if converged || panels >= MAX_PANELS || m <= l || m >= r {
            total += refined;
        } else {
            stack.push((m, r, right));
            stack.push((l, m, left));
        }
    }
    total
}

/// Length of the polyline through `points`, `Σ ‖p_{i+1} − p_i‖`.
///
/// Fewer than two points give 0. Points of differing dimension are compared
/// on their common leading coordinates. Non-finite coordinates propagate
/// (NaN or infinity).
pub fn polyline_length<P: AsCoords>(points: &[P]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].coords(), w[1].coords());
            let n = a.len().min(b.len());
            distance(&a[..n], &b[..n])
        })
        .sum()
}
