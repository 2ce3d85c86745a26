//! The Search box: where the end-effector may move.

use super::output::canonical_box;
use armgym_collision::Aabb;
use nalgebra::Vector3;

/// Margin of the Search box around the Target box and the home, as a share of the arm's
/// reach (the thesis's UR3 box leaves 0.0375–0.05 m at a reach of about 0.5 m).
pub const SEARCH_MARGIN: f64 = 0.1;

/// The smallest box holding the Target box and the home's end-effector, grown by
/// [`SEARCH_MARGIN`]` · reach` on every side (faces rounded outwards to 0.1 mm): every target and the home are inside with room
/// for the controller and a policy to move around them, as in the thesis's tasks.
pub fn search_box(target: &Aabb, home: &Vector3<f64>, reach: f64) -> Aabb {
    let m = SEARCH_MARGIN * reach;
    canonical_box(
        &Aabb {
            min: target.min.inf(home).add_scalar(-m),
            max: target.max.sup(home).add_scalar(m),
        },
        false,
    )
}
