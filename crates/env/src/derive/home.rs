//! The home configuration: inside the joint limits with a margin, free of self-collision,
//! high manipulability, the tool along a fixed world direction.

use super::{DeriveError, DeriveOptions, HomeSummary};
use armgym_collision::{
    informed_ik, place_into, self_collision, CollisionModel, CollisionScratch, Obstacles,
    PlacedBoxes,
};
use armgym_kinematics::{
    jacobian_from_frames, link_frames_into, singularity, Frames, JointVector, Pose, Robot,
};
use nalgebra::{Rotation3, Translation3, Vector3};
use rand::Rng;
use std::path::Path;

/// Tool directions tried, in order of preference: down (the thesis's homes), then
/// horizontal, then up. The first one some collision-free sample points along (within
/// [`MAX_TOOL_ANGLE_DEG`]) is used.
pub const DIRECTIONS: [(&str, [f64; 3]); 6] = [
    ("-z", [0.0, 0.0, -1.0]),
    ("+x", [1.0, 0.0, 0.0]),
    ("-x", [-1.0, 0.0, 0.0]),
    ("+y", [0.0, 1.0, 0.0]),
    ("-y", [0.0, -1.0, 0.0]),
    ("+z", [0.0, 0.0, 1.0]),
];

/// Largest angle between the tool's z axis and the chosen direction for a candidate [deg].
pub const MAX_TOOL_ANGLE_DEG: f64 = 30.0;

/// A home's end-effector lies at least this share of the reach in front of the base (world
/// +x) when any candidate does.
pub const FRONT: f64 = 0.2;

/// Share of each joint's range kept clear at both ends when drawing homes.
pub const LIMIT_MARGIN: f64 = 0.15;

/// A home candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct HomeCandidate {
    /// Joints.
    pub q: JointVector,
    /// End-effector position [m].
    pub position: Vector3<f64>,
    /// Index into [`DIRECTIONS`].
    pub direction: usize,
    /// Angle of the tool's z axis to the direction [deg].
    pub angle_deg: f64,
    /// Manipulability.
    pub manipulability: f64,
    /// Smallest singular value of the Jacobian.
    pub min_singular_value: f64,
    /// Collision-free share of the configurations drawn.
    pub collision_free_share: f64,
}

impl HomeCandidate {
    /// The figures for the summary.
    pub fn summary(&self, robot: &Robot) -> HomeSummary {
        HomeSummary {
            q: self.q.to_vec(),
            position: self.position.into(),
            tool_direction: DIRECTIONS[self.direction].0.to_string(),
            tool_angle_deg: self.angle_deg,
            manipulability: self.manipulability,
            min_singular_value: self.min_singular_value,
            limit_margin: limit_margin(robot, &self.q),
            collision_free_share: self.collision_free_share,
        }
    }
}

/// Smallest distance of `q` to a joint limit as a share of that joint's range (joints with an
/// empty range are skipped; 0.5 when all are).
pub fn limit_margin(robot: &Robot, q: &[f64]) -> f64 {
    robot
        .joints()
        .iter()
        .zip(q)
        .filter(|(j, _)| j.limits[1] > j.limits[0])
        .map(|(j, &v)| {
            let [lo, hi] = j.limits;
            ((v - lo).min(hi - v)) / (hi - lo)
        })
        .fold(0.5, f64::min)
}

struct Sample {
    q: JointVector,
    pose: Pose,
    manipulability: f64,
    min_sv: f64,
}

