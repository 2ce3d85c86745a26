//! Tasks derived from the arm alone (issue 16): a home configuration, Target and Search boxes
//! for E1, and for E2 an obstacle sphere that blocks a share of the straight paths while a
//! detour exists for every target — from forward and inverse kinematics, the joint limits and
//! the collision model, with every claim verified by the environment's own stepping.
//!
//! The driver [`derive_tasks`] runs the stages, one concept per file:
//!
//! - [`colliders`]: the pair list (reduced from random configurations when the file stores
//!   none; the colliders themselves are generated from the DH geometry by
//!   `armgym_collision` when the file has no `[[colliders]]`);
//! - [`home`]: candidate homes inside the limits with a margin, free of self-collision, of high
//!   manipulability, with the tool along a fixed world direction (down where the arm allows);
//! - [`target_box`]: the largest box of a probe grid around the home whose points the
//!   straight-line controller reaches from the home, then verified on random points;
//! - [`search_box`]: the Target box and the home's end-effector, grown by a margin;
//! - [`obstacle`]: the E2 sphere and its detour check;
//! - [`episodes`]: the straight-line and via-point episodes every check runs, through
//!   [`crate::Env`];
//! - [`output`]: the derived sections as robot-file TOML and as an experiment's inline `[task]`.
//!
//! Every random draw comes from [`DeriveOptions::seed`]; parallel checks collect results in
//! input order, so the same seed gives the same task on any number of threads.

pub mod colliders;
pub mod episodes;
pub mod home;
pub mod obstacle;
pub mod output;
pub mod search_box;
pub mod target_box;

use crate::{EndRule, EnvConfig, EnvError, Task};
use armgym_collision::{Aabb, CollisionModel};
use armgym_kinematics::{sample_workspace, Robot};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Name of the home a derived task starts from, in the robot file's `[homes]`.
pub const DERIVED_HOME: &str = "derived";

/// Default edge of the Target box's probe grid as a fraction of the arm's reach.
///
/// Calibrated on the thesis's six hand-made E1 boxes, whose cube-equivalent edge is 0.12–0.29
/// of the reach (median 0.17): the box found in a grid of edge `0.25 · reach` has a
/// cube-equivalent edge of 0.7–1.0 of the grid's on the twelve arms of `robots/`, 0.64–1.45
/// times the thesis's volume on UR3, IRB 120 and Epson LS3. Twice that (0.5, the first
/// default) gave boxes 2–20 times the thesis's, which the published TD3 settings did not learn
/// within 30 000 steps on two of four added arms (`results/derived-tasks/`).
pub const BOX_FRACTION: f64 = 0.25;

/// Which tasks to derive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskChoice {
    /// E1 only (no obstacle).
    E1,
    /// E2 (derives E1's boxes first: E2's targets are part of them).
    E2,
    /// Both.
    Both,
}

/// Settings of a derivation; [`Default`] is what `armgym task derive` uses.
#[derive(Clone, Debug, PartialEq)]
pub struct DeriveOptions {
    /// Seed of every random draw (0).
    pub seed: u64,
    /// Random targets each task is verified on (1 000).
    pub samples: usize,
    /// Configurations drawn when searching the home (4 000).
    pub home_samples: usize,
    /// Home candidates a Target box is grown for; the one with the largest verified box wins
    /// (3).
    pub home_candidates: usize,
    /// Random configurations of the pair reduction when the file stores no pair list
    /// (100 000, the thesis's).
    pub pair_samples: usize,
    /// Probe points per axis of the grid the Target box is chosen from (9).
    pub grid: usize,
    /// Edge of the probe grid as a fraction of the arm's reach ([`BOX_FRACTION`], 0.25): a
    /// bigger arm gets a bigger box, of about the thesis's size relative to the arm.
    pub box_fraction: f64,
    /// World height below which no target is placed (the table the arm stands on), `None` for
    /// no floor (0 m). Ignored when the home's end-effector is itself below it.
    pub floor: Option<f64>,
    /// Straight paths that must stay at least this far from a singularity: the smallest
    /// singular value of the Jacobian at every step (1e-3; the environment rejects below
    /// 1e-10).
    pub min_singular_value: f64,
    /// The share of straight paths the E2 sphere must block ([0.2, 0.4]).
    pub hit_share: [f64; 2],
    /// Which tasks.
    pub tasks: TaskChoice,
    /// The environment the tasks are verified in (its `task` is ignored).
    pub config: EnvConfig,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            seed: 0,
            samples: 1000,
            home_samples: 4000,
            home_candidates: 3,
            pair_samples: 100_000,
            grid: 9,
            box_fraction: BOX_FRACTION,
            floor: Some(0.0),
            min_singular_value: 1e-3,
            hit_share: [0.2, 0.4],
            tasks: TaskChoice::Both,
            config: EnvConfig::default(),
        }
    }
}

