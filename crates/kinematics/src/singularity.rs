//! Singularity measures of the Jacobian.

use crate::{Jacobian, Robot};

/// How close a configuration is to a singularity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singularity {
    /// Smallest of the `min(6, n)` singular values of the 6×n Jacobian. The thesis calls a
    /// configuration singular when it is within 1e-10 of zero.
    pub min_singular_value: f64,
    /// Yoshikawa's manipulability, the product of those singular values
    /// (`sqrt(det(J·Jᵀ))` for n ≥ 6, `sqrt(det(Jᵀ·J))` for n < 6).
    pub manipulability: f64,
}

/// Singularity measures of a Jacobian of `robot` (from [`crate::jacobian`]), by an SVD on the
/// stack. A Jacobian holding NaN gives NaN measures.
pub fn singularity(robot: &Robot, jac: &Jacobian) -> Singularity {
    let rank = robot.dof().min(6);
    if jac.iter().any(|v| !v.is_finite()) {
        return Singularity {
            min_singular_value: f64::NAN,
            manipulability: f64::NAN,
        };
    }
    // Padding columns are zero and only add zero singular values past `rank`.
    let mut sv = jac.singular_values();
    let s = sv.as_mut_slice();
    s.sort_unstable_by(|a, b| b.total_cmp(a));
    let used = &s[..rank];
    Singularity {
        min_singular_value: used[rank - 1],
        manipulability: used.iter().product(),
    }
}

/// Whether the smallest of the `min(6, n)` singular values of `jac` is below `threshold`
/// (the thesis's test is `threshold = 1e-10`). Same answer as comparing
/// [`singularity`]`.min_singular_value`, but usually without an SVD: with the Gram matrix `G`
/// (`JᵀJ` for n ≤ 6, `JJᵀ` for n > 6, size m = min(6, n)), `λ_min(G) = σ_min²` and
/// `λ_min ≥ det(G) / tr(G)^(m−1)`, so a Cholesky factorisation that proves this bound above
/// `threshold²` answers "not singular" at once; only otherwise is the SVD computed.
/// A non-finite Jacobian counts as singular.
pub fn is_singular(robot: &Robot, jac: &Jacobian, threshold: f64) -> bool {
    let n = robot.dof();
    let m = n.min(6);
    let mut g = [[0.0f64; 6]; 6];
    for (r, row) in g.iter_mut().enumerate().take(m) {
        for (c, v) in row.iter_mut().enumerate().take(r + 1) {
            *v = if n <= 6 {
                jac.column(r).dot(&jac.column(c))
            } else {
                jac.row(r).dot(&jac.row(c))
            };
        }
    }
    let trace: f64 = (0..m).map(|i| g[i][i]).sum();
    if !trace.is_finite() {
        return true;
    }
    // In-place Cholesky of the lower triangle; log det accumulated to avoid underflow.
    let mut log_det = 0.0;
    let mut positive = true;
    for j in 0..m {
        let d = g[j][j] - g[j][..j].iter().map(|v| v * v).sum::<f64>();
        if d <= 0.0 {
            positive = false;
            break;
        }
        let l = d.sqrt();
        g[j][j] = l;
        log_det += 2.0 * l.ln();
        for i in j + 1..m {
            let s = g[i][j]
                - g[i][..j]
                    .iter()
                    .zip(&g[j][..j])
                    .map(|(a, b)| a * b)
                    .sum::<f64>();
            g[i][j] = s / l;
        }
    }
    if positive && trace > 0.0 {
        let log_bound = log_det - (m as f64 - 1.0) * trace.ln();
        if log_bound > 2.0 * threshold.ln() {
            return false;
        }
    }
    singularity(robot, jac).min_singular_value < threshold
}
