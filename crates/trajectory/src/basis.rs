//! B-spline basis functions (thesis Eq. 4.10–4.11).
//!
//! Two ways to evaluate them:
//!
//! * [`basis_function`]: one `N_{i,p}(t)` by the Cox–de Boor recursion, the
//!   definition itself (reference path, `O(p²)` per function);
//! * [`nonzero_basis_into`] / [`nonzero_basis_derivatives_into`]: the `p + 1`
//!   functions that can be non-zero at `t`, found by a binary search for the
//!   knot span and the triangular scheme of de Boor (The NURBS Book, A2.2),
//!   and their derivatives of any order. These do not allocate for degrees up
//!   to [`MAX_STACK_DEGREE`]: their scratch space lives in fixed-size stack
//!   arrays. Higher degrees fall back to one heap allocation per call.
//!
//! Conventions, for a knot vector `t_0 ≤ … ≤ t_m` and degree `p` (so
//! `n = m − p` basis functions and the domain `[t_p, t_n]`):
//!
//! * `N_{j,0}` is the indicator of the half-open interval `[t_j, t_{j+1})`,
//!   except at the end of the domain `t = t_n`, where only the last
//!   non-empty interval ending at `t_n` counts, closed on the right. So the
//!   curve's last point is included and every value at `t_n` is the limit
//!   from the left. (For clamped knots `t_n` is the last knot, as in the
//!   thesis's code.)
//! * Terms `0/0` of the recursion (repeated knots) are taken as 0.

use crate::error::{Result, TrajectoryError};

/// Largest degree whose basis evaluation runs entirely in stack arrays.
pub const MAX_STACK_DEGREE: usize = 31;
const STACK_LEN: usize = MAX_STACK_DEGREE + 1;

/// Runs `f` with three zeroed scratch slices of length `degree + 1`, on the
/// stack when `degree <= MAX_STACK_DEGREE`.
///
/// `degree + 1` must not overflow (callers have `degree < knots.len()`).
pub(crate) fn with_scratch<R>(
    degree: usize,
    f: impl FnOnce(&mut [f64], &mut [f64], &mut [f64]) -> R,
) -> R {
    let len = degree + 1;
    if len <= STACK_LEN {
        let mut a = [0.0; STACK_LEN];
        let mut b = [0.0; STACK_LEN];
        let mut c = [0.0; STACK_LEN];
        f(&mut a[..len], &mut b[..len], &mut c[..len])
    } else {
        let mut v = vec![0.0; 3 * len];
        let (a, rest) = v.split_at_mut(len);
        let (b, c) = rest.split_at_mut(len);
        f(a, b, c)
    }
}

/// Number of basis functions `n = len − p − 1`, if at least `p + 1`.
fn count(knots: &[f64], degree: usize) -> Option<usize> {
    let n = knots.len().checked_sub(degree)?.checked_sub(1)?;
    (n > degree).then_some(n)
}

/// The knot span `k` (with `t_k ≤ t < t_{k+1}`, `p ≤ k ≤ n − 1`) that holds
/// `t`, under the conventions of this module.
///
/// * `t` outside the domain `[t_p, t_n]` is clamped to it first;
/// * at `t = t_n` the last non-empty span is returned;
/// * `None` for a NaN `t`, or if the knot vector has fewer than `2p + 2`
///   knots, or an empty domain (`t_p == t_n`).
///
/// The knots are not otherwise checked: for a decreasing or non-finite
/// vector the result is some index in `[p, n − 1]` (never a panic).
pub fn find_span(knots: &[f64], degree: usize, t: f64) -> Option<usize> {
    let n = count(knots, degree)?;
    find_span_n(knots, degree, n, t)
}

