//! The collision model a derivation checks with: the file's, with its pair list reduced from
//! random configurations when the file stores none (the colliders of a file without
//! `[[colliders]]` are already generated from the DH geometry when it is read).

use super::PairSummary;
use armgym_collision::{reduce_pairs, ColliderSource, CollisionModel, PairSource};
use armgym_kinematics::Robot;
use rand::Rng;

/// The model to derive with, and the derived pair list when there was none stored.
///
/// A model whose pairs are every candidate (no `[collision] pairs` in the file) gets the
/// reduced list of [`reduce_pairs`] over `samples` configurations: pairs that never overlap
/// are dropped, and so are pairs that always overlap (boxes touching by construction, which
/// would make every configuration a collision). A stored list is kept as it is.
pub fn prepare_model<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    samples: usize,
    rng: &mut R,
) -> (CollisionModel, Option<PairSummary>) {
    if model.pair_source == PairSource::Stored || samples == 0 {
        return (model.clone(), None);
    }
    let r = reduce_pairs(robot, model, samples, rng);
    let mut reduced = model.clone();
    reduced.pairs = r.kept.clone();
    reduced.pair_source = PairSource::Stored;
    let summary = PairSummary {
        colliders: model.len(),
        generated: matches!(model.collider_source, ColliderSource::Generated { .. }),
        samples,
        pairs: r.kept,
        always_touching: r.always,
    };
    (reduced, Some(summary))
}
