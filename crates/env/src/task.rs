//! Reach tasks: the home configuration, the Search and Target boxes and the obstacle of an
//! environment, read from the robot file's `[tasks.NAME]` sections.
//!
//! ```toml
//! [tasks.e2]
//! home = "e2"                                                  # a name from [homes]
//! search = { center = [0.325, 0.0, 0.17], size = [0.2, 0.35, 0.3] }   # world frame (m)
//! target = { center = [0.325, 0.1, 0.1], size = [0.125, 0.1, 0.125] }
//! obstacle = { center = [0.325, -0.1, 0.2], radius = 0.015 }   # optional; or size = [..]
//! collision = "terminate"      # optional: the task's collision rule, "truncate" | "terminate"
//! collision_penalty = 1.0      # optional: subtracted from a colliding step's reward (>= 0)
//! failure = "terminate"        # optional: the rule for refused IK steps and leaving the box
//! failure_penalty = 1.0        # optional: subtracted from such a step's reward (>= 0)
//! source = "where the numbers come from"                       # optional
//! ```
//!
//! `collision`, `collision_penalty`, `failure` and `failure_penalty` are what an experiment's
//! `[environment]` keys of the same names default to on this task (an experiment's own value wins). The thesis's tasks
//! have none (its rule: truncate, no penalty); `armgym task derive` writes `"terminate"` and
//! 1.0 into the E2 tasks it derives, whose spheres block straight paths, because under
//! truncation the agents' targets bootstrap through the sphere and nothing teaches them to go
//! round it (`results/derived-e2-collision/`).
//!
//! Boxes are axis-aligned, given by centre and full edge lengths (the thesis's
//! `Environment.py` convention), and inclusive. The Target box must lie inside the Search box
//! and the home's end-effector position inside the Search box, so that every episode starts
//! in a legal state and every target can be reached without leaving it.

use crate::config::penalty_expected;
use crate::{EndRule, EnvError};
use armgym_collision::{Aabb, CollisionModel, Obstacle};
use armgym_kinematics::{fk, JointVector, Robot, RobotDocument};
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Top-level key of a robot file that this crate reads.
pub const TASKS_KEY: &str = "tasks";

/// One reach task (an environment's geometry): where the arm starts, where it may move,
/// where targets come from, and what it must avoid.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The task's name (`e1`, `e2`, or a user's).
    pub name: String,
    /// Name of the home configuration in the robot file's `[homes]` (empty for tasks built in
    /// code).
    pub home_name: String,
    /// Joint configuration every episode starts from.
    pub home: JointVector,
    /// The box the end-effector may move in (inclusive); a commanded position outside it
    /// truncates the episode without moving.
    pub search: Aabb,
    /// The box targets are drawn from, uniformly.
    pub target: Aabb,
    /// The obstacle, if any (E2: a sphere).
    pub obstacle: Option<Obstacle>,
    /// The task's collision rule, the default of [`crate::EnvConfig::collision`] (`None`:
    /// truncate, as the thesis).
    pub collision: Option<EndRule>,
    /// The task's collision penalty, the default of [`crate::EnvConfig::collision_penalty`]
    /// (`None`: 0, as the thesis). Finite and `>= 0`.
    pub collision_penalty: Option<f64>,
    /// The task's rule for refused IK steps and leaving the Search box, the default of
    /// [`crate::EnvConfig::failure`] (`None`: truncate, as the thesis).
    pub failure: Option<EndRule>,
    /// The task's penalty of such a step, the default of [`crate::EnvConfig::failure_penalty`]
    /// (`None`: 0). Finite and `>= 0`.
    pub failure_penalty: Option<f64>,
}

