//! The Target box: the largest box of a probe grid around the home whose every probe the
//! straight-line controller reaches from the home (holding the home's orientation, clear of
//! self-collision and singularities), then verified on random points inside it and shrunk
//! where a point fails.

use super::episodes::{dominant_failure, straight_batch, PathOutcome};
use super::home::HomeCandidate;
use super::output::canonical_box;
use super::{search_box, DeriveError, DeriveOptions};
use crate::{EnvConfig, EnvSpec, Task};
use armgym_collision::{Aabb, CollisionModel};
use armgym_kinematics::Robot;
use nalgebra::Vector3;
use rand::Rng;
use std::sync::Arc;

/// Most times a box is shrunk after failed verifications before the home is given up.
pub const MAX_SHRINKS: usize = 12;

/// Share of an edge a failed verification moves one face inwards.
const SHRINK: f64 = 0.15;

/// A verified Target box.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetBox {
    /// The box.
    pub target: Aabb,
    /// Share of the probe grid reached.
    pub grid_share: f64,
    /// The last (passed) verification.
    pub verification: Verification,
    /// Shrinks before it passed.
    pub shrinks: usize,
}

impl TargetBox {
    /// Its volume [m³].
    pub fn volume(&self) -> f64 {
        super::volume(&self.target)
    }
}

/// Straight episodes to random targets of a box.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Targets drawn.
    pub targets: usize,
    /// Reached (and clear of singularities).
    pub reached: usize,
    /// Smallest σ_min along the reached paths.
    pub min_singular_value: f64,
}

impl Verification {
    /// `reached / targets`.
    pub fn success_share(&self) -> f64 {
        self.reached as f64 / self.targets.max(1) as f64
    }
}

/// Why no box was found from a home (not an error: another home may do).
#[derive(Clone, Debug, PartialEq)]
pub struct Miss {
    /// Probes reached.
    pub reached: usize,
    /// Probes tried.
    pub probes: usize,
    /// The most frequent failure.
    pub reason: String,
}

/// The E1 configuration of a derivation: the options' environment without a forced reward.
pub(crate) fn e1_config(options: &DeriveOptions) -> EnvConfig {
    EnvConfig {
        reward: None,
        ..options.config.clone()
    }
}

/// A path passes when it reached its target without coming within σ_min `min_sv` of a
/// singularity.
pub(crate) fn passes(o: &PathOutcome, min_sv: f64) -> bool {
    o.reached && o.min_singular_value >= min_sv
}

/// Uniform points in a box.
pub(crate) fn sample_box<R: Rng + ?Sized>(b: &Aabb, n: usize, rng: &mut R) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|_| {
            let mut p = Vector3::zeros();
            for i in 0..3 {
                let u: f64 = rng.random();
                p[i] = b.min[i] + (b.max[i] - b.min[i]) * u;
            }
            p
        })
        .collect()
}

/// Grows and verifies the Target box of one home.
///
/// The probe grid has `options.grid` points per axis spanning `options.box_fraction · reach`
/// around the home's end-effector; probes below the floor (plus 2 % of the reach) count as
/// unreachable. Of the boxes spanned by grid points with every probe inside reached, the
/// largest is taken (ties: centre nearest the home). It is accepted when every one of
/// `options.samples` random targets inside is reached; otherwise the face the failed targets
/// lean towards moves inwards by 15 % of its edge and the check repeats (at most
/// [`MAX_SHRINKS`] times).
///
/// # Errors
/// [`DeriveError::Env`] when an environment cannot be built (a home outside the limits).
pub fn grow_target_box<R: Rng + ?Sized>(
    robot: &Robot,
    model: &CollisionModel,
    home: &HomeCandidate,
    options: &DeriveOptions,
    reach: f64,
    rng: &mut R,
) -> Result<Result<TargetBox, Miss>, DeriveError> {
    let n = options.grid;
    let half = 0.5 * options.box_fraction * reach;
    let h = home.position;
    let coord = |axis: usize, i: usize| h[axis] - half + 2.0 * half * i as f64 / (n - 1) as f64;
    let grid = Aabb {
        min: h.add_scalar(-half),
        max: h.add_scalar(half),
    };
    let config = e1_config(options);
    let probe_task = Task::new(
        robot,
        "probe",
        &home.q,
        grid.inflated(config.step_size),
        grid,
        None,
    )?;
    let spec = Arc::new(EnvSpec::new(
        robot.clone(),
        model.clone(),
        probe_task,
        config.clone(),
    )?);
    let floor = options
        .floor
        .filter(|f| h.z >= *f)
        .map(|f| f + 0.02 * reach);
    let mut points = Vec::with_capacity(n * n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                points.push(Vector3::new(coord(0, i), coord(1, j), coord(2, k)));
            }
        }
    }
    let outcomes = straight_batch(&spec, &points);
    let ok: Vec<bool> = points
        .iter()
        .zip(&outcomes)
        .map(|(p, o)| passes(o, options.min_singular_value) && floor.is_none_or(|f| p.z >= f))
        .collect();
    let reached = ok.iter().filter(|&&b| b).count();
    let miss = |reason: String| Miss {
        reached,
        probes: points.len(),
        reason,
    };
    let Some([lo, hi]) = largest_box(&ok, n, &h, &coord) else {
        return Ok(Err(miss(format!(
            "no 2x2x2 block of probes reached; {}",
            dominant_failure(&outcomes)
        ))));
    };
    let mut target = canonical_box(
        &Aabb {
            min: Vector3::new(coord(0, lo[0]), coord(1, lo[1]), coord(2, lo[2])),
            max: Vector3::new(coord(0, hi[0]), coord(1, hi[1]), coord(2, hi[2])),
        },
        true,
    );
    let grid_share = reached as f64 / points.len() as f64;
    for shrinks in 0..=MAX_SHRINKS {
        let search = search_box::search_box(&target, &h, reach);
        let task = Task::new(robot, "e1", &home.q, search, target, None)?;
        let spec = Arc::new(EnvSpec::new(
            robot.clone(),
            model.clone(),
            task,
            config.clone(),
        )?);
        let goals = sample_box(&target, options.samples, rng);
        let outcomes = straight_batch(&spec, &goals);
        let failed: Vec<Vector3<f64>> = goals
            .iter()
            .zip(&outcomes)
            .filter(|(_, o)| !passes(o, options.min_singular_value))
            .map(|(g, _)| *g)
            .collect();
        if failed.is_empty() {
            let min_sv = outcomes
                .iter()
                .map(|o| o.min_singular_value)
                .fold(f64::INFINITY, f64::min);
            return Ok(Ok(TargetBox {
                target,
                grid_share,
                verification: Verification {
                    targets: goals.len(),
                    reached: goals.len(),
                    min_singular_value: min_sv,
                },
                shrinks,
            }));
        }
        target = shrink_towards(&target, &failed, SHRINK);
    }
    Ok(Err(miss(format!(
        "the box failed verification after {MAX_SHRINKS} shrinks"
    ))))
}

