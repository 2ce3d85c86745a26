//! The E2 obstacle: a sphere between the home and a part of the E1 Target box, sized so that
//! it blocks a chosen share of the straight paths, with a detour through one or two via-points
//! verified for every target that the straight path does not reach (the E2 box shrunk where
//! the best placement's detours miss a few).

use super::episodes::{run_path, straight_batch, PathOutcome};
use super::output::{canonical_box, round};
use super::target_box::{e1_config, passes, sample_box, shrink_towards};
use super::{DeriveError, DeriveOptions};
use crate::{EndReason, EnvSpec, Task};
use armgym_collision::{check_configuration, Aabb, CollisionModel, CollisionScratch, Obstacle};
use armgym_kinematics::Robot;
use nalgebra::Vector3;
use rand::Rng;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Targets the radius search runs on (the final figures use all of
/// [`DeriveOptions::samples`]).
const SEARCH_TARGETS: usize = 150;

/// Sphere radii tried, as shares of the obstacle's length scale ([`obstacle_scale`]; at the
/// first default grid, the reach: the thesis's UR3 sphere, 0.015 m, is about 0.02 of its
/// reach).
const RADII: [f64; 3] = [0.02, 0.01, 0.03];

/// The radii tried: [`RADII`] of the reach (the thesis's sphere sizes), then of the length
/// scale (spheres that fit a small box), each once.
fn radii(reach: f64, scale: f64) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for r in RADII
        .map(|k| round(k * reach))
        .into_iter()
        .chain(RADII.map(|k| round(k * scale)))
    {
        if r > 0.0 && !out.contains(&r) {
            out.push(r);
        }
    }
    out
}

/// Offsets of the centre from the line home → E2 box centre, (up, side) as shares of the
/// length scale: off the line, a sphere blocks only the paths on its side.
const OFFSETS: [(f64, f64); 13] = [
    (0.0, 0.0),
    (0.05, 0.0),
    (-0.05, 0.0),
    (0.0, 0.05),
    (0.0, -0.05),
    (0.1, 0.0),
    (-0.1, 0.0),
    (0.0, 0.1),
    (0.0, -0.1),
    (0.15, 0.0),
    (-0.15, 0.0),
    (0.0, 0.15),
    (0.0, -0.15),
];

/// Screened placements of each radius family given the full check (hit share on every
/// target, detours), nearest the middle of the hit-share range first.
const MAX_FULL_CHECKS: usize = 8;

/// Where the sphere's centre lies along the chosen axis, as shares of the way from the home
/// to the far face of the E1 box, tried in order.
const CENTRE_SHARES: [f64; 4] = [0.45, 0.35, 0.25, 0.55];

/// The E2 Target box starts this share of the way from the home to the far face.
const NEAR_FACE: f64 = 0.6;

/// Times the E2 Target box may be shrunk, a face moved in by [`E2_SHRINK`] of its edge, for
/// the best placement whose detours miss a few targets (as the E1 box is,
/// [`super::target_box::MAX_SHRINKS`]).
pub const MAX_E2_SHRINKS: usize = 4;

/// The share of its edge a face of the E2 Target box moves in per shrink.
const E2_SHRINK: f64 = 0.15;

/// A placement is shrunk for only if its detours reach at least this share of the targets.
const SHRINK_FROM: f64 = 0.95;

/// The most of `n` targets a placement's detours may miss and still be shrunk for
/// ([`SHRINK_FROM`]).
fn shrink_limit(n: usize) -> usize {
    ((1.0 - SHRINK_FROM) * n as f64 + 1e-9).floor() as usize
}

/// The length every distance of the obstacle search is a share of: twice the edge of the
/// Target box's probe grid (`2 · box_fraction · reach`), so the sphere, its offsets and the
/// detours scale with the box they sit in (at `box_fraction` 0.5 it is the reach itself).
pub fn obstacle_scale(options: &DeriveOptions, reach: f64) -> f64 {
    2.0 * options.box_fraction * reach
}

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
    /// Share of targets reached straight or by a detour (one or two via-points).
    pub detour_success: f64,
    /// Smallest σ_min along the reached paths.
    pub min_singular_value: f64,
    /// Times the E2 Target box was shrunk for the detours ([`MAX_E2_SHRINKS`]).
    pub shrinks: usize,
    /// The targets reached neither straight nor by a detour.
    pub missed: Vec<Vector3<f64>>,
}

