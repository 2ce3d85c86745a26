//! Levenberg–Marquardt with Sugihara's damping (SPEC Eq. 3.30–3.32).

use super::Step;
use crate::Jacobian;
use nalgebra::{Matrix6, Vector6};

/// `Δθ = (J̃ᵀJ̃ + W_n)⁻¹·J̃ᵀẽ` with `W_n = (E + w̃)·I` (Eq. 3.31–3.32), `J̃`, `ẽ` already weighted
/// by `W_e^{1/2}`.
///
/// Solved in task space as `J̃ᵀ·(J̃J̃ᵀ + (E + w̃)·I₆)⁻¹·ẽ` — the same vector by the push-through
/// identity, but a 6×6 Cholesky for any joint count. `None` when the damped matrix is not
/// positive definite (only possible with w̃ = 0 at a singularity).
#[inline]
pub fn step(jac: &Jacobian, e: &Vector6<f64>, big_e: f64, bias: f64) -> Option<Step> {
    let mut a: Matrix6<f64> = jac * jac.transpose();
    let damping = big_e + bias;
    for i in 0..6 {
        a[(i, i)] += damping;
    }
    let y = a.cholesky()?.solve(e);
    Some(jac.transpose() * y)
}