/// The part of a robot file this crate reads (other keys are ignored here and checked by
/// their owners).
#[derive(Deserialize)]
struct TasksFile {
    tasks: Option<BTreeMap<String, TaskSpec>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskSpec {
    home: String,
    search: BoxSpec,
    target: BoxSpec,
    obstacle: Option<ObstacleSpec>,
    collision: Option<EndRule>,
    collision_penalty: Option<f64>,
    failure: Option<EndRule>,
    failure_penalty: Option<f64>,
    #[allow(dead_code)]
    source: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxSpec {
    center: [f64; 3],
    size: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleSpec {
    center: [f64; 3],
    radius: Option<f64>,
    size: Option<[f64; 3]>,
}

impl Task {
    /// A task built in code (for robots without a robot-file task, and for tests), checked like
    /// a file's: the Target box inside the Search box, the home's end-effector inside the
    /// Search box, finite values.
    ///
    /// # Errors
    /// [`EnvError::Invalid`] (file `<task>`) naming what is wrong.
    pub fn new(
        robot: &Robot,
        name: &str,
        home: &[f64],
        search: Aabb,
        target: Aabb,
        obstacle: Option<Obstacle>,
    ) -> Result<Task, EnvError> {
        let home_v = JointVector::from_slice(home).filter(|h| h.len() == robot.dof());
        let file = Path::new("<task>");
        let Some(home_v) = home_v else {
            return Err(invalid(
                file,
                format!("tasks.{name}.home"),
                format!("{} joint values, got {}", robot.dof(), home.len()),
            ));
        };
        let task = Task {
            name: name.to_string(),
            home_name: String::new(),
            home: home_v,
            search,
            target,
            obstacle,
            collision: None,
            collision_penalty: None,
            failure: None,
            failure_penalty: None,
        };
        task.validate(robot, file, &format!("tasks.{name}"))?;
        Ok(task)
    }

    /// The thesis's static target of the prediction test (THESIS_CODE.md §2.4): the Target
    /// box's centre + (size_x/4, −size_y/4, 0), e.g. (0.35625, −0.0625, 0.095) m for the UR3's
    /// E1. It lies inside the Target box (a quarter of its size from the centre).
    pub fn static_target(&self) -> [f64; 3] {
        let c = self.target.center();
        let size = self.target.max - self.target.min;
        [c.x + size.x / 4.0, c.y - size.y / 4.0, c.z]
    }

    /// Reads task `name` from a parsed robot file.
    ///
    /// # Errors
    /// [`EnvError::MissingTask`] when the file has no `[tasks.NAME]`; as
    /// [`Task::all_from_document`] otherwise.
    pub fn from_document(doc: &RobotDocument, name: &str) -> Result<Task, EnvError> {
        let all = Task::all_from_document(doc)?;
        let available = if all.is_empty() {
            "none".to_string()
        } else {
            all.iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        all.into_iter()
            .find(|t| t.name == name)
            .ok_or_else(|| EnvError::MissingTask {
                file: doc.file.clone(),
                task: name.to_string(),
                available,
            })
    }

    /// Every task of a parsed robot file (none when it has no `tasks` section), in name order,
    /// each validated.
    ///
    /// # Errors
    /// [`EnvError::Parse`] for an unknown, missing or mistyped key (naming `tasks.NAME` and its
    /// line); [`EnvError::Invalid`] naming the key for a value out of range: an unknown home,
    /// a non-finite centre, a negative size, a Target box not inside the Search box, a home
    /// whose end-effector lies outside the Search box, an obstacle with both or neither of
    /// `radius` and `size`.
    pub fn all_from_document(doc: &RobotDocument) -> Result<Vec<Task>, EnvError> {
        if !doc.rest.contains_key(TASKS_KEY) {
            return Ok(Vec::new());
        }
        let file = &doc.file;
        let parsed: TasksFile =
            toml::from_str(doc.text()).map_err(|e| parse_error(file, doc.text(), &e))?;
        let mut out = Vec::new();
        for (name, spec) in parsed.tasks.unwrap_or_default() {
            out.push(task_of_spec(&doc.robot, file, &name, spec)?);
        }
        Ok(out)
    }

    /// The home's end-effector position (m) (world frame).
    pub fn home_position(&self, robot: &Robot) -> Vector3<f64> {
        fk(robot, &self.home)
            .map(|p| p.translation.vector)
            .unwrap_or_else(|_| Vector3::repeat(f64::NAN))
    }

    /// The obstacle's centre, if there is an obstacle (the p_O of the E2 reward).
    pub fn obstacle_center(&self) -> Option<Vector3<f64>> {
        self.obstacle.map(|o| match o {
            Obstacle::Box(b) => b.center(),
            Obstacle::Sphere { center, .. } => center,
        })
    }

    fn validate(&self, robot: &Robot, file: &Path, prefix: &str) -> Result<(), EnvError> {
        let key = |k: &str| format!("{prefix}.{k}");
        if !robot.within_limits(&self.home) {
            return Err(invalid(
                file,
                key("home"),
                format!(
                    "a configuration within the joint limits, got {:?}",
                    self.home
                ),
            ));
        }
        for (k, b) in [("search", &self.search), ("target", &self.target)] {
            let finite = b.min.iter().chain(b.max.iter()).all(|v| v.is_finite());
            if !finite || (0..3).any(|i| b.min[i] > b.max[i]) {
                return Err(invalid(
                    file,
                    key(k),
                    format!(
                        "a box with finite centre and finite sizes >= 0 [m], got min {:?} max {:?}",
                        b.min.as_slice(),
                        b.max.as_slice()
                    ),
                ));
            }
        }
        let tol = 1e-12;
        let inside = (0..3).all(|i| {
            self.target.min[i] >= self.search.min[i] - tol
                && self.target.max[i] <= self.search.max[i] + tol
        });
        if !inside {
            return Err(invalid(
                file,
                key("target"),
                format!(
                    "a box inside {prefix}.search (x {:.4}..{:.4}, y {:.4}..{:.4}, z {:.4}..{:.4})",
                    self.search.min[0],
                    self.search.max[0],
                    self.search.min[1],
                    self.search.max[1],
                    self.search.min[2],
                    self.search.max[2]
                ),
            ));
        }
        let p = self.home_position(robot);
        if !self.search.contains(&p) {
            return Err(invalid(
                file,
                key("home"),
                format!(
                    "a home whose end-effector lies in {prefix}.search, got ({:.4}, {:.4}, {:.4})",
                    p[0], p[1], p[2]
                ),
            ));
        }
        if let Some(o) = &self.obstacle {
            let ok = match o {
                Obstacle::Box(b) => {
                    b.min.iter().chain(b.max.iter()).all(|v| v.is_finite())
                        && (0..3).all(|i| b.min[i] <= b.max[i])
                }
                Obstacle::Sphere { center, radius } => {
                    center.iter().all(|v| v.is_finite()) && radius.is_finite() && *radius >= 0.0
                }
            };
            if !ok {
                return Err(invalid(
                    file,
                    key("obstacle"),
                    "a finite centre and a finite radius (or sizes) >= 0 [m]".into(),
                ));
            }
        }
        Ok(())
    }
}

fn invalid(file: &Path, key: String, expected: String) -> EnvError {
    EnvError::Invalid {
        file: file.to_path_buf(),
        key,
        expected,
    }
}

fn task_of_spec(robot: &Robot, file: &Path, name: &str, spec: TaskSpec) -> Result<Task, EnvError> {
    let key = |k: &str| format!("tasks.{name}.{k}");
    let Some(home) = robot.home(&spec.home).copied() else {
        let names: Vec<&str> = robot.homes().iter().map(|(n, _)| n.as_str()).collect();
        return Err(invalid(
            file,
            key("home"),
            format!(
                "the name of a configuration in [homes] ({}), got \"{}\"",
                if names.is_empty() {
                    "the file has none".to_string()
                } else {
                    names.join(", ")
                },
                spec.home
            ),
        ));
    };
    let parts = TaskParts {
        search: spec.search,
        target: spec.target,
        obstacle: spec.obstacle,
        collision: spec.collision,
        collision_penalty: spec.collision_penalty,
        failure: spec.failure,
        failure_penalty: spec.failure_penalty,
    };
    build_task(
        robot,
        file,
        &format!("tasks.{name}"),
        name,
        spec.home,
        home,
        parts,
    )
}

struct TaskParts {
    search: BoxSpec,
    target: BoxSpec,
    obstacle: Option<ObstacleSpec>,
    collision: Option<EndRule>,
    collision_penalty: Option<f64>,
    failure: Option<EndRule>,
    failure_penalty: Option<f64>,
}

/// A task from its parts; `prefix` names its table in messages (`tasks.e1`, `task`).
fn build_task(
    robot: &Robot,
    file: &Path,
    prefix: &str,
    name: &str,
    home_name: String,
    home: JointVector,
    spec: TaskParts,
) -> Result<Task, EnvError> {
    let key = |k: &str| format!("{prefix}.{k}");
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    let boxed = |k: &str, b: &BoxSpec| -> Result<Aabb, EnvError> {
        if !finite(&b.center) {
            return Err(invalid(
                file,
                key(&format!("{k}.center")),
                format!("three finite numbers [m], got {:?}", b.center),
            ));
        }
        if !finite(&b.size) || b.size.iter().any(|&s| s < 0.0) {
            return Err(invalid(
                file,
                key(&format!("{k}.size")),
                format!("three finite full edge lengths >= 0 [m], got {:?}", b.size),
            ));
        }
        Ok(Aabb::from_center_size(
            Vector3::from(b.center),
            Vector3::from(b.size),
        ))
    };
    let search = boxed("search", &spec.search)?;
    let target = boxed("target", &spec.target)?;
    let obstacle = match spec.obstacle {
        None => None,
        Some(o) => {
            if !finite(&o.center) {
                return Err(invalid(
                    file,
                    key("obstacle.center"),
                    format!("three finite numbers [m], got {:?}", o.center),
                ));
            }
            match (o.radius, o.size) {
                (Some(r), None) => {
                    if !(r.is_finite() && r >= 0.0) {
                        return Err(invalid(
                            file,
                            key("obstacle.radius"),
                            format!("a finite radius >= 0 [m], got {r}"),
                        ));
                    }
                    Some(Obstacle::Sphere {
                        center: Vector3::from(o.center),
                        radius: r,
                    })
                }
                (None, Some(s)) => {
                    if !finite(&s) || s.iter().any(|&v| v < 0.0) {
                        return Err(invalid(
                            file,
                            key("obstacle.size"),
                            format!("three finite full edge lengths >= 0 [m], got {s:?}"),
                        ));
                    }
                    Some(Obstacle::Box(Aabb::from_center_size(
                        Vector3::from(o.center),
                        Vector3::from(s),
                    )))
                }
                _ => {
                    return Err(invalid(
                        file,
                        key("obstacle"),
                        "either `radius` (a sphere) or `size` (a box), not both or neither".into(),
                    ))
                }
            }
        }
    };
    for (k, value) in [
        ("collision_penalty", spec.collision_penalty),
        ("failure_penalty", spec.failure_penalty),
    ] {
        if let Some(p) = value.filter(|p| !(p.is_finite() && *p >= 0.0)) {
            return Err(invalid(file, key(k), penalty_expected(p)));
        }
    }
    let task = Task {
        name: name.to_string(),
        home_name,
        home,
        search,
        target,
        obstacle,
        collision: spec.collision,
        collision_penalty: spec.collision_penalty,
        failure: spec.failure,
        failure_penalty: spec.failure_penalty,
    };
    task.validate(robot, file, prefix)?;
    Ok(task)
}

/// A TOML error with the dotted name of the section it falls in (the last `[header]` before
/// its position), e.g. ``key `tasks.e1`: TOML parse error at line 130 …``.
pub(crate) fn parse_error(file: &Path, text: &str, e: &toml::de::Error) -> EnvError {
    let section = e.span().and_then(|span| section_at(text, span.start));
    let message = e.to_string().trim_end().to_string();
    EnvError::Parse {
        file: file.to_path_buf(),
        message: match section {
            Some(s) => format!("key `{s}`: {message}"),
            None => message,
        },
    }
}

/// The header of the table that byte `offset` of `text` lies in (`tasks.e1` for an offset
/// after `[tasks.e1]`), or `None` before any header.
fn section_at(text: &str, offset: usize) -> Option<String> {
    // Up to the end of the offset's line, so that a span starting at a header counts in it.
    let offset = offset.min(text.len());
    let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let before = text.get(..end)?;
    before.lines().rev().find_map(|l| {
        let t = l.trim();
        let inner = t.strip_prefix('[')?.trim_start_matches('[');
        let end = inner.find(']')?;
        let name: String = inner[..end]
            .chars()
            .filter(|c| !c.is_whitespace() && *c != '"')
            .collect();
        // A line of a multi-line array (`[0.1, 0.2],`) is not a header.
        let header = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
            && !name.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.');
        header.then_some(name)
    })
}

/// Reads a robot file with its collision model and its tasks, rejecting any top-level key that
/// neither the kinematics, the collision nor this crate knows.
///
/// # Errors
/// As [`RobotDocument::load`], [`CollisionModel::from_document`] and
/// [`Task::all_from_document`], each naming the file and key.
pub fn load_robot_with_tasks(path: &Path) -> Result<(Robot, CollisionModel, Vec<Task>), EnvError> {
    let doc = RobotDocument::load(path)?;
    let model = CollisionModel::from_document(&doc)?;
    let tasks = Task::all_from_document(&doc)?;
    doc.deny_rest(&["colliders", "collision", TASKS_KEY])?;
    Ok((doc.robot, model, tasks))
}

/// Top-level key of an experiment file holding a task inline (`[task]`), instead of naming
/// one of the robot file's: what `armgym train` records in a run's `config.toml` when it
/// derived the task (the robot file had none).
///
/// ```toml
/// [task]
/// name = "e1"                                   # must equal environment.task
/// home = [0.1, -1.2, 1.3, -1.7, -1.6, 0.0]      # joint values [rad or m]
/// search = { center = [0.3, 0.0, 0.2], size = [0.4, 0.4, 0.4] }
/// target = { center = [0.3, 0.0, 0.15], size = [0.2, 0.2, 0.2] }
/// obstacle = { center = [0.3, 0.1, 0.2], radius = 0.02 }   # optional
/// pairs = [[0, 3], [0, 4]]                      # optional: self-collision pairs replacing
///                                               # the robot file's list
/// source = "how it was derived"                 # optional
/// ```
pub const INLINE_TASK_KEY: &str = "task";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InlineSpec {
    name: String,
    home: Vec<f64>,
    search: BoxSpec,
    target: BoxSpec,
    obstacle: Option<ObstacleSpec>,
    collision: Option<EndRule>,
    collision_penalty: Option<f64>,
    failure: Option<EndRule>,
    failure_penalty: Option<f64>,
    pairs: Option<Vec<[i64; 2]>>,
    #[allow(dead_code)]
    source: Option<String>,
}

/// A task given inline in an experiment file ([`INLINE_TASK_KEY`]), with the self-collision
/// pair list it was derived with, if it carries one.
#[derive(Clone, Debug, PartialEq)]
pub struct InlineTask {
    /// The task (home name empty: its joints are given inline).
    pub task: Task,
    /// Pairs replacing the collision model's, each `[i, j]`, `i < j`.
    pub pairs: Option<Vec<[u16; 2]>>,
}

impl InlineTask {
    /// Parses an inline task table read from experiment `file` for `robot`.
    ///
    /// # Errors
    /// [`EnvError::Parse`] for an unknown, missing or mistyped key (`task.…`);
    /// [`EnvError::Invalid`] naming the key for a home of the wrong length or outside the
    /// limits, or a box or obstacle as [`Task::all_from_document`] rejects it.
    pub fn parse(robot: &Robot, file: &Path, table: &toml::Table) -> Result<InlineTask, EnvError> {
        let spec: InlineSpec =
            toml::Value::Table(table.clone())
                .try_into()
                .map_err(|e: toml::de::Error| EnvError::Parse {
                    file: file.to_path_buf(),
                    message: format!("key `{INLINE_TASK_KEY}`: {}", e.to_string().trim_end()),
                })?;
        let prefix = INLINE_TASK_KEY;
        let home = JointVector::from_slice(&spec.home)
            .filter(|h| h.len() == robot.dof() && h.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                invalid(
                    file,
                    format!("{prefix}.home"),
                    format!(
                        "{} finite joint values, got {:?}",
                        robot.dof(),
                        spec.home.as_slice()
                    ),
                )
            })?;
        let parts = TaskParts {
            search: spec.search,
            target: spec.target,
            obstacle: spec.obstacle,
            collision: spec.collision,
            collision_penalty: spec.collision_penalty,
            failure: spec.failure,
            failure_penalty: spec.failure_penalty,
        };
        let task = build_task(robot, file, prefix, &spec.name, String::new(), home, parts)?;
        let pairs = spec.pairs.map(|list| {
            list.into_iter()
                .map(|[i, j]| {
                    let f = |v: i64| u16::try_from(v).unwrap_or(u16::MAX);
                    [f(i.min(j)), f(i.max(j))]
                })
                .collect()
        });
        Ok(InlineTask { task, pairs })
    }

    /// Replaces `model`'s pair list by this task's, if it has one.
    ///
    /// # Errors
    /// [`EnvError::Invalid`] (key `task.pairs[k]`) for a pair out of range or within the
    /// model's neighbour offset.
    pub fn apply_pairs(&self, model: &mut CollisionModel, file: &Path) -> Result<(), EnvError> {
        let Some(pairs) = &self.pairs else {
            return Ok(());
        };
        let n = model.len();
        for (k, &[i, j]) in pairs.iter().enumerate() {
            let (i, j) = (usize::from(i), usize::from(j));
            if !(i < j && j < n && j - i > model.offset) {
                return Err(invalid(
                    file,
                    format!("{INLINE_TASK_KEY}.pairs[{k}]"),
                    format!(
                        "two collider indices in 0..{n} with j - i > offset = {}, got [{i}, {j}]",
                        model.offset
                    ),
                ));
            }
        }
        model.pairs = pairs.clone();
        model.pair_source = armgym_collision::PairSource::Stored;
        Ok(())
    }
}