/// Places the E2 sphere for the E1 task `e1`.
///
/// The E2 Target box is the part of the E1 box beyond [`NEAR_FACE`] of the way from the home
/// along the axis on which the box reaches farthest from it (failing a placement there, the
/// next farthest direction, and so on); the Search box and home are
/// E1's (the thesis uses one Search box for both). Candidate spheres: centres
/// [`CENTRE_SHARES`] of the way along that axis on the line from the home to the E2 box's
/// centre, moved off it by [`OFFSETS`], radii [`RADII`] of the reach and of the length scale
/// ([`obstacle_scale`]); each clear of the E2 box by 2 % of the length scale, inside the
/// Search box, the home configuration clear of it. Each is screened by the share of straight
/// episodes (to [`SEARCH_TARGETS`] of the targets) ending on the obstacle; those in
/// `options.hit_share`, the reach's radii first and each nearest its middle first (at most
/// [`MAX_FULL_CHECKS`] of each), get the full check on
/// all `options.samples` targets: every target the straight path does not reach is tried
/// through a via-point beside the sphere (above, below, left, right and the diagonals, at
/// six distances, inside the Search box), else through that point and one beside the target,
/// else through points off the home and off the target on the same side. The first with its hit share in range and every
/// target reached wins; failing that, one within 0.05 of the range with every target reached.
/// Only when every direction fails so, the placement of any direction whose detours reach the
/// most targets (at least [`SHRINK_FROM`], hit share within 0.05 of the range) gets its E2
/// box shrunk, the face its missed targets lean towards moved in (at most [`MAX_E2_SHRINKS`]
/// times, fresh targets each time), so an arm with a clean placement in some direction keeps
/// it. A target counts as reached only on a
/// step free of collisions ([`run_path`]).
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
    let scale = obstacle_scale(options, reach);
    let h = e1.home_position(robot);
    let t = &e1.target;
    // Every direction from the home, farthest reach of the box first: where the sphere on the
    // first blocks some targets for good (a SCARA's quill hangs above every target below a
    // sphere on the way down), the next may not.
    let mut directions: Vec<(usize, f64, f64)> = (0..3)
        .flat_map(|a| [(a, 1.0, t.max[a] - h[a]), (a, -1.0, h[a] - t.min[a])])
        .filter(|d| d.2 >= 0.05 * scale)
        .collect();
    directions.sort_by(|a, b| b.2.total_cmp(&a.2));
    if directions.is_empty() {
        let span = (0..3)
            .flat_map(|a| [t.max[a] - h[a], h[a] - t.min[a]])
            .fold(f64::NEG_INFINITY, f64::max);
        return Err(DeriveError::NoObstacle {
            file: file.to_path_buf(),
            reason: format!(
                "the E1 Target box reaches only {span:.4} m from the home's end-effector, too \
                 close for a sphere between them"
            ),
        });
    }
    let (mut reasons, best) = match over_directions(&directions, |d| {
        place_along(robot, model, e1, options, reach, d, rng)
    })? {
        Chosen::Placed(placed) => return Ok(*placed),
        Chosen::Failed { reasons, best } => (reasons, best),
    };
    // Failing every direction, the best placement with a smaller E2 box, checked again on
    // fresh targets.
    if let Some(placed) = best {
        let (center, radius) = (placed.center, placed.radius);
        let config = e1_config(options);
        let mut tries = Vec::new();
        let shrunk = shrink_for_detours(*placed, options.hit_share, &mut tries, |target| {
            let Some(spec) = e2_spec(robot, model, e1, &config, center, radius, target)? else {
                return Ok(None);
            };
            let goals = sample_box(&target, options.samples, rng);
            Ok(Some(check_all(
                &spec, &goals, &center, radius, scale, options,
            )))
        })?;
        if let Some(placed) = shrunk {
            return Ok(placed);
        }
        reasons.push(format!("shrinking the best: {}", tries.join("; ")));
    }
    Err(DeriveError::NoObstacle {
        file: file.to_path_buf(),
        reason: reasons.join("; "),
    })
}

/// What [`over_directions`] found.
enum Chosen {
    /// A direction's placement passed as it is.
    Placed(Box<PlacedObstacle>),
    /// None did: why, per direction, and the placement over all of them whose detours reach
    /// the most targets (the one to shrink for), if any qualified.
    Failed {
        reasons: Vec<String>,
        best: Option<Box<PlacedObstacle>>,
    },
}

