//! The E2 obstacle: a sphere between the home and a part of the E1 Target box, sized so that
//! it blocks a chosen share of the straight paths, with a detour through one via-point
//! verified for every target that the straight path does not reach.

use super::episodes::{run_path, straight_batch, PathOutcome};
use super::output::{canonical_box, round, RESOLUTION};
use super::target_box::{e1_config, passes, sample_box};
use super::{DeriveError, DeriveOptions};
use crate::{EndReason, EnvSpec, Task};
use armgym_collision::{check_configuration, Aabb, CollisionModel, CollisionScratch, Obstacle};
use armgym_kinematics::Robot;
use nalgebra::Vector3;
use rand::Rng;
use rayon::prelude::*;
use std::path::Path;
use std::sync::Arc;

/// Targets the radius search runs on (the final figures use all of
/// [`DeriveOptions::samples`]).
const SEARCH_TARGETS: usize = 300;

/// Bisection steps of the radius search.
const BISECTIONS: usize = 12;

/// Where the sphere's centre lies along the chosen axis, as shares of the way from the home
/// to the far face of the E1 box, tried in order.
const CENTRE_SHARES: [f64; 3] = [0.3, 0.25, 0.35];

/// The E2 Target box starts this share of the way from the home to the far face.
const NEAR_FACE: f64 = 0.5;

/// The placed obstacle and its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedObstacle {
    /// The E2 task.
    pub task: Task,
    /// Sphere centre [m].
    pub center: Vector3<f64>,
    /// Sphere radius [m].
    pub radius: f64,
    /// Targets checked.
    pub targets: usize,
    /// Share of straight paths ending on the obstacle.
    pub hit_share: f64,
    /// Share of straight paths reaching their target.
    pub straight_success: f64,
    /// Share of targets reached straight or through one via-point.
    pub detour_success: f64,
    /// Smallest σ_min along the reached paths.
    pub min_singular_value: f64,
}

/// Places the E2 sphere for the E1 task `e1`.
///
/// The E2 Target box is the part of the E1 box beyond [`NEAR_FACE`] of the way from the home
/// along the axis on which the box reaches farthest from it; the Search box and home are
/// E1's (the thesis uses one Search box for both). The sphere's centre lies on the line from
/// the home to that box's centre, [`CENTRE_SHARES`] of the way along the axis; its radius is
/// bisected until the share of straight episodes ending on the obstacle lies in
/// `options.hit_share`, the home itself clear of it. Then every target that the straight path
/// does not reach is tried through one via-point beside the sphere (above, below, left, right
/// and the diagonals, at three distances, inside the Search box). The first centre whose
/// figures hold on all `options.samples` targets wins: hit share in range, every target
/// reached.
///
/// # Errors
/// [`DeriveError::NoObstacle`] naming why no centre qualified; [`DeriveError::Env`].
pub fn place_obstacle<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    e1: &Task,
    file: &Path,
    options: &DeriveOptions,
    reach: f64,
    rng: &mut R,
) -> Result<PlacedObstacle, DeriveError> {
    let h = e1.home_position(robot);
    let t = &e1.target;
    let (axis, sign, span) = (0..3)
        .flat_map(|a| [(a, 1.0, t.max[a] - h[a]), (a, -1.0, h[a] - t.min[a])])
        .fold((0, 1.0, f64::NEG_INFINITY), |best, c| {
            if c.2 > best.2 {
                c
            } else {
                best
            }
        });
    let no = |reason: String| DeriveError::NoObstacle {
        file: file.to_path_buf(),
        reason,
    };
    if span < 0.05 * reach {
        return Err(no(format!(
            "the E1 Target box reaches only {span:.4} m from the home's end-effector, too close \
             for a sphere between them"
        )));
    }
    let mut target = *t;
    let near = h[axis] + sign * NEAR_FACE * span;
    if sign > 0.0 {
        target.min[axis] = target.min[axis].max(near);
    } else {
        target.max[axis] = target.max[axis].min(near);
    }
    let target = canonical_box(&target, true);
    let goals = sample_box(&target, options.samples, rng);
    let search_goals = &goals[..goals.len().min(SEARCH_TARGETS)];
    let [lo, hi] = options.hit_share;
    let config = e1_config(options);
    let mut tries = Vec::new();
    let mut fallback: Option<PlacedObstacle> = None;
    for share in CENTRE_SHARES {
        let tc = target.center();
        let along = (tc[axis] - h[axis]).abs().max(1e-12);
        let f = share * span / along;
        let center = (h + f * (tc - h)).map(round);
        let r_max = (target.signed_distance(&center) - 0.02 * reach)
            .min((center - h).norm() - 0.02 * reach);
        if r_max <= 1e-3 {
            tries.push(format!(
                "centre at {share} of the way: no room for a sphere"
            ));
            continue;
        }
        let build = |r: f64| -> Result<Option<Arc<EnvSpec>>, DeriveError> {
            let obstacle = Obstacle::Sphere { center, radius: r };
            let task = Task::new(robot, "e2", &e1.home, e1.search, target, Some(obstacle))?;
            let spec = EnvSpec::new(robot.clone(), model.clone(), task, config.clone())?;
            // The home must be clear of the obstacle, or no episode starts legally.
            let mut scratch = CollisionScratch::default();
            let check = check_configuration(
                robot,
                model,
                spec.obstacles(),
                &e1.home,
                spec.ik_options(),
                &mut scratch,
            )
            .map_err(crate::EnvError::from)?;
            Ok(check.obstacle.is_none().then(|| Arc::new(spec)))
        };
        let hit_share = |o: &[PathOutcome]| {
            o.iter()
                .filter(|o| o.failure == Some(EndReason::Obstacle))
                .count() as f64
                / o.len().max(1) as f64
        };
        // Bisect the radius for a hit share in range (the home clear).
        let (mut a, mut b) = (1e-3, r_max);
        let mut found = None;
        let top = match build(b)? {
            Some(s) => hit_share(&straight_batch(&s, search_goals)),
            None => 1.0,
        };
        if top < lo {
            tries.push(format!(
                "centre at {share} of the way: the largest sphere clear of the targets \
                 (r = {b:.4} m) blocks only {:.0} % of the straight paths",
                100.0 * top
            ));
            continue;
        }
        for _ in 0..BISECTIONS {
            let r = ((0.5 * (a + b)) / RESOLUTION).floor() * RESOLUTION;
            let s = match build(r)? {
                Some(s) => hit_share(&straight_batch(&s, search_goals)),
                None => 1.0,
            };
            if s < lo {
                a = r;
            } else if s > hi {
                b = r;
            } else {
                found = Some(r);
                break;
            }
        }
        let Some(radius) = found else {
            tries.push(format!(
                "centre at {share} of the way: no radius gives a hit share in [{lo}, {hi}]"
            ));
            continue;
        };
        let Some(spec) = build(radius)? else {
            continue;
        };
        let placed = check_all(&spec, &goals, &center, radius, reach, options);
        let placed = PlacedObstacle {
            task: spec.task().clone(),
            ..placed
        };
        let in_range = (lo..=hi).contains(&placed.hit_share);
        if placed.detour_success >= 1.0 && in_range {
            return Ok(placed);
        }
        tries.push(format!(
            "centre at {share} of the way, r = {radius:.4} m: hit share {:.3}, detour success \
             {:.3} on {} targets",
            placed.hit_share,
            placed.detour_success,
            goals.len()
        ));
        // Near misses of the hit share (the search ran on fewer targets) with every detour
        // found are kept in case no centre passes exactly.
        let near = placed.hit_share >= lo - 0.05 && placed.hit_share <= hi + 0.05;
        if placed.detour_success >= 1.0 && near && fallback.is_none() {
            fallback = Some(placed);
        }
    }
    fallback.ok_or_else(|| no(tries.join("; ")))
}