/// Why a derivation failed. Every message starts with the robot file.
#[derive(Debug, thiserror::Error)]
pub enum DeriveError {
    /// Bad options.
    #[error("{file}: derivation option `{key}`: expected {expected}")]
    Options {
        /// The robot file.
        file: PathBuf,
        /// The option.
        key: &'static str,
        /// What was expected.
        expected: String,
    },
    /// Every sampled configuration collides with itself.
    #[error(
        "{file}: the arm collides with itself at every one of {samples} sampled configurations \
         (first: colliders `{first}` and `{second}`): check the DH table and the colliders"
    )]
    AlwaysSelfColliding {
        /// The robot file.
        file: PathBuf,
        /// Configurations drawn.
        samples: usize,
        /// Name of the first collider of a colliding pair.
        first: String,
        /// Name of the second.
        second: String,
    },
    /// No home candidate passed the tests.
    #[error("{file}: no home configuration found: {reason}")]
    NoHome {
        /// The robot file.
        file: PathBuf,
        /// Why.
        reason: String,
    },
    /// No home has a region reachable with its tool orientation.
    #[error(
        "{file}: no region reachable with one tool orientation: from each of {homes} home \
         candidates the straight-line controller holding the home's orientation reached {best} \
         (best) of {probes} probe points around it, too few for a box ({reason})"
    )]
    NoTargetRegion {
        /// The robot file.
        file: PathBuf,
        /// Homes tried.
        homes: usize,
        /// Most probe points reached from one home.
        best: usize,
        /// Probe points per home.
        probes: usize,
        /// The most frequent way the probes failed.
        reason: String,
    },
    /// No obstacle sphere met the E2 conditions.
    #[error("{file}: no E2 obstacle found: {reason}")]
    NoObstacle {
        /// The robot file.
        file: PathBuf,
        /// Why.
        reason: String,
    },
    /// Building an environment failed.
    #[error(transparent)]
    Env(#[from] EnvError),
}

/// The derived home.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HomeSummary {
    /// Joint values [rad or m].
    pub q: Vec<f64>,
    /// End-effector position [m].
    pub position: [f64; 3],
    /// The world direction the tool's z axis points along (`-z`, `+x`, …).
    pub tool_direction: String,
    /// Angle between the tool's z axis and that direction [deg] (0 when snapped exactly).
    pub tool_angle_deg: f64,
    /// Yoshikawa manipulability of the full Jacobian.
    pub manipulability: f64,
    /// Smallest singular value of the Jacobian.
    pub min_singular_value: f64,
    /// Smallest distance to a joint limit as a share of the joint's range (≥ 0.15 by
    /// construction, less after the orientation was snapped).
    pub limit_margin: f64,
    /// Collision-free configurations among those drawn for the home search.
    pub collision_free_share: f64,
}

/// One derived task with its verification figures.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedTask {
    /// The task (home name [`DERIVED_HOME`]).
    pub task: Task,
    /// Figures for the JSON summary.
    pub summary: TaskSummary,
}