/// Tries `place` along each of `directions` in turn: the first placement that passes wins; a
/// direction that fails only hands over its placement to shrink for, which is kept if its
/// detours reach more targets than the best so far (the first of equals). Shrinking is thus
/// left until every direction has failed, so an arm with a clean placement in some direction
/// keeps it.
///
/// # Errors
/// The first [`Placement::Error`].
fn over_directions<F>(directions: &[(usize, f64, f64)], mut place: F) -> Result<Chosen, DeriveError>
where
    F: FnMut((usize, f64, f64)) -> Result<PlacedObstacle, Placement>,
{
    let mut reasons = Vec::new();
    let mut best: Option<Box<PlacedObstacle>> = None;
    for &(axis, sign, span) in directions {
        match place((axis, sign, span)) {
            Ok(placed) => return Ok(Chosen::Placed(Box::new(placed))),
            Err(Placement::Failed(reason, shrinkable)) => {
                reasons.push(format!(
                    "towards {}{}: {reason}",
                    if sign > 0.0 { '+' } else { '-' },
                    ['x', 'y', 'z'][axis]
                ));
                if let Some(p) = shrinkable {
                    if best
                        .as_ref()
                        .is_none_or(|b| p.detour_success > b.detour_success)
                    {
                        best = Some(p);
                    }
                }
            }
            Err(Placement::Error(e)) => return Err(e),
        }
    }
    Ok(Chosen::Failed { reasons, best })
}

/// Whether a hit share is within 0.05 of the range `[lo, hi]`: a sphere that still blocks
/// about the task's share (the screening and the checks draw different targets).
fn near_range(share: f64, [lo, hi]: [f64; 2]) -> bool {
    share >= lo - 0.05 && share <= hi + 0.05
}

/// The E2 environment of the E1 task `e1` with a sphere at `center` of radius `r` and the
/// Target box `target`; `None` when the home configuration touches the sphere (no episode
/// would start legally).
fn e2_spec(
    robot: &Robot,
    model: &CollisionModel,
    e1: &Task,
    config: &crate::EnvConfig,
    center: Vector3<f64>,
    r: f64,
    target: Aabb,
) -> Result<Option<Arc<EnvSpec>>, DeriveError> {
    let obstacle = Obstacle::Sphere { center, radius: r };
    let task = Task::new(robot, "e2", &e1.home, e1.search, target, Some(obstacle))?;
    let spec = EnvSpec::new(robot.clone(), model.clone(), task, config.clone())?;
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
}

/// Why [`place_along`] placed no sphere.
enum Placement {
    /// No candidate passed, and why; the placement to shrink for, if one qualifies.
    Failed(String, Option<Box<PlacedObstacle>>),
    /// The environment could not be built.
    Error(DeriveError),
}

impl From<DeriveError> for Placement {
    fn from(e: DeriveError) -> Self {
        Placement::Error(e)
    }
}

