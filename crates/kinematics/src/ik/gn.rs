//! Gauss–Newton on the normal equations (SPEC Eq. 3.29).

use super::Step;
use crate::{Jacobian, MAX_JOINTS};
use nalgebra::{SMatrix, Vector6};

/// `Δθ = (J̃ᵀJ̃)⁻¹·J̃ᵀẽ`; for a redundant arm or at a singularity, where `J̃ᵀJ̃` is singular, the
/// minimum-norm solution (singular values below `1e-12·σ_max` dropped). Only the first `n`
/// joints take part. `None` for an all-zero Jacobian.
pub fn step(jac: &Jacobian, e: &Vector6<f64>, n: usize) -> Option<Step> {
    let mut h: SMatrix<f64, MAX_JOINTS, MAX_JOINTS> = jac.transpose() * jac;
    let g: Step = jac.transpose() * e;
    // Padding joints: identity rows keep the system well posed and their step zero.
    for i in n..MAX_JOINTS {
        h[(i, i)] = 1.0;
    }
    if let Some(ch) = h.cholesky() {
        let s = ch.solve(&g);
        if s.iter().all(|v| v.is_finite()) && h.diagonal().min() > 0.0 {
            // Guard against a numerically "successful" factorisation of a singular matrix:
            // accept only when the residual of the normal equations is small.
            if (h * s - g).norm() <= 1e-9 * g.norm().max(1e-300) {
                return Some(s);
            }
        }
    }
    let svd = h.svd(true, true);
    let smax = svd.singular_values.max();
    if smax.is_nan() || smax <= 0.0 {
        return None;
    }
    svd.solve(&g, 1e-12 * smax).ok()
}