/// The verification figures of a derived task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskSummary {
    /// `e1` or `e2`.
    pub name: String,
    /// Target box centre and size [m].
    pub target: [[f64; 3]; 2],
    /// Search box centre and size [m].
    pub search: [[f64; 3]; 2],
    /// Target box volume [m³].
    pub target_volume: f64,
    /// Search box volume [m³].
    pub search_volume: f64,
    /// Random targets checked.
    pub samples: usize,
    /// Share of them the straight-line controller reaches from the home (E1: 1 by
    /// construction of an accepted box; E2: the paths the sphere does not block).
    pub straight_success: f64,
    /// Smallest σ_min of the Jacobian along the straight paths that reached their target.
    pub path_min_singular_value: f64,
    /// E2: obstacle centre [m] and radius [m].
    pub obstacle: Option<([f64; 3], f64)>,
    /// E2: share of straight paths the obstacle blocks.
    pub obstacle_hit_share: Option<f64>,
    /// E2: share of targets reached straight or by a detour through one or two via-points.
    pub detour_success: Option<f64>,
    /// Times the Target box was shrunk after a failed verification.
    pub shrinks: usize,
}

/// The pair list derived when the file stores none.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairSummary {
    /// Colliders.
    pub colliders: usize,
    /// Whether they were generated from the DH geometry (the file has no `[[colliders]]`).
    pub generated: bool,
    /// Random configurations drawn.
    pub samples: usize,
    /// The kept pairs.
    pub pairs: Vec<[u16; 2]>,
    /// Pairs that overlapped in every sample (dropped: touching by construction).
    pub always_touching: Vec<[u16; 2]>,
}

/// Everything a derivation found.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The robot file.
    pub file: PathBuf,
    /// The options used.
    pub options: DeriveOptions,
    /// The arm's reach: the largest distance of the end-effector from the base origin over
    /// random configurations [m].
    pub reach: f64,
    /// The collision model the tasks were verified with.
    pub model: CollisionModel,
    /// The pair list, when it was derived here (the file stores none).
    pub pairs: Option<PairSummary>,
    /// The home.
    pub home: HomeSummary,
    /// Share of the chosen home's probe grid the straight-line controller reached.
    pub grid_reachable_share: f64,
    /// E1, when asked for.
    pub e1: Option<DerivedTask>,
    /// E2, when asked for.
    pub e2: Option<DerivedTask>,
    /// Why E2 was not derived when both tasks were asked for (E1 is still returned); with
    /// [`TaskChoice::E2`] alone the failure is the error.
    pub e2_error: Option<String>,
}

impl Derivation {
    /// The derived tasks, E1 first.
    pub fn tasks(&self) -> impl Iterator<Item = &DerivedTask> {
        self.e1.iter().chain(self.e2.iter())
    }
}