/// `target` with the face its `failed` points lean towards (their mean offset from the
/// centre, in shares of the half-edges) moved inwards by `share` of that edge, snapped inwards
/// to the output grid ([`canonical_box`]). With no failed points, `target` canonicalised.
pub(crate) fn shrink_towards(target: &Aabb, failed: &[Vector3<f64>], share: f64) -> Aabb {
    let mut target = *target;
    if !failed.is_empty() {
        let c = target.center();
        let half = target.half_extents();
        let mut lean = Vector3::zeros();
        for g in failed {
            lean += (g - c).component_div(&half.map(|v| v.max(1e-12)));
        }
        lean /= failed.len() as f64;
        let axis = lean.iamax();
        let cut = share * 2.0 * half[axis];
        if lean[axis] >= 0.0 {
            target.max[axis] -= cut;
        } else {
            target.min[axis] += cut;
        }
    }
    canonical_box(&target, true)
}

/// Grid index ranges `[lo, hi]` (inclusive, at least one cell per axis) of the largest box
/// whose every point is `ok`; ties go to the box whose centre is nearest `home`.
fn largest_box(
    ok: &[bool],
    n: usize,
    home: &Vector3<f64>,
    coord: &dyn Fn(usize, usize) -> f64,
) -> Option<[[usize; 3]; 2]> {
    // 3-D prefix sums of the failures: a box is clear when it holds none.
    let m = n + 1;
    let idx = |i: usize, j: usize, k: usize| (i * m + j) * m + k;
    let mut s = vec![0i32; m * m * m];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let bad = i32::from(!ok[(i * n + j) * n + k]);
                s[idx(i + 1, j + 1, k + 1)] = bad
                    + s[idx(i, j + 1, k + 1)]
                    + s[idx(i + 1, j, k + 1)]
                    + s[idx(i + 1, j + 1, k)]
                    - s[idx(i, j, k + 1)]
                    - s[idx(i, j + 1, k)]
                    - s[idx(i + 1, j, k)]
                    + s[idx(i, j, k)];
            }
        }
    }
    let count = |lo: [usize; 3], hi: [usize; 3]| {
        let (a, b, c) = (lo[0], lo[1], lo[2]);
        let (x, y, z) = (hi[0] + 1, hi[1] + 1, hi[2] + 1);
        s[idx(x, y, z)] - s[idx(a, y, z)] - s[idx(x, b, z)] - s[idx(x, y, c)]
            + s[idx(a, b, z)]
            + s[idx(a, y, c)]
            + s[idx(x, b, c)]
            - s[idx(a, b, c)]
    };
    let mut best: Option<([[usize; 3]; 2], usize, f64)> = None;
    for i0 in 0..n {
        for i1 in i0 + 1..n {
            for j0 in 0..n {
                for j1 in j0 + 1..n {
                    for k0 in 0..n {
                        for k1 in k0 + 1..n {
                            let cells = (i1 - i0) * (j1 - j0) * (k1 - k0);
                            if best.as_ref().is_some_and(|b| cells < b.1) {
                                continue;
                            }
                            if count([i0, j0, k0], [i1, j1, k1]) != 0 {
                                continue;
                            }
                            let centre = Vector3::new(
                                0.5 * (coord(0, i0) + coord(0, i1)),
                                0.5 * (coord(1, j0) + coord(1, j1)),
                                0.5 * (coord(2, k0) + coord(2, k1)),
                            );
                            let d = (centre - home).norm();
                            let better = match &best {
                                None => true,
                                Some((_, c, bd)) => cells > *c || d < *bd - 1e-12,
                            };
                            if better {
                                best = Some(([[i0, j0, k0], [i1, j1, k1]], cells, d));
                            }
                        }
                    }
                }
            }
        }
    }
    best.map(|(b, _, _)| b)
}