/// [`place_obstacle`] along one direction from the home: `(axis, sign, span)`, the box reaching
/// `span` from the home's end-effector along `sign`·`axis`.
fn place_along<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    e1: &Task,
    options: &DeriveOptions,
    reach: f64,
    (axis, sign, span): (usize, f64, f64),
    rng: &mut R,
) -> Result<PlacedObstacle, Placement> {
    let scale = obstacle_scale(options, reach);
    let h = e1.home_position(robot);
    let t = &e1.target;
    let no = |reason: String| Placement::Failed(reason, None);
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
    let mid = 0.5 * (lo + hi);
    let config = e1_config(options);
    let build =
        |center: Vector3<f64>, r: f64| e2_spec(robot, model, e1, &config, center, r, target);
    let hit_share = |o: &[PathOutcome]| {
        o.iter()
            .filter(|o| o.failure == Some(EndReason::Obstacle))
            .count() as f64
            / o.len().max(1) as f64
    };
    // Screen every candidate on a subset of the targets.
    let tc = target.center();
    let along = (tc[axis] - h[axis]).abs().max(1e-12);
    let dir = (tc - h).normalize();
    let mut up = Vector3::z() - dir * dir.z;
    if up.norm() < 1e-6 {
        up = Vector3::x() - dir * dir.x;
    }
    let up = up.normalize();
    let side = dir.cross(&up);
    let mut screened: Vec<(f64, Vector3<f64>, f64)> = Vec::new();
    let mut candidates = 0usize;
    let mut hit_range = [f64::INFINITY, f64::NEG_INFINITY];
    for share in CENTRE_SHARES {
        let base = h + (share * span / along) * (tc - h);
        for radius in radii(reach, scale) {
            for (du, ds) in OFFSETS {
                let center = (base + (du * up + ds * side) * scale).map(round);
                if target.signed_distance(&center) < radius + 0.02 * scale
                    || !e1.search.contains(&center)
                {
                    continue;
                }
                let Some(spec) = build(center, radius)? else {
                    continue;
                };
                candidates += 1;
                let s = hit_share(&straight_batch(&spec, search_goals));
                hit_range = [hit_range[0].min(s), hit_range[1].max(s)];
                if (lo..=hi).contains(&s) {
                    // Spheres of the thesis's size (shares of the reach) before the smaller
                    // ones of the length scale.
                    let small = radius < round(RADII[1] * reach);
                    screened.push((f64::from(u8::from(small)) + (s - mid).abs(), center, radius));
                }
            }
        }
    }
    if candidates == 0 {
        return Err(no(
            "no sphere fits between the home and the E2 targets (clear of them and of the \
             home configuration, inside the Search box)"
                .to_string(),
        ));
    }
    if screened.is_empty() {
        return Err(no(format!(
            "none of {candidates} sphere placements between the home and the E2 targets \
             blocks a share of the straight paths in [{lo}, {hi}] (shares seen: {:.3}..{:.3})",
            hit_range[0], hit_range[1]
        )));
    }
    // Thesis-sized spheres first, each family nearest the middle of the range first (ties keep
    // the screening order).
    screened.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut tries = Vec::new();
    let mut fallback: Option<PlacedObstacle> = None;
    // The placement whose detours reach the most targets, its hit share near the range.
    let mut best: Option<PlacedObstacle> = None;
    let mut checks = [0usize; 2];
    for (key, center, radius) in screened {
        // The key's integer part is the family: at most MAX_FULL_CHECKS of each.
        let family = usize::from(key >= 1.0);
        if checks[family] == MAX_FULL_CHECKS {
            continue;
        }
        checks[family] += 1;
        let Some(spec) = build(center, radius)? else {
            continue;
        };
        // A placement is of use only if its detours miss no target, or fewer than the best so
        // far and few enough to shrink for: its check stops once it misses more.
        let limit = match (&fallback, &best) {
            (Some(_), _) => 0,
            (None, Some(b)) => b.missed.len().saturating_sub(1),
            (None, None) => shrink_limit(goals.len()),
        };
        let (placed, gave_up) = check_until(&spec, &goals, &center, radius, scale, options, limit);
        if gave_up {
            tries.push(format!(
                "centre {:?}, r = {radius:.4} m: hit share {:.3}, detours miss more than {limit} \
                 of {} targets",
                <[f64; 3]>::from(center),
                placed.hit_share,
                goals.len()
            ));
            continue;
        }
        let in_range = (lo..=hi).contains(&placed.hit_share);
        if placed.detour_success >= 1.0 && in_range {
            return Ok(placed);
        }
        tries.push(format!(
            "centre {:?}, r = {radius:.4} m: hit share {:.3}, detour success {:.3}",
            <[f64; 3]>::from(center),
            placed.hit_share,
            placed.detour_success
        ));
        // A near miss of the hit share (the screening ran on fewer targets) with every detour
        // found is kept in case no placement passes exactly.
        let near = near_range(placed.hit_share, options.hit_share);
        if placed.detour_success >= 1.0 && near && fallback.is_none() {
            fallback = Some(placed);
        } else if near
            && placed.detour_success >= SHRINK_FROM
            && best
                .as_ref()
                .is_none_or(|b| placed.detour_success > b.detour_success)
        {
            best = Some(placed);
        }
    }
    if let Some(placed) = fallback {
        return Ok(placed);
    }
    Err(Placement::Failed(
        format!(
            "no placement with a hit share in range has a detour for every one of {} targets: \
             {}",
            goals.len(),
            tries.join("; ")
        ),
        best.map(Box::new),
    ))
}