/// Derives the tasks of `robot` with collision model `model` (as read from `file`, which only
/// names it in messages).
///
/// # Errors
/// [`DeriveError`] naming the file and what failed: bad options, an arm that collides with
/// itself at every sample, no home, no region reachable with one orientation, no E2 sphere.
pub fn derive_tasks(
    robot: &Robot,
    model: &CollisionModel,
    file: &Path,
    options: &DeriveOptions,
) -> Result<Derivation, DeriveError> {
    check_options(file, options)?;
    let file_buf = file.to_path_buf();
    let mut rng = ChaCha12Rng::seed_from_u64(options.seed);
    let (model, pairs) = colliders::prepare_model(robot, model, options.pair_samples, &mut rng);
    let reach = arm_reach(robot, &mut rng);
    let homes = home::home_candidates(robot, &model, file, options, reach, &mut rng)?;
    // Grow a Target box from each candidate; keep the largest verified one.
    let mut best: Option<(home::HomeCandidate, target_box::TargetBox)> = None;
    let mut best_probe = 0usize;
    let mut probes = 0usize;
    let mut reasons = Vec::new();
    for (k, h) in homes.iter().enumerate() {
        let mut sub = ChaCha12Rng::seed_from_u64(options.seed ^ (0x7461_7267_6574 + k as u64));
        match target_box::grow_target_box(robot, &model, h, options, reach, &mut sub)? {
            Ok(b) => {
                let better = best
                    .as_ref()
                    .is_none_or(|(_, cur)| b.volume() > cur.volume() * (1.0 + 1e-9));
                if better {
                    best = Some((h.clone(), b));
                }
            }
            Err(miss) => {
                best_probe = best_probe.max(miss.reached);
                probes = miss.probes;
                reasons.push(miss.reason);
            }
        }
    }
    let Some((home, tbox)) = best else {
        return Err(DeriveError::NoTargetRegion {
            file: file_buf,
            homes: homes.len(),
            best: best_probe,
            probes,
            reason: reasons.first().cloned().unwrap_or_default(),
        });
    };
    let search = search_box::search_box(&tbox.target, &home.position, reach);
    let e1_task = make_task(robot, "e1", &home, search, tbox.target, None)?;
    let e1 = DerivedTask {
        summary: TaskSummary {
            name: "e1".into(),
            target: center_size(&tbox.target),
            search: center_size(&search),
            target_volume: volume(&tbox.target),
            search_volume: volume(&search),
            samples: tbox.verification.targets,
            straight_success: tbox.verification.success_share(),
            path_min_singular_value: tbox.verification.min_singular_value,
            obstacle: None,
            obstacle_hit_share: None,
            detour_success: None,
            shrinks: tbox.shrinks,
        },
        task: e1_task,
    };
    let grid_reachable_share = tbox.grid_share;
    let want_e1 = matches!(options.tasks, TaskChoice::E1 | TaskChoice::Both);
    let home_summary = home.summary(robot);
    let e1_kept = want_e1.then(|| e1.clone());
    let finish = |e2: Option<DerivedTask>, e2_error: Option<String>| Derivation {
        file: file_buf.clone(),
        options: options.clone(),
        reach,
        pairs: pairs.clone(),
        home: home_summary.clone(),
        grid_reachable_share,
        e1: e1_kept.clone(),
        e2,
        e2_error,
        model: model.clone(),
    };
    let e2 = if matches!(options.tasks, TaskChoice::E2 | TaskChoice::Both) {
        let mut sub = ChaCha12Rng::seed_from_u64(options.seed ^ 0x6f62_7374_6163_6c65);
        let o =
            match obstacle::place_obstacle(robot, &model, &e1.task, file, options, reach, &mut sub)
            {
                Ok(o) => o,
                Err(e) if options.tasks == TaskChoice::Both => {
                    return Ok(finish(None, Some(e.to_string())));
                }
                Err(e) => return Err(e),
            };
        let mut task = o.task;
        task.home_name = DERIVED_HOME.to_string();
        task.collision = Some(E2_COLLISION);
        task.collision_penalty = Some(E2_COLLISION_PENALTY);
        Some(DerivedTask {
            summary: TaskSummary {
                name: "e2".into(),
                target: center_size(&task.target),
                search: center_size(&task.search),
                target_volume: volume(&task.target),
                search_volume: volume(&task.search),
                samples: o.targets,
                straight_success: o.straight_success,
                path_min_singular_value: o.min_singular_value,
                obstacle: Some((o.center.into(), o.radius)),
                obstacle_hit_share: Some(o.hit_share),
                detour_success: Some(o.detour_success),
                shrinks: o.shrinks,
            },
            task,
        })
    } else {
        None
    };
    Ok(finish(e2, None))
}

/// The collision rule of a derived E2 task. Its sphere blocks a share of the straight paths,
/// and under the thesis's truncation the agents' targets bootstrap through the sphere, so a
/// policy goes straight (UR3's derived E2 at 100 000 steps: 0.75, the straight line's 0.75); a
/// terminal collision teaches it to go round (`results/derived-e2-collision/`).
pub const E2_COLLISION: EndRule = EndRule::Terminate;

/// The penalty of a collision on a derived E2 task: 0.3 collapsed into crashing at once, 3.0
/// into episodes that stall, 1.0 went round (UR3, `results/derived-e2-collision/`).
pub const E2_COLLISION_PENALTY: f64 = 1.0;

