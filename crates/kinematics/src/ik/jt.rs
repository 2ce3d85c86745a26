//! Jacobian transpose with Buss's step length (SPEC Eq. 3.26–3.27).

use super::Step;
use crate::Jacobian;
use nalgebra::Vector6;

/// `Δθ = α·J̃ᵀẽ` with `α = ⟨ẽ, J̃J̃ᵀẽ⟩ / ⟨J̃J̃ᵀẽ, J̃J̃ᵀẽ⟩`, the step that minimises the linearised
/// error along the gradient. `None` when `J̃J̃ᵀẽ = 0` (the error is in the Jacobian's null space).
#[inline]
pub fn step(jac: &Jacobian, e: &Vector6<f64>) -> Option<Step> {
    let g: Step = jac.transpose() * e;
    let jg = jac * g;
    let den = jg.norm_squared();
    if den.is_nan() || den <= 0.0 {
        return None;
    }
    Some(g * (e.dot(&jg) / den))
}
