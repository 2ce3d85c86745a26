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
