//! Collision structure of serial arms (thesis 4.1.1, 5.3.2; THESIS_CODE.md §4).
//!
//! A robot's [`CollisionModel`] is a list of boxes ([`Collider`]), each fixed in the world, to
//! the base, or to a joint's link frame, read from the robot file's `[[colliders]]` section
//! (or generated from the DH geometry when there is none), and the list of collider pairs
//! checked for self-collision (`[collision] pairs`, reduced once per robot by
//! [`reduce_pairs`]). For a configuration, [`place_into`] puts the boxes in the world
//! ([`PlacedBoxes`], no heap), [`self_collision`] tests the pairs with a specialised
//! separating-axis test ([`obb_intersects`], checked against parry3d in the tests), and
//! [`Obstacles`] tests every box against external boxes and spheres. [`informed_ik`] is the
//! thesis's "informed" IK: a solve plus those tests, with the reason a solution is rejected.
//!
//! Robot-file schema added by this crate (all optional):
//! ```toml
//! [[colliders]]                  # list order = pair indices (0-based)
//! name = "J2"
//! frame = 2                      # "world" | "base" | "tool" | joint index 1..=n
//! center = [0.1, 0.0, 0.1]       # box centre in that frame [m]
//! size = [0.3, 0.1, 0.1]         # full edge lengths [m]
//! rpy = [0.0, 0.0, 0.0]          # optional box orientation in the frame [rad]
//! [collision]
//! offset = 2                     # pairs with j - i <= offset are never checked (default 2)
//! pairs = [[0, 3], [0, 4]]       # reduced list; absent: every pair with j - i > offset
//! thickness = 0.05               # only without [[colliders]]: generated box thickness [m]
//! source = "where the boxes come from"
//! ```

#![warn(missing_docs)]

mod aabb;
mod collider;
mod error;
mod generate;
mod informed;
mod model;
mod obb;
mod obstacle;
pub mod parry;
mod place;
mod reduce;
mod sat;
mod self_collision;
pub mod urdf;

pub use aabb::Aabb;
pub use collider::{Collider, ColliderFrame};
pub use error::CollisionError;
pub use generate::generate_colliders;
pub use informed::{
    check_configuration, informed_ik, CollisionScratch, ConfigurationCheck, IkFailure,
    InformedIkOptions, InformedIkResult, THESIS_SINGULAR_THRESHOLD,
};
pub use model::{
    candidate_pairs, ColliderSource, CollisionModel, PairSource, COLLISION_KEYS, DEFAULT_OFFSET,
    DEFAULT_THICKNESS,
};
pub use obb::Obb;
pub use obstacle::{Obstacle, Obstacles, SphereMode};
pub use place::{place_into, PlacedBoxes};
pub use reduce::{reduce_pairs, Reduction};
pub use sat::{obb_aabb_intersects, obb_ball_intersects, obb_intersects};
pub use self_collision::{colliding_pairs, self_collision};

/// Most colliders a model may hold (fixed-size buffers; the thesis's largest model, YuMi,
/// has 13).
pub const MAX_COLLIDERS: usize = 32;
