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
    /// Candidates that overlapped in some samples but not in all, sorted: the list to check.
    pub kept: Vec<[u16; 2]>,
    /// Candidates that overlapped in every sample: touching by construction (e.g. a small
    /// dummy box inside the first link's box at the base). They carry no information — the
    /// robot would always be in collision — and are dropped, as in the thesis (SPEC.md §4;
    /// the thesis's YuMi list leaves out such pairs).
    pub always: Vec<[u16; 2]>,
    /// For each candidate, in how many samples it overlapped.
    pub hits: Vec<u64>,
    /// Samples drawn.
    pub samples: usize,
}

/// Draws `samples` configurations uniformly within the joint limits and keeps every candidate
/// pair (`j − i > model.offset`) that overlaps in at least one sample but not in every one;
/// pairs that never overlap are dropped, and so are pairs that always overlap (listed in
/// [`Reduction::always`]). A pair that overlaps in no sample may still overlap in a
/// configuration never drawn, so use many samples (the thesis: 100 000).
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
    let drawn = samples as u64;
    let select = |keep: &dyn Fn(u64) -> bool| -> Vec<[u16; 2]> {
        candidates
            .iter()
            .zip(&hits)
            .filter(|(_, &h)| keep(h))
            .map(|(p, _)| *p)
            .collect()
    };
    let kept = select(&|h| h > 0 && h < drawn);
    let always = if drawn > 0 {
        select(&|h| h == drawn)
    } else {
        Vec::new()
    };
    Reduction {
        colliders: model.len(),
        all_pairs: model.all_pair_count(),
        candidates,
        kept,
        always,
        hits,
        samples,
    }
}