/// Shrinks `placed`'s E2 Target box until its detours reach every target: each time the face
/// its missed targets lean towards moves in by [`E2_SHRINK`] of its edge
/// ([`shrink_towards`]) and `check` gives the placement on the smaller box (fresh targets;
/// `None` when the sphere no longer fits the task). Stops with `None` after
/// [`MAX_E2_SHRINKS`], when `check` gives `None`, or when the hit share leaves `hit_share`
/// widened by 0.05 (the sphere would no longer block the task's share). Each try is described
/// in `tries`.
///
/// # Errors
/// Those of `check`.
fn shrink_for_detours<F>(
    mut placed: PlacedObstacle,
    hit_share: [f64; 2],
    tries: &mut Vec<String>,
    mut check: F,
) -> Result<Option<PlacedObstacle>, DeriveError>
where
    F: FnMut(Aabb) -> Result<Option<PlacedObstacle>, DeriveError>,
{
    for shrinks in 1..=MAX_E2_SHRINKS {
        let target = shrink_towards(&placed.task.target, &placed.missed, E2_SHRINK);
        let Some(mut next) = check(target)? else {
            return Ok(None);
        };
        next.shrinks = shrinks;
        tries.push(format!(
            "centre {:?}, r = {:.4} m, Target box shrunk {shrinks} times: hit share {:.3}, \
             detour success {:.3}",
            <[f64; 3]>::from(next.center),
            next.radius,
            next.hit_share,
            next.detour_success
        ));
        if !near_range(next.hit_share, hit_share) {
            return Ok(None);
        }
        if next.detour_success >= 1.0 {
            return Ok(Some(next));
        }
        placed = next;
    }
    Ok(None)
}

/// Straight episodes to every goal, detours for the failures (via-points `scale` shares away,
/// the [`obstacle_scale`]).
pub(crate) fn check_all(
    spec: &Arc<EnvSpec>,
    goals: &[Vector3<f64>],
    center: &Vector3<f64>,
    radius: f64,
    scale: f64,
    options: &DeriveOptions,
) -> PlacedObstacle {
    check_until(spec, goals, center, radius, scale, options, usize::MAX).0
}

