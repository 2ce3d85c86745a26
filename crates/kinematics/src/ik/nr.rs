//! Newton–Raphson with the Moore–Penrose pseudo-inverse (SPEC Eq. 3.28).

use super::Step;
use crate::Jacobian;
use nalgebra::Vector6;

/// `Δθ = J̃⁺·ẽ`, the minimum-norm least-squares step; singular values below `1e-12·σ_max` are
/// treated as zero. `None` for an all-zero Jacobian.
#[inline]
pub fn step(jac: &Jacobian, e: &Vector6<f64>) -> Option<Step> {
    let svd = jac.svd(true, true);
    let smax = svd.singular_values.max();
    if smax.is_nan() || smax <= 0.0 {
        return None;
    }
    svd.solve(e, 1e-12 * smax).ok()
}