/// Straight episodes to every goal, detours for the failures.
fn check_all(
    spec: &Arc<EnvSpec>,
    goals: &[Vector3<f64>],
    center: &Vector3<f64>,
    radius: f64,
    reach: f64,
    options: &DeriveOptions,
) -> PlacedObstacle {
    let min_sv = options.min_singular_value;
    let straight = straight_batch(spec, goals);
    let hits = straight
        .iter()
        .filter(|o| o.failure == Some(EndReason::Obstacle))
        .count();
    let straight_ok = straight.iter().filter(|o| passes(o, min_sv)).count();
    let h = spec.home_position();
    let search = spec.task().search;
    let results: Vec<Option<PathOutcome>> = goals
        .par_iter()
        .zip(&straight)
        .map(|(g, o)| {
            if passes(o, min_sv) {
                Some(*o)
            } else {
                detour(spec, &h, g, center, radius, reach, &search, min_sv)
            }
        })
        .collect();
    let reached = results.iter().filter(|r| r.is_some()).count();
    let min_singular_value = results
        .iter()
        .flatten()
        .map(|o| o.min_singular_value)
        .fold(f64::INFINITY, f64::min);
    let n = goals.len().max(1) as f64;
    PlacedObstacle {
        task: spec.task().clone(),
        center: *center,
        radius,
        targets: goals.len(),
        hit_share: hits as f64 / n,
        straight_success: straight_ok as f64 / n,
        detour_success: reached as f64 / n,
        min_singular_value,
    }
}

/// The first via-point beside the sphere through which the episode reaches `goal`.
#[allow(clippy::too_many_arguments)]
fn detour(
    spec: &Arc<EnvSpec>,
    home: &Vector3<f64>,
    goal: &Vector3<f64>,
    center: &Vector3<f64>,
    radius: f64,
    reach: f64,
    search: &Aabb,
    min_sv: f64,
) -> Option<PathOutcome> {
    let d = (goal - home)
        .try_normalize(1e-12)
        .unwrap_or_else(Vector3::x);
    let mut up = Vector3::z() - d * d.z;
    if up.norm() < 1e-6 {
        up = Vector3::x() - d * d.x;
    }
    let up = up.normalize();
    let side = d.cross(&up);
    let s2 = std::f64::consts::FRAC_1_SQRT_2;
    let dirs = [
        up,
        -up,
        side,
        -side,
        (up + side) * s2,
        (up - side) * s2,
        (-up + side) * s2,
        (-up - side) * s2,
    ];
    for k in [0.1, 0.2, 0.3] {
        for u in &dirs {
            let v = center + u * (radius + k * reach);
            if !search.contains(&v) {
                continue;
            }
            let o = run_path(spec, &[v], goal);
            if passes(&o, min_sv) {
                return Some(o);
            }
        }
    }
    None
}