fn check_options(file: &Path, o: &DeriveOptions) -> Result<(), DeriveError> {
    let bad = |key: &'static str, expected: &str| {
        Err(DeriveError::Options {
            file: file.to_path_buf(),
            key,
            expected: expected.to_string(),
        })
    };
    if o.samples == 0 {
        return bad("samples", "at least 1 verification target");
    }
    if o.home_samples == 0 || o.home_candidates == 0 {
        return bad("home_samples", "at least 1 configuration and 1 candidate");
    }
    if o.grid < 3 {
        return bad("grid", "at least 3 probe points per axis");
    }
    if !(o.box_fraction.is_finite() && o.box_fraction > 0.0) {
        return bad("box_fraction", "a finite fraction > 0");
    }
    let [lo, hi] = o.hit_share;
    if !(0.0 < lo && lo <= hi && hi < 1.0) {
        return bad("hit_share", "0 < low <= high < 1");
    }
    if !(o.min_singular_value.is_finite() && o.min_singular_value >= 0.0) {
        return bad("min_singular_value", "a finite value >= 0");
    }
    Ok(())
}

/// The largest end-effector distance from the base origin over 4 000 random configurations.
fn arm_reach(robot: &Robot, rng: &mut ChaCha12Rng) -> f64 {
    let origin = robot.base().translation.vector;
    sample_workspace(robot, 4000, rng)
        .iter()
        .map(|p| (p.coords - origin).norm())
        .fold(0.0, f64::max)
}

fn make_task(
    robot: &Robot,
    name: &str,
    home: &home::HomeCandidate,
    search: Aabb,
    target: Aabb,
    obstacle: Option<armgym_collision::Obstacle>,
) -> Result<Task, EnvError> {
    let mut t = Task::new(robot, name, &home.q, search, target, obstacle)?;
    t.home_name = DERIVED_HOME.to_string();
    Ok(t)
}

/// Centre and full edge lengths of a box.
pub fn center_size(b: &Aabb) -> [[f64; 3]; 2] {
    let c = b.center();
    let s = b.max - b.min;
    [[c.x, c.y, c.z], [s.x, s.y, s.z]]
}

/// Volume of a box [m³].
pub fn volume(b: &Aabb) -> f64 {
    let s: Vector3<f64> = b.max - b.min;
    s.x.max(0.0) * s.y.max(0.0) * s.z.max(0.0)
}

/// The derivation's checks run on any task (e.g. a hand-made one, for comparison).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskCheck {
    /// Random targets drawn in the Target box.
    pub samples: usize,
    /// Share the straight-line controller reaches from the home (clear of σ_min).
    pub straight_success: f64,
    /// With a spherical obstacle: the share of straight paths ending on it.
    pub obstacle_hit_share: Option<f64>,
    /// With a spherical obstacle: the share reached straight or by a detour.
    pub detour_success: Option<f64>,
}

/// Runs the straight-line check (and, for a task with a spherical obstacle, the hit share and
/// the detour check of [`obstacle`]) on `samples` random targets of `task`, seeded.
///
/// # Errors
/// [`DeriveError::Env`] when the environment cannot be built.
pub fn check_task(
    robot: &Robot,
    model: &CollisionModel,
    task: &Task,
    options: &DeriveOptions,
) -> Result<TaskCheck, DeriveError> {
    let mut rng = ChaCha12Rng::seed_from_u64(options.seed);
    let reach = arm_reach(robot, &mut rng);
    let config = target_box::e1_config(options);
    let spec = std::sync::Arc::new(crate::EnvSpec::new(
        robot.clone(),
        model.clone(),
        task.clone(),
        config,
    )?);
    let goals = target_box::sample_box(&task.target, options.samples, &mut rng);
    match task.obstacle {
        Some(armgym_collision::Obstacle::Sphere { center, radius }) => {
            let p = obstacle::check_all(
                &spec,
                &goals,
                &center,
                radius,
                obstacle::obstacle_scale(options, reach),
                options,
            );
            Ok(TaskCheck {
                samples: goals.len(),
                straight_success: p.straight_success,
                obstacle_hit_share: Some(p.hit_share),
                detour_success: Some(p.detour_success),
            })
        }
        _ => {
            let o = episodes::straight_batch(&spec, &goals);
            let ok = o
                .iter()
                .filter(|o| target_box::passes(o, options.min_singular_value))
                .count();
            Ok(TaskCheck {
                samples: goals.len(),
                straight_success: ok as f64 / goals.len().max(1) as f64,
                obstacle_hit_share: None,
                detour_success: None,
            })
        }
    }
}
