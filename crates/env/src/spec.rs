//! The resolved, immutable definition of an environment: robot, collision model, task,
//! configuration and everything derived from them once (the home orientation, the solver
//! options, the swept sample times, the observation scaling). Shared by every copy of the
//! environment (`Arc<EnvSpec>`).

use crate::config::{penalty_expected, EndRule, EnvConfig, JointProfile, RewardKind};
use crate::task::{load_robot_with_tasks, Task};
use crate::{EndReason, EnvError, OBS_LEN};
use armgym_collision::{CollisionModel, InformedIkOptions, Obstacles};
use armgym_kinematics::{fk, Robot};
use armgym_trajectory::{Lspb, Profile, Quintic};
use nalgebra::{Rotation3, Vector3};
use std::path::Path;

/// An environment's definition. Build it with [`EnvSpec::new`] or [`EnvSpec::load`], wrap it
/// in an `Arc` and hand it to [`crate::Env`] or [`crate::VecEnv`].
#[derive(Clone, Debug)]
pub struct EnvSpec {
    robot: Robot,
    model: CollisionModel,
    obstacles: Obstacles,
    task: Task,
    config: EnvConfig,
    reward: RewardKind,
    collision: EndRule,
    collision_penalty: f64,
    failure: EndRule,
    failure_penalty: f64,
    ik: InformedIkOptions,
    home_rotation: Rotation3<f64>,
    home_position: Vector3<f64>,
    obstacle_center: Vector3<f64>,
    /// Fractions s(t_k) ∈ (0, 1) of the joint motion at the swept samples' times.
    sweep: Vec<f64>,
    /// Observation scaling: x_obs = (x − offset) · scale (identity when not normalising).
    pos_offset: Vector3<f64>,
    pos_scale: Vector3<f64>,
    vel_scale: f64,
}

impl EnvSpec {
    /// An environment from a robot, its collision model, a task and a configuration
    /// (`config.task` is not consulted: `task` is used).
    ///
    /// # Errors
    /// As [`EnvConfig::validate`] (file `<config>`); [`EnvError::Invalid`] for reward `e2` on a
    /// task without an obstacle, a home configuration of the wrong length, or a task's
    /// collision or failure penalty that is negative or not finite.
    pub fn new(
        robot: Robot,
        model: CollisionModel,
        task: Task,
        config: EnvConfig,
    ) -> Result<EnvSpec, EnvError> {
        let file = Path::new("<config>");
        config.validate(file, "")?;
        if task.home.len() != robot.dof() {
            return Err(EnvError::Invalid {
                file: file.into(),
                key: format!("tasks.{}.home", task.name),
                expected: format!("{} joint values, got {}", robot.dof(), task.home.len()),
            });
        }
        let reward = match (config.reward, task.obstacle) {
            (Some(RewardKind::E2), None) => {
                return Err(EnvError::Invalid {
                    file: file.into(),
                    key: "reward".into(),
                    expected: format!(
                        "\"e1\": task `{}` has no obstacle for the E2 penalty",
                        task.name
                    ),
                })
            }
            (Some(r), _) => r,
            (None, Some(_)) => RewardKind::E2,
            (None, None) => RewardKind::E1,
        };
        // Each key of the end rules: the experiment's, else the task's, else the thesis's.
        let collision = config.collision.or(task.collision).unwrap_or_default();
        let failure = config.failure.or(task.failure).unwrap_or_default();
        let penalty = |k: &str, c: Option<f64>, t: Option<f64>| {
            let p = c.or(t).unwrap_or(0.0);
            if p.is_finite() && p >= 0.0 {
                Ok(p)
            } else {
                Err(EnvError::Invalid {
                    file: file.into(),
                    key: format!("tasks.{}.{k}", task.name),
                    expected: penalty_expected(p),
                })
            }
        };
        let collision_penalty = penalty(
            "collision_penalty",
            config.collision_penalty,
            task.collision_penalty,
        )?;
        let failure_penalty = penalty(
            "failure_penalty",
            config.failure_penalty,
            task.failure_penalty,
        )?;
        let home = fk(&robot, &task.home)?;
        let obstacles = Obstacles {
            items: task.obstacle.into_iter().collect(),
            sphere_mode: config.sphere_mode,
            margin: config.obstacle_margin,
        };
        let sweep = sweep_fractions(config.profile, config.step_duration, config.swept_samples);
        let (pos_offset, pos_scale, vel_scale) = if config.normalize_observations {
            let h = task.search.half_extents();
            let inv = h.map(|v| if v > 0.0 { 1.0 / v } else { 1.0 });
            (
                task.search.center(),
                inv,
                config.step_duration / config.step_size,
            )
        } else {
            (Vector3::zeros(), Vector3::repeat(1.0), 1.0)
        };
        Ok(EnvSpec {
            ik: config.ik.options(),
            obstacle_center: task.obstacle_center().unwrap_or_else(Vector3::zeros),
            home_rotation: home.rotation,
            home_position: home.translation.vector,
            robot,
            model,
            obstacles,
            task,
            config,
            reward,
            collision,
            collision_penalty,
            failure,
            failure_penalty,
            sweep,
            pos_offset,
            pos_scale,
            vel_scale,
        })
    }