/// [`check_all`] that stops trying detours once more than `limit` goals are known to have
/// none; `true` when it did (the figures then count the untried goals as missed). Whether it
/// stops does not depend on the order the threads take the goals in: a goal is skipped only
/// once more than `limit` have failed.
fn check_until(
    spec: &Arc<EnvSpec>,
    goals: &[Vector3<f64>],
    center: &Vector3<f64>,
    radius: f64,
    scale: f64,
    options: &DeriveOptions,
    limit: usize,
) -> (PlacedObstacle, bool) {
    let min_sv = options.min_singular_value;
    let straight = straight_batch(spec, goals);
    let hits = straight
        .iter()
        .filter(|o| o.failure == Some(EndReason::Obstacle))
        .count();
    let straight_ok = straight.iter().filter(|o| passes(o, min_sv)).count();
    let h = spec.home_position();
    let search = spec.task().search;
    let failed = AtomicUsize::new(0);
    let results: Vec<Option<PathOutcome>> = goals
        .par_iter()
        .zip(&straight)
        .map(|(g, o)| {
            if passes(o, min_sv) {
                return Some(*o);
            }
            if failed.load(Ordering::Relaxed) > limit {
                return None;
            }
            let d = detour(spec, &h, g, center, radius, scale, &search, min_sv);
            if d.is_none() {
                failed.fetch_add(1, Ordering::Relaxed);
            }
            d
        })
        .collect();
    let gave_up = failed.into_inner() > limit;
    let reached = results.iter().filter(|r| r.is_some()).count();
    let missed = goals
        .iter()
        .zip(&results)
        .filter(|(_, r)| r.is_none())
        .map(|(g, _)| *g)
        .collect();
    let min_singular_value = results
        .iter()
        .flatten()
        .map(|o| o.min_singular_value)
        .fold(f64::INFINITY, f64::min);
    let n = goals.len().max(1) as f64;
    let placed = PlacedObstacle {
        task: spec.task().clone(),
        center: *center,
        radius,
        targets: goals.len(),
        hit_share: hits as f64 / n,
        straight_success: straight_ok as f64 / n,
        detour_success: reached as f64 / n,
        min_singular_value,
        shrinks: 0,
        missed,
    };
    (placed, gave_up)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Detour {
    /// Beside the sphere.
    One,
    /// Beside the sphere, then beside the target on the same side.
    Two,
    /// Off the home, then off the target on the same side.
    Lift,
}

/// The first detour by which the episode reaches `goal`: one via-point beside the sphere,
/// else that point and one beside the target, else points off the home and off the target.
#[allow(clippy::too_many_arguments)]
fn detour(
    spec: &Arc<EnvSpec>,
    home: &Vector3<f64>,
    goal: &Vector3<f64>,
    center: &Vector3<f64>,
    radius: f64,
    scale: f64,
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
    // One via-point beside the sphere, then two: beside the sphere and beside the target on
    // the same side (the last leg approaches the target parallel to the straight path).
    // Last, the detour of a pick-and-place move: off the home, across, and onto the target
    // from the same side.
    for kind in [Detour::One, Detour::Two, Detour::Lift] {
        let two = kind != Detour::One;
        for k in [0.025, 0.05, 0.1, 0.2, 0.3, 0.4] {
            for u in &dirs {
                let off = u * (radius + k * scale);
                let v = if kind == Detour::Lift {
                    home + off
                } else {
                    center + off
                };
                let w = goal + off;
                if !search.contains(&v) || (two && !search.contains(&w)) {
                    continue;
                }
                let o = if two {
                    run_path(spec, &[v, w], goal)
                } else {
                    run_path(spec, &[v], goal)
                };
                if passes(&o, min_sv) {
                    return Some(o);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EnvConfig;

    /// UR3's E2 placement with its Target box `target`, missing the lattice points of the box
    /// that `missed` picks (11³ points, so the shares are exact).
    fn placement(target: Aabb, missed: impl Fn(&Vector3<f64>) -> bool) -> PlacedObstacle {
        let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        let spec = EnvSpec::load(&robot, EnvConfig::for_task("e2")).expect("UR3 loads");
        let mut task = spec.task().clone();
        task.target = target;
        let points: Vec<Vector3<f64>> = (0..11 * 11 * 11)
            .map(|i| {
                let t = Vector3::new(i % 11, (i / 11) % 11, i / 121).map(|k| k as f64 / 10.0);
                target.min + (target.max - target.min).component_mul(&t)
            })
            .collect();
        let missed: Vec<Vector3<f64>> = points.iter().copied().filter(|p| missed(p)).collect();
        PlacedObstacle {
            task,
            center: Vector3::new(0.3, 0.0, 0.1),
            radius: 0.02,
            targets: points.len(),
            hit_share: 0.3,
            straight_success: 0.7,
            detour_success: 1.0 - missed.len() as f64 / points.len() as f64,
            min_singular_value: 0.1,
            shrinks: 0,
            missed,
        }
    }

    fn ur3_box() -> Aabb {
        Aabb {
            min: Vector3::new(0.25, -0.15, 0.05),
            max: Vector3::new(0.40, 0.15, 0.25),
        }
    }

    /// Targets missed beyond x = min + 0.8·L (L the x edge): one shrink leaves the +x face
    /// at 0.85·L, still past them; the second at 0.85²·L = 0.7225·L, clear of them. The −x
    /// face and the other axes stay where they were.
    #[test]
    fn misses_at_the_far_face_move_that_face_in_until_none_is_left() {
        let b = ur3_box();
        let l = b.max.x - b.min.x;
        let plane = b.min.x + 0.8 * l;
        let first = placement(b, |p| p.x > plane);
        assert!(first.detour_success < 1.0);
        let mut tries = Vec::new();
        let mut boxes = Vec::new();
        let done = shrink_for_detours(first, [0.2, 0.4], &mut tries, |t| {
            boxes.push(t);
            Ok(Some(placement(t, |p| p.x > plane)))
        })
        .unwrap()
        .expect("two shrinks clear the misses");
        assert_eq!(done.shrinks, 2);
        assert_eq!(done.detour_success, 1.0);
        assert_eq!(tries.len(), 2);
        assert_eq!(boxes.len(), 2);
        assert!((boxes[0].max.x - (b.min.x + 0.85 * l)).abs() <= RESOLUTION_TOL);
        let t = done.task.target;
        assert!((t.max.x - (b.min.x + 0.7225 * l)).abs() <= 2.0 * RESOLUTION_TOL);
        for axis in 0..3 {
            assert!(
                (t.min[axis] - b.min[axis]).abs() <= RESOLUTION_TOL,
                "{axis}"
            );
            if axis != 0 {
                assert!(
                    (t.max[axis] - b.max[axis]).abs() <= RESOLUTION_TOL,
                    "{axis}"
                );
            }
        }
    }

    /// Misses at the low z face move that face up: 0.15·L, then 0.15·L + 0.15·0.85·L =
    /// 0.2775·L, past misses below 0.2·L.
    #[test]
    fn misses_at_a_low_face_move_it_up() {
        let b = ur3_box();
        let l = b.max.z - b.min.z;
        let plane = b.min.z + 0.2 * l;
        let mut tries = Vec::new();
        let done = shrink_for_detours(placement(b, |p| p.z < plane), [0.2, 0.4], &mut tries, |t| {
            Ok(Some(placement(t, |p| p.z < plane)))
        })
        .unwrap()
        .expect("two shrinks clear the misses");
        assert_eq!(done.shrinks, 2);
        let t = done.task.target;
        assert!((t.min.z - (b.min.z + 0.2775 * l)).abs() <= 2.0 * RESOLUTION_TOL);
        assert!((t.max.z - b.max.z).abs() <= RESOLUTION_TOL);
    }

    /// Misses beyond 0.3·L need 0.85ᵏ < 0.3, k = 8 shrinks: more than allowed, so no
    /// placement, after MAX_E2_SHRINKS tries.
    #[test]
    fn too_many_shrinks_give_no_placement() {
        let b = ur3_box();
        let plane = b.min.x + 0.3 * (b.max.x - b.min.x);
        let mut tries = Vec::new();
        let none = shrink_for_detours(placement(b, |p| p.x > plane), [0.2, 0.4], &mut tries, |t| {
            Ok(Some(placement(t, |p| p.x > plane)))
        })
        .unwrap();
        assert!(none.is_none());
        assert_eq!(tries.len(), MAX_E2_SHRINKS);
    }

    /// A smaller box on which the sphere no longer blocks the task's share, or no longer fits
    /// it, ends the shrinking with no placement.
    #[test]
    fn a_hit_share_out_of_range_or_no_fit_ends_the_shrinking() {
        let b = ur3_box();
        let plane = b.min.x + 0.8 * (b.max.x - b.min.x);
        let mut tries = Vec::new();
        let out = shrink_for_detours(placement(b, |p| p.x > plane), [0.2, 0.4], &mut tries, |t| {
            let mut p = placement(t, |_| false);
            p.hit_share = 0.46;
            Ok(Some(p))
        })
        .unwrap();
        assert!(out.is_none());
        assert_eq!(tries.len(), 1);
        let mut calls = 0;
        let out = shrink_for_detours(
            placement(b, |p| p.x > plane),
            [0.2, 0.4],
            &mut tries,
            |_| {
                calls += 1;
                Ok(None)
            },
        )
        .unwrap();
        assert!(out.is_none());
        assert_eq!(calls, 1);
    }

    /// A direction that fails with a placement to shrink for does not stop a later one that
    /// passes as it is: the later one wins, and nothing is left to shrink.
    #[test]
    fn a_clean_placement_in_a_later_direction_beats_shrinking_an_earlier_one() {
        let b = ur3_box();
        let plane = b.min.x + 0.8 * (b.max.x - b.min.x);
        let dirs = [(0, 1.0, 0.3), (1, -1.0, 0.2), (2, 1.0, 0.1)];
        let mut tried = Vec::new();
        let chosen = over_directions(&dirs, |(axis, sign, _)| {
            tried.push((axis, sign));
            match axis {
                0 => Err(Placement::Failed(
                    "misses".into(),
                    Some(Box::new(placement(b, |p| p.x > plane))),
                )),
                1 => Ok(placement(b, |_| false)),
                _ => panic!("tried past the passing direction"),
            }
        })
        .unwrap();
        assert_eq!(tried, [(0, 1.0), (1, -1.0)]);
        let Chosen::Placed(p) = chosen else {
            panic!("the clean placement was not chosen");
        };
        assert_eq!(p.detour_success, 1.0);
        assert_eq!(p.shrinks, 0);
    }

    /// When every direction fails, the placement to shrink for is the one over all directions
    /// whose detours reach the most targets (not the first direction's), and every direction's
    /// reason is kept, named by its direction.
    #[test]
    fn failing_every_direction_hands_over_the_best_placement_of_all() {
        let b = ur3_box();
        let l = b.max.x - b.min.x;
        // The first direction's detours miss the lattice points beyond 0.8·L (2 of 11 planes),
        // the second's those beyond 0.9·L (1 of 11), so the second is better; the third has
        // nothing to shrink for.
        let planes = [b.min.x + 0.8 * l, b.min.x + 0.9 * l];
        let dirs = [(0, 1.0, 0.3), (1, -1.0, 0.2), (2, 1.0, 0.1)];
        let chosen = over_directions(&dirs, |(axis, _, _)| {
            let shrinkable = planes
                .get(axis)
                .map(|&plane| Box::new(placement(b, |p| p.x > plane)));
            Err(Placement::Failed(format!("reason {axis}"), shrinkable))
        })
        .unwrap();
        let Chosen::Failed { reasons, best } = chosen else {
            panic!("a failing direction passed");
        };
        assert_eq!(
            reasons,
            [
                "towards +x: reason 0",
                "towards -y: reason 1",
                "towards +z: reason 2"
            ]
        );
        let best = best.expect("a placement to shrink for");
        let want = placement(b, |p| p.x > planes[1]).detour_success;
        assert_eq!(best.detour_success, want);
        assert!(want > placement(b, |p| p.x > planes[0]).detour_success);
    }

    /// The tolerance on the hit share is 0.05 on each side of the range.
    #[test]
    fn near_the_range_is_within_five_hundredths() {
        for (share, near) in [
            (0.151, true),
            (0.149, false),
            (0.449, true),
            (0.451, false),
            (0.3, true),
        ] {
            assert_eq!(near_range(share, [0.2, 0.4]), near, "{share}");
        }
    }

    /// A check that gives up agrees with the full one: with the limit at the number of goals
    /// the full check misses it goes through to the same figures; one below, it stops. The
    /// misses are sure: five goals lie inside a sphere placed in UR3's E2 box, clear of the
    /// home.
    #[test]
    fn giving_up_agrees_with_the_full_check() {
        let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        let base = EnvSpec::load(&robot, EnvConfig::for_task("e2")).expect("UR3 loads");
        let mut task = base.task().clone();
        let t = task.target;
        let center = t.center();
        let radius = 0.02;
        task.obstacle = Some(Obstacle::Sphere { center, radius });
        let spec = Arc::new(
            EnvSpec::new(
                base.robot().clone(),
                base.model().clone(),
                task,
                EnvConfig::for_task("e2"),
            )
            .expect("the task builds"),
        );
        let mut goals: Vec<Vector3<f64>> = (0..27)
            .map(|i| {
                let k = Vector3::new(i % 3, (i / 3) % 3, i / 9).map(|k| f64::from(k) * 0.45 + 0.05);
                t.min + (t.max - t.min).component_mul(&k)
            })
            .filter(|g| (g - center).norm() > radius + 0.01)
            .collect();
        for d in [-0.005, 0.0, 0.005] {
            goals.push(center + Vector3::new(d, 0.0, 0.0));
        }
        goals.push(center + Vector3::new(0.0, 0.005, 0.0));
        goals.push(center + Vector3::new(0.0, 0.0, -0.005));
        let options = DeriveOptions::default();
        let (full, gave_up) =
            check_until(&spec, &goals, &center, radius, 0.1, &options, usize::MAX);
        assert!(!gave_up);
        let m = full.missed.len();
        assert!(m >= 5, "the goals inside the sphere are missed: {m}");
        for g in &goals[goals.len() - 5..] {
            assert!(
                full.missed.contains(g),
                "{g:?} inside the sphere is reached"
            );
        }
        let (at, gave_up) = check_until(&spec, &goals, &center, radius, 0.1, &options, m);
        assert!(!gave_up);
        assert_eq!(at, full);
        let (_, gave_up) = check_until(&spec, &goals, &center, radius, 0.1, &options, m - 1);
        assert!(gave_up);
    }

    /// One snap to the output grid moves a face by less than this.
    const RESOLUTION_TOL: f64 = super::super::output::RESOLUTION + 1e-12;
}
