//! Self-collision on a pair list.

use crate::{obb_intersects, PlacedBoxes};

/// The first pair of `pairs` whose boxes overlap, or `None` when the robot is free.
/// Pairs index [`PlacedBoxes::boxes`]; indices out of range are skipped.
pub fn self_collision(placed: &PlacedBoxes, pairs: &[[u16; 2]]) -> Option<[u16; 2]> {
    let b = placed.boxes();
    pairs
        .iter()
        .copied()
        .find(|&[i, j]| match (b.get(i as usize), b.get(j as usize)) {
            (Some(x), Some(y)) => obb_intersects(x, y),
            _ => false,
        })
}

/// Every pair of `pairs` whose boxes overlap, written into `out` (cleared first).
pub fn colliding_pairs(placed: &PlacedBoxes, pairs: &[[u16; 2]], out: &mut Vec<[u16; 2]>) {
    out.clear();
    let b = placed.boxes();
    out.extend(pairs.iter().copied().filter(|&[i, j]| {
        match (b.get(i as usize), b.get(j as usize)) {
            (Some(x), Some(y)) => obb_intersects(x, y),
            _ => false,
        }
    }));
}