/// Up to `options.home_candidates` homes, best first: configurations drawn uniformly inside
/// the limits less [`LIMIT_MARGIN`] of each range, free of self-collision, with the
/// end-effector at least a tenth of the reach above the floor, the tool within
/// [`MAX_TOOL_ANGLE_DEG`] of the first [`DIRECTIONS`] entry any of them reaches, in front of
/// the base by [`FRONT`] of the reach when any is, ranked by manipulability, at least 15 % of the reach apart from each other. Each is then turned to
/// point exactly along the direction by the environment's solver where it can be (keeping its
/// position), else kept as drawn.
///
/// # Errors
/// [`DeriveError::AlwaysSelfColliding`] when every draw collides; [`DeriveError::NoHome`]
/// when none is above the floor, along a direction, or far enough from singularities.
pub fn home_candidates<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    file: &Path,
    options: &DeriveOptions,
    reach: f64,
    rng: &mut R,
) -> Result<Vec<HomeCandidate>, DeriveError> {
    let n = robot.dof();
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    let mut free = Vec::new();
    let mut first_pair: Option<[u16; 2]> = None;
    let mut below_floor = 0usize;
    let floor = options.floor.map(|f| f + 0.1 * reach);
    for _ in 0..options.home_samples {
        let mut q = JointVector::zeros(n);
        for (v, j) in q.iter_mut().zip(robot.joints()) {
            let [lo, hi] = j.limits;
            let u: f64 = rng.random();
            *v = lo + (hi - lo) * (LIMIT_MARGIN + (1.0 - 2.0 * LIMIT_MARGIN) * u);
        }
        if link_frames_into(robot, &q, &mut frames).is_err() {
            continue;
        }
        place_into(robot, model, &frames, &mut placed);
        if let Some(p) = self_collision(&placed, &model.pairs) {
            first_pair.get_or_insert(p);
            continue;
        }
        let pose = *frames.ee();
        if floor.is_some_and(|f| pose.translation.vector.z < f) {
            below_floor += 1;
            continue;
        }
        let s = singularity(robot, &jacobian_from_frames(robot, &frames));
        free.push(Sample {
            q,
            pose,
            manipulability: s.manipulability,
            min_sv: s.min_singular_value,
        });
    }
    let drawn = options.home_samples;
    if free.is_empty() && below_floor == 0 {
        let [i, j] = first_pair.unwrap_or([0, 0]);
        let name = |k: u16| {
            model
                .colliders
                .get(k as usize)
                .map(|c| c.name.clone())
                .unwrap_or_else(|| format!("#{k}"))
        };
        return Err(DeriveError::AlwaysSelfColliding {
            file: file.to_path_buf(),
            samples: drawn,
            first: name(i),
            second: name(j),
        });
    }
    let collision_free_share = (free.len() + below_floor) as f64 / drawn as f64;
    let no_home = |reason: String| DeriveError::NoHome {
        file: file.to_path_buf(),
        reason,
    };
    if free.is_empty() {
        return Err(no_home(format!(
            "every collision-free configuration of {drawn} drawn puts the end-effector less \
             than {:.3} m above the floor (z = {:.3} m)",
            0.1 * reach,
            options.floor.unwrap_or(0.0)
        )));
    }
    let cos_max = MAX_TOOL_ANGLE_DEG.to_radians().cos();
    let tool_z = |s: &Sample| s.pose.rotation * Vector3::z();
    let Some(direction) = DIRECTIONS.iter().position(|(_, d)| {
        let d = Vector3::from(*d);
        free.iter().any(|s| tool_z(s).dot(&d) >= cos_max)
    }) else {
        return Err(no_home(
            "no collision-free configuration points the tool within 30 deg of any world axis"
                .into(),
        ));
    };
    let dir = Vector3::from(DIRECTIONS[direction].1);
    let mut along: Vec<&Sample> = free
        .iter()
        .filter(|s| tool_z(s).dot(&dir) >= cos_max && s.min_sv >= options.min_singular_value)
        .collect();
    if along.is_empty() {
        return Err(no_home(format!(
            "every configuration pointing the tool along {} is within σ_min {} of a singularity",
            DIRECTIONS[direction].0, options.min_singular_value
        )));
    }
    // In front of the base (world +x, where the thesis's arms all work) when any candidate
    // is: a home behind the arm or beside its base is legal but not what a cell looks like.
    let base = robot.base().translation.vector;
    let in_front = |s: &Sample| s.pose.translation.vector.x - base.x >= FRONT * reach;
    if along.iter().any(|s| in_front(s)) {
        along.retain(|s| in_front(s));
    }
    along.sort_by(|a, b| b.manipulability.total_cmp(&a.manipulability));
    let ik = options.config.ik.options();
    let mut scratch = CollisionScratch::default();
    let none = Obstacles::default();
    let mut out: Vec<HomeCandidate> = Vec::new();
    for s in along {
        if out.len() >= options.home_candidates {
            break;
        }
        let p = s.pose.translation.vector;
        if out.iter().any(|c| (c.position - p).norm() < 0.15 * reach) {
            continue;
        }
        let z = tool_z(s);
        let turn = Rotation3::rotation_between(&z, &dir).unwrap_or_else(Rotation3::identity);
        let target = Pose::from_parts(Translation3::from(p), turn * s.pose.rotation);
        let snapped = informed_ik(robot, model, &none, &target, &s.q, &ik, &mut scratch)
            .ok()
            .filter(|r| r.success() && robot.within_limits(&r.ik.q))
            .map(|r| r.ik.q);
        let q = snapped.unwrap_or(s.q);
        let Ok(()) = link_frames_into(robot, &q, &mut frames) else {
            continue;
        };
        let sv = singularity(robot, &jacobian_from_frames(robot, &frames));
        if sv.min_singular_value < options.min_singular_value {
            continue;
        }
        let ee = frames.ee();
        let angle = (ee.rotation * Vector3::z())
            .dot(&dir)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        out.push(HomeCandidate {
            q,
            position: ee.translation.vector,
            direction,
            angle_deg: angle,
            manipulability: sv.manipulability,
            min_singular_value: sv.min_singular_value,
            collision_free_share,
        });
    }
    if out.is_empty() {
        return Err(no_home(
            "no candidate stayed clear of singularities after its orientation was set".into(),
        ));
    }
    Ok(out)
}