    /// Reads a robot file (with its collision model and tasks) and builds the environment of
    /// task `config.task`.
    ///
    /// # Errors
    /// As [`load_robot_with_tasks`]; [`EnvError::MissingTask`]; as [`EnvSpec::new`].
    pub fn load(robot_file: &Path, config: EnvConfig) -> Result<EnvSpec, EnvError> {
        let (robot, model, tasks) = load_robot_with_tasks(robot_file)?;
        let available = if tasks.is_empty() {
            "none".to_string()
        } else {
            tasks
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let Some(task) = tasks.into_iter().find(|t| t.name == config.task) else {
            return Err(EnvError::MissingTask {
                file: robot_file.to_path_buf(),
                task: config.task.clone(),
                available,
            });
        };
        EnvSpec::new(robot, model, task, config)
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// Its collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }
    /// The obstacles checked (the task's, with the configured sphere mode).
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }
    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }
    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }
    /// The reward in force (resolved from the configuration and the task).
    pub fn reward_kind(&self) -> RewardKind {
        self.reward
    }
    /// The collision rule in force: `environment.collision`, else the task's, else
    /// [`EndRule::Truncate`] (the thesis).
    pub fn collision(&self) -> EndRule {
        self.collision
    }
    /// The penalty of a colliding step in force: `environment.collision_penalty`, else the
    /// task's, else 0 (the thesis).
    pub fn collision_penalty(&self) -> f64 {
        self.collision_penalty
    }
    /// The rule in force for a refused IK step or one that would leave the Search box:
    /// `environment.failure`, else the task's, else [`EndRule::Truncate`] (the thesis).
    pub fn failure(&self) -> EndRule {
        self.failure
    }
    /// The penalty of such a step in force: `environment.failure_penalty`, else the task's,
    /// else 0 (the thesis).
    pub fn failure_penalty(&self) -> f64 {
        self.failure_penalty
    }
    /// The rule and the penalty for a step that ended for `reason`: the collision rule for
    /// [`EndReason::Obstacle`] and [`EndReason::SelfCollision`], the failure rule for a refused
    /// IK step or leaving the Search box, and truncation without penalty for the time limit
    /// (and success, which is no failure).
    #[inline]
    pub fn end_rule(&self, reason: EndReason) -> (EndRule, f64) {
        match reason {
            EndReason::Obstacle | EndReason::SelfCollision => {
                (self.collision, self.collision_penalty)
            }
            EndReason::OutsideSearch
            | EndReason::NotConverged
            | EndReason::JointLimit
            | EndReason::Numerical
            | EndReason::Singular => (self.failure, self.failure_penalty),
            EndReason::TimeLimit | EndReason::Success => (EndRule::Truncate, 0.0),
        }
    }
    /// The solver options of a step.
    pub fn ik_options(&self) -> &InformedIkOptions {
        &self.ik
    }
    /// The end-effector orientation held during the episode (FK of the home).
    pub fn home_rotation(&self) -> &Rotation3<f64> {
        &self.home_rotation
    }
    /// The end-effector position at the home (m).
    pub fn home_position(&self) -> Vector3<f64> {
        self.home_position
    }
    /// Fractions of the joint motion at which swept collision samples are taken (empty when
    /// the swept mode is off).
    pub fn sweep_fractions(&self) -> &[f64] {
        &self.sweep
    }

    /// The reward of end-effector position `p` for target `goal` (both in metres): E1
    /// `−‖p − goal‖`, E2 `−(‖p − goal‖ + γ_O / (1 + ‖p − p_O‖))`.
    #[inline]
    pub fn reward(&self, p: &Vector3<f64>, goal: &Vector3<f64>) -> f64 {
        let d = (p - goal).norm();
        match self.reward {
            RewardKind::E1 => -d,
            RewardKind::E2 => {
                -(d + self.config.obstacle_penalty / (1.0 + (p - self.obstacle_center).norm()))
            }
        }
    }

    /// The reward for a batch of (achieved, desired) goal pairs as they appear in observations
    /// (normalised when the environment normalises), each `N × 3` row-major, into `out` (N):
    /// what hindsight relabelling calls. The same formula as the step reward, evaluated from
    /// the f32 values.
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when the lengths are not `3·N`, `3·N` and `N`.
    pub fn compute_reward(
        &self,
        achieved: &[f32],
        desired: &[f32],
        out: &mut [f32],
    ) -> Result<(), EnvError> {
        let n = out.len();
        check_len("achieved", achieved.len(), 3 * n)?;
        check_len("desired", desired.len(), 3 * n)?;
        for ((a, d), r) in achieved
            .chunks_exact(3)
            .zip(desired.chunks_exact(3))
            .zip(out.iter_mut())
        {
            let p = self.decode_position(a);
            let g = self.decode_position(d);
            *r = self.reward(&p, &g) as f32;
        }
        Ok(())
    }

    /// Whether `achieved` is a success for `desired` (observation values, each 3 long):
    /// distance strictly below the success distance.
    pub fn is_success(&self, achieved: &[f32], desired: &[f32]) -> bool {
        (self.decode_position(achieved) - self.decode_position(desired)).norm()
            < self.config.success_distance
    }

    /// A position in metres from its observation form (3 values).
    pub fn decode_position(&self, x: &[f32]) -> Vector3<f64> {
        let v = Vector3::new(f64::from(x[0]), f64::from(x[1]), f64::from(x[2]));
        v.component_div(&self.pos_scale) + self.pos_offset
    }

    /// Writes the observation of state (position `p`, velocity `v`, target `goal`) into
    /// `out` ([`OBS_LEN`] values): `[p, v, p, goal]`, scaled if the environment normalises.
    #[inline]
    pub fn encode(&self, p: &Vector3<f64>, v: &Vector3<f64>, goal: &Vector3<f64>, out: &mut [f32]) {
        let pn = (p - self.pos_offset).component_mul(&self.pos_scale);
        let gn = (goal - self.pos_offset).component_mul(&self.pos_scale);
        let vn = v * self.vel_scale;
        let out = &mut out[..OBS_LEN];
        for i in 0..3 {
            out[i] = pn[i] as f32;
            out[3 + i] = vn[i] as f32;
            out[6 + i] = pn[i] as f32;
            out[9 + i] = gn[i] as f32;
        }
    }
}

pub(crate) fn check_len(name: &'static str, got: usize, expected: usize) -> Result<(), EnvError> {
    if got == expected {
        Ok(())
    } else {
        Err(EnvError::Buffer {
            name,
            got,
            expected,
        })
    }
}

/// `s(t_k)` for `k = 1..=K`, `t_k = k·T/(K+1)`, of the rest-to-rest profile from 0 to 1 over
/// `[0, T]`: where along the straight joint-space segment each swept sample lies.
fn sweep_fractions(profile: JointProfile, duration: f64, samples: usize) -> Vec<f64> {
    let times = (1..=samples).map(|k| duration * k as f64 / (samples + 1) as f64);
    match profile {
        JointProfile::Quintic => match Quintic::rest_to_rest(0.0, 1.0, 0.0, duration) {
            Ok(p) => times.map(|t| p.position(t)).collect(),
            Err(_) => times.map(|t| t / duration).collect(),
        },
        JointProfile::Trapezoidal => match Lspb::new(0.0, 1.0, 0.0, duration) {
            Ok(p) => times.map(|t| p.position(t)).collect(),
            Err(_) => times.map(|t| t / duration).collect(),
        },
    }
}