pub(crate) fn find_span_n(knots: &[f64], degree: usize, n: usize, t: f64) -> Option<usize> {
    let (start, end) = (knots[degree], knots[n]);
    // Written out so that NaN knots also count as an empty domain.
    if t.is_nan() || start.is_nan() || end.is_nan() || start >= end {
        return None;
    }
    if t >= end {
        // Largest k with t_k < t_n: the last non-empty span.
        let mut k = n - 1;
        while k > degree && knots[k] >= end {
            k -= 1;
        }
        return Some(k);
    }
    if t <= start {
        // Largest k with t_k <= t_p (skips empty spans at the start).
        let mut k = degree;
        while k + 1 < n && knots[k + 1] <= start {
            k += 1;
        }
        return Some(k);
    }
    // Largest k in [p, n − 1] with t_k <= t: binary search on [lo, hi).
    let (mut lo, mut hi) = (degree, n);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if knots[mid] <= t {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// Fills `n[0..=p]` with `N_{span−p+j, p}(t)` (The NURBS Book, A2.2).
/// `t` must lie in the (non-empty) span.
pub(crate) fn basis_at_span(
    knots: &[f64],
    degree: usize,
    span: usize,
    t: f64,
    n: &mut [f64],
    left: &mut [f64],
    right: &mut [f64],
) {
    n[0] = 1.0;
    for j in 1..=degree {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let denom = right[r + 1] + left[j - r];
            // Non-zero inside a non-empty span; the guard applies the
            // 0/0 := 0 rule should the caller break that precondition. The
            // ratios lie in [0, 1], so forming them first cannot overflow
            // even for spans of subnormal width.
            let (a, b) = if denom != 0.0 {
                (right[r + 1] / denom, left[j - r] / denom)
            } else {
                (0.0, 0.0)
            };
            let nr = n[r];
            n[r] = saved + a * nr;
            saved = b * nr;
        }
        n[j] = saved;
    }
}

/// Fills `w[0..=p]` with the `order`-th derivatives `N^{(k)}_{span−p+j, p}(t)`.
///
/// Evaluates the degree-`(p − k)` basis and carries it back through the `k`
/// differencing steps of the derivative control points
/// `Q^{(l)}_i = (p − l + 1)/(t_{i+p+1} − t_{i+l})·(Q^{(l−1)}_{i+1} − Q^{(l−1)}_i)`,
/// which needs only `O(p)` scratch.
#[allow(clippy::too_many_arguments)] // internal kernel; bundling the scratch slices would only add noise
pub(crate) fn basis_derivatives_at_span(
    knots: &[f64],
    degree: usize,
    span: usize,
    t: f64,
    order: usize,
    w: &mut [f64],
    left: &mut [f64],
    right: &mut [f64],
) {
    if order > degree {
        w.fill(0.0);
        return;
    }
    let low = degree - order;
    w.fill(0.0);
    basis_at_span(knots, low, span, t, &mut w[..=low], left, right);
    let first = span - degree;
    for l in (1..=order).rev() {
        let len = degree - l + 1;
        let scale = len as f64;
        let coef = |j: usize| {
            let i = first + j;
            let denom = knots[i + degree + 1] - knots[i + l];
            if denom > 0.0 {
                scale / denom
            } else {
                0.0
            }
        };
        // In place from the top: w'_j = c_{j−1} w_{j−1} − c_j w_j.
        w[len] = coef(len - 1) * w[len - 1];
        for j in (1..len).rev() {
            w[j] = coef(j - 1) * w[j - 1] - coef(j) * w[j];
        }
        w[0] *= -coef(0);
    }
}

/// Checks what the public basis functions need: a finite, non-decreasing
/// knot vector with at least `2p + 2` knots and a non-empty domain. Returns
/// the number of basis functions.
fn check_knots(knots: &[f64], degree: usize) -> Result<usize> {
    let n = count(knots, degree).ok_or(TrajectoryError::DegreeTooHigh {
        degree,
        needed: degree.saturating_mul(2).saturating_add(2),
        points: knots.len(),
    })?;
    crate::knots::validate_knots(knots, degree, n)?;
    Ok(n)
}

/// The `p + 1` basis functions that can be non-zero at `t`,
/// `out[j] = N_{k−p+j, p}(t)`, where `k` is the returned knot span (see
/// [`find_span`]; `t` outside the domain is clamped to it).
///
/// The values are non-negative and sum to 1 (partition of unity). No
/// allocation for `degree <=` [`MAX_STACK_DEGREE`].
///
/// # Errors
/// [`TrajectoryError::LengthMismatch`] if `out.len() != degree + 1`;
/// knot-vector errors as [`crate::validate_knots`] (with `n = len − p − 1`)
/// or [`TrajectoryError::DegreeTooHigh`] for fewer than `2p + 2` knots;
/// [`TrajectoryError::NonFinite`] for a NaN `t`.
pub fn nonzero_basis_into(knots: &[f64], degree: usize, t: f64, out: &mut [f64]) -> Result<usize> {
    nonzero_basis_derivatives_into(knots, degree, t, 0, out)
}

/// The `order`-th derivatives of the `p + 1` basis functions that can be
/// non-zero at `t` (order 0: the functions themselves), as
/// [`nonzero_basis_into`]. Orders above the degree give zeros; at an
/// interior knot where the derivative jumps, the value is that of the span
/// to the right (the left-hand limit at the domain end).
///
/// # Errors
/// As [`nonzero_basis_into`].
pub fn nonzero_basis_derivatives_into(
    knots: &[f64],
    degree: usize,
    t: f64,
    order: usize,
    out: &mut [f64],
) -> Result<usize> {
    let n = check_knots(knots, degree)?;
    if out.len() != degree + 1 {
        return Err(TrajectoryError::LengthMismatch {
            what: "basis output buffer",
            expected: degree + 1,
            got: out.len(),
        });
    }
    let span = find_span_n(knots, degree, n, t).ok_or(TrajectoryError::NonFinite {
        what: "curve parameter",
    })?;
    let t = t.clamp(knots[degree], knots[n]);
    with_scratch(degree, |_, left, right| {
        basis_derivatives_at_span(knots, degree, span, t, order, out, left, right)
    });
    Ok(span)
}

/// One basis function `N_{i,p}(t)` by the Cox–de Boor recursion
/// (Eq. 4.10–4.11), computed bottom-up (`O(p²)` operations rather than the
/// `O(2^p)` of naive recursion), with `0/0 := 0` and the interval convention
/// of this module (closed at the domain end `t_n`, `n = len − p − 1`).
///
/// * `t` is not clamped: outside `[t_0, t_m)` every function is 0.
/// * Returns 0 when `N_{i,p}` does not exist for this knot vector
///   (`i + p + 1 ≥ len`), and NaN for a NaN `t`.
/// * The knots are not validated; for a decreasing vector the value is
///   meaningless but finite (no panic).
pub fn basis_function(knots: &[f64], i: usize, degree: usize, t: f64) -> f64 {
    if t.is_nan() {
        return f64::NAN;
    }
    let Some(last) = i.checked_add(degree).and_then(|x| x.checked_add(1)) else {
        return 0.0;
    };
    if last >= knots.len() {
        return 0.0;
    }
    // The domain end and the last non-empty span before it, if the vector
    // has a domain at all; otherwise plain half-open intervals everywhere.
    let n = knots.len() - degree - 1;
    let end = knots[n];
    let closing = find_span(knots, degree, end);
    with_scratch(degree, |v, _, _| {
        for (j, slot) in v.iter_mut().enumerate() {
            let k = i + j;
            let on = if closing.is_some() && t == end {
                closing == Some(k)
            } else {
                knots[k] <= t && t < knots[k + 1]
            };
            *slot = if on { 1.0 } else { 0.0 };
        }
        for q in 1..=degree {
            for j in 0..=degree - q {
                let k = i + j;
                let d1 = knots[k + q] - knots[k];
                let d2 = knots[k + q + 1] - knots[k + 1];
                // Skipping zero terms also keeps an infinite `t` from making
                // inf·0 = NaN.
                let a = if d1 != 0.0 && v[j] != 0.0 {
                    (t - knots[k]) / d1 * v[j]
                } else {
                    0.0
                };
                let b = if d2 != 0.0 && v[j + 1] != 0.0 {
                    (knots[k + q + 1] - t) / d2 * v[j + 1]
                } else {
                    0.0
                };
                v[j] = a + b;
            }
        }
        v[0]
    })
}
