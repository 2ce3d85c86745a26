//! Reduction of the self-collision pair list from random configurations (thesis 5.3.2,
//! `optimize_collision_pairs.py`).

use crate::{obb_intersects, place_into, CollisionModel, PlacedBoxes};
use armgym_kinematics::{link_frames_into, random_configuration, Frames, Robot};
use rand::Rng;

/// Outcome of [`reduce_pairs`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// Number of colliders.
    pub colliders: usize,
    /// C(n, 2), every pair (the thesis's "before").
    pub all_pairs: usize,
    /// Pairs with `j − i > offset`, the ones tested.
    pub candidates: Vec<[u16; 2]>,
    /// Candidates that overlapped in at least one sample, sorted.
    pub kept: Vec<[u16; 2]>,
    /// For each candidate, in how many samples it overlapped.
    pub hits: Vec<u64>,
    /// Samples drawn.
    pub samples: usize,
}

/// Draws `samples` configurations uniformly within the joint limits and keeps every candidate
/// pair (`j − i > model.offset`) that overlaps at least once; pairs that never overlap are
/// dropped. A pair that overlaps in no sample may still overlap in a configuration never
/// drawn, so use many samples (the thesis: 100 000).
pub fn reduce_pairs<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    samples: usize,
    rng: &mut R,
) -> Reduction {
    let candidates = model.candidate_pairs();
    let mut hits = vec![0u64; candidates.len()];
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    for _ in 0..samples {
        let q = random_configuration(robot, rng);
        if link_frames_into(robot, &q, &mut frames).is_err() {
            continue;
        }
        place_into(robot, model, &frames, &mut placed);
        let b = placed.boxes();
        for (h, &[i, j]) in hits.iter_mut().zip(&candidates) {
            if obb_intersects(&b[i as usize], &b[j as usize]) {
                *h += 1;
            }
        }
    }
    let kept = candidates
        .iter()
        .zip(&hits)
        .filter(|(_, &h)| h > 0)
        .map(|(p, _)| *p)
        .collect();
    Reduction {
        colliders: model.len(),
        all_pairs: model.all_pair_count(),
        candidates,
        kept,
        hits,
        samples,
    }
}
