//! Environment configuration: the `[environment]` section of an experiment file, or a value
//! built in code. Every key is optional; the defaults are the thesis's code (THESIS_CODE.md §1).
//!
//! ```toml
//! [environment]
//! task = "e1"                   # a [tasks.NAME] of the robot file: "e1", "e2" or a user's
//! step_size = 0.04              # (m) per unit action and axis (the published runs; HEAD has 0.01)
//! max_steps = 100               # time limit (TimeLimit wrapper) → truncated
//! reward = "e1"                 # "e1" (Eq. 5.3) | "e2" (Eq. 5.4); default: "e2" if the task
//!                               # has an obstacle, else "e1"
//! obstacle_penalty = 0.01       # γ_O of Eq. 5.4
//! success_distance = 0.01       # (m); success when the distance is strictly below it
//! terminate_on_success = true   # false: success is reported but the episode goes on (Fetch)
//! profile = "quintic"           # per-step joint profile: "quintic" (training runs) | "trapezoidal" (HEAD)
//! step_duration = 0.1           # (s) of one step's joint motion
//! velocity = "final"            # velocity observation: "final" (J_P·θ̇ when the rest-to-rest
//!                               # motion ends: zero, the thesis's code) | "mean" (Δp / step_duration)
//! swept_samples = 0             # beyond the thesis: also check collisions at this many
//!                               # intermediate samples of each step's joint motion
//! normalize_observations = false  # positions and goals to [-1, 1] over the Search box
//! sphere_mode = "aabb"          # obstacle sphere checked as its AABB (thesis) | "ball" (exact)
//! obstacle_margin = 0.002       # (m) added on every side of the obstacle: PyBullet's getAABB
//!                               # of the thesis's convex sphere mesh (measured, pybullet 3.2.7)
//! collision = "truncate"        # a step into the obstacle or the robot itself: "truncate"
//!                               # (thesis: targets bootstrap through it) | "terminate" (a
//!                               # terminal failure, beyond the thesis); default: the task's
//!                               # rule (derived E2 tasks: "terminate"), else "truncate"
//! collision_penalty = 0.0       # subtracted from the reward of a colliding step; default:
//!                               # the task's, else 0
//! failure = "truncate"          # a step whose IK is refused (joint limit, singular, not
//!                               # converged, numerical) or that would leave the Search box:
//!                               # "truncate" (thesis) | "terminate"; default: the task's, else
//!                               # "truncate"
//! failure_penalty = 0.0         # subtracted from the reward of such a step; default: the
//!                               # task's, else 0
//! [environment.ik]
//! preset = "thesis"             # "thesis": 5 waypoints, E < 1e-30 | "fast": 1 waypoint, E < 1e-20
//! # any of these override the preset:
//! waypoints = 5
//! max_iterations = 100
//! tolerance = 1e-30
//! singular_threshold = 1e-10
//! damping_bias = 1e-4
//! ```

use crate::EnvError;
use armgym_collision::{InformedIkOptions, SphereMode};
use armgym_kinematics::IkOptions;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Reward function of the task.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RewardKind {
    /// E1, thesis Eq. 5.3: `R = −‖p − p_d‖`.
    E1,
    /// E2, thesis Eq. 5.4: `R = −(‖p − p_d‖ + γ_O / (1 + ‖p − p_O‖))`, p_O the obstacle centre.
    E2,
}

impl RewardKind {
    /// `"e1"` or `"e2"`.
    pub fn name(&self) -> &'static str {
        match self {
            RewardKind::E1 => "e1",
            RewardKind::E2 => "e2",
        }
    }
}

/// The per-step joint motion profile from the current to the solved configuration.
///
/// Both are rest-to-rest and move every joint along the same straight line in joint space;
/// they differ only in timing, which matters for the swept collision samples (taken at equal
/// times). The end configuration, and so the observation, is the same.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointProfile {
    /// Quintic polynomial, zero boundary velocity and acceleration: the training runs.
    #[default]
    Quintic,
    /// Trapezoidal (LSPB) with cruise speed 1.5·Δ/T: the thesis's code at HEAD.
    Trapezoidal,
}

/// Which end-effector velocity the observation carries (its entries `3..6`).
///
/// The thesis's code reads `J_P(θ)·θ̇` from PyBullet's joint velocities after the step's
/// position-controlled motion along a quintic that ends at rest (its last 1 ms sample moves
/// about 0.3 % of the step), so what its agents saw was close to zero; a kinematic model has
/// no controller residual and gives exactly zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VelocityObservation {
    /// `J_P·θ̇` at the end of the step: both profiles end at rest, so always zero (the
    /// thesis's code, read kinematically). The default.
    #[default]
    Final,
    /// The mean of `J_P·θ̇` over the step, exactly `Δp / step_duration` for any profile (zero
    /// after a step that did not move): the last displacement, which the thesis's agents did
    /// not see.
    Mean,
}

/// What a step that fails does to the episode: one that collides (with the obstacle or the
/// robot itself; [`EnvConfig::collision`]), or one whose IK step is refused or that would leave
/// the Search box ([`EnvConfig::failure`]). Reaching the time limit always truncates.
///
/// The thesis's code truncates: the episode stops and the agents' targets bootstrap through
/// the colliding state as if the episode went on from there, so with the reward of Eq. 5.4
/// (whose obstacle term `γ_O / (1 + ‖p − p_O‖)` varies by under 0.01 over a task) a path
/// through the obstacle is worth what the same path would be worth without it, and nothing
/// teaches an agent to go round. Its hand-made E2 spheres lie off the straight paths, so this
/// never showed there; on a task whose sphere blocks the straight path (the derived E2 tasks)
/// it does. `Terminate` with a [`EnvConfig::collision_penalty`] makes a collision a terminal
/// failure that costs more than a detour. The same holds for the other failures: the arm stays
/// where it was, and the target `r + γ Q'(s, μ'(s))` values driving into a joint limit or out of
/// the box at what staying costs, which is how a saturated actor can settle there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EndRule {
    /// The episode is truncated (the thesis): `truncated`, the reason in `info.truncation`.
    #[default]
    Truncate,
    /// The episode is terminated: `terminated`, not `truncated`, the reason still in
    /// `info.truncation` (so [`crate::StepInfo::end_reason`] names the failure).
    Terminate,
}

impl EndRule {
    /// `"truncate"` or `"terminate"`.
    pub fn name(&self) -> &'static str {
        match self {
            EndRule::Truncate => "truncate",
            EndRule::Terminate => "terminate",
        }
    }
}

/// What a `collision_penalty` or `failure_penalty` key must be, for messages: `got` is the
/// value found.
pub(crate) fn penalty_expected(got: f64) -> String {
    format!("a finite penalty >= 0 (subtracted from the reward), got {got}")
}

/// Named IK settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IkPreset {
    /// The thesis's: Levenberg–Marquardt, 5 waypoints, 100 iterations each, E < 1e-30,
    /// singular below σ_min = 1e-10.
    #[default]
    Thesis,
    /// Faster: one waypoint (straight to the commanded pose), E < 1e-20 (about 1e-10 m), 100
    /// iterations; the same singularity test. A 0.04 m step needs no intermediate waypoints
    /// from a warm start; the tolerance is still far below any distance the task measures.
    Fast,
}

impl IkPreset {
    /// `"thesis"` or `"fast"`.
    pub fn name(&self) -> &'static str {
        match self {
            IkPreset::Thesis => "thesis",
            IkPreset::Fast => "fast",
        }
    }

    /// The preset's solver options.
    pub fn options(&self) -> InformedIkOptions {
        let base = InformedIkOptions::default();
        match self {
            IkPreset::Thesis => base,
            IkPreset::Fast => InformedIkOptions {
                ik: IkOptions {
                    waypoints: 1,
                    tolerance: 1e-20,
                    ..IkOptions::thesis_env()
                },
                ..base
            },
        }
    }
}

/// IK settings of a step: a preset, with any field overriding it.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IkConfig {
    /// The starting point (default [`IkPreset::Thesis`]).
    pub preset: IkPreset,
    /// Waypoints including the start (thesis 5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<usize>,
    /// Most LM updates per waypoint (thesis 100).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<usize>,
    /// Converged when E = ½‖e‖² is below this (thesis 1e-30).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Singular when the smallest singular value of J is below this (thesis 1e-10; 0 switches
    /// the test off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub singular_threshold: Option<f64>,
    /// Sugihara's damping bias w̃ (thesis 1e-4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_bias: Option<f64>,
}

impl IkConfig {
    /// A preset with nothing overridden.
    pub fn preset(preset: IkPreset) -> IkConfig {
        IkConfig {
            preset,
            ..IkConfig::default()
        }
    }

    /// The same settings with every override written out (the preset's value where none was
    /// given): what a run records, so that it reads the same if a preset changes.
    pub fn explicit(&self) -> IkConfig {
        let o = self.options();
        IkConfig {
            preset: self.preset,
            waypoints: Some(o.ik.waypoints),
            max_iterations: Some(o.ik.max_iterations),
            tolerance: Some(o.ik.tolerance),
            singular_threshold: Some(o.singular_threshold),
            damping_bias: Some(o.ik.damping_bias),
        }
    }

    /// The resolved solver options (self-collision and obstacle checks on).
    pub fn options(&self) -> InformedIkOptions {
        let mut o = self.preset.options();
        if let Some(v) = self.waypoints {
            o.ik.waypoints = v;
        }
        if let Some(v) = self.max_iterations {
            o.ik.max_iterations = v;
        }
        if let Some(v) = self.tolerance {
            o.ik.tolerance = v;
        }
        if let Some(v) = self.singular_threshold {
            o.singular_threshold = v;
        }
        if let Some(v) = self.damping_bias {
            o.ik.damping_bias = v;
        }
        o
    }
}

/// The most swept samples per step [`EnvConfig::swept_samples`] accepts.
pub const MAX_SWEPT_SAMPLES: usize = 1000;

/// Configuration of a reach environment; see the module docs for the TOML form. `Default` is
/// the thesis's code with task `e1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// Task name: a `[tasks.NAME]` of the robot file (default `"e1"`).
    pub task: String,
    /// Metres of commanded end-effector displacement per unit action, per axis (0.04).
    pub step_size: f64,
    /// Steps after which an episode is truncated (100).
    pub max_steps: u32,
    /// Reward; `None`: E2 when the task has an obstacle, else E1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reward: Option<RewardKind>,
    /// γ_O of the E2 reward (0.01).
    pub obstacle_penalty: f64,
    /// Success when the end-effector is strictly closer than this to the target (m) (0.01).
    pub success_distance: f64,
    /// End the episode (terminated) on success (true). False: `is_success` is still reported
    /// but the episode runs on to the time limit or a failure.
    pub terminate_on_success: bool,
    /// IK settings (thesis preset).
    pub ik: IkConfig,
    /// Per-step joint profile (quintic).
    pub profile: JointProfile,
    /// Duration of one step's joint motion (s) (0.1); the `mean` velocity observation is
    /// taken over it.
    pub step_duration: f64,
    /// The velocity observation (`final`: zero, as the thesis's agents saw it).
    pub velocity: VelocityObservation,
    /// Intermediate samples of each step's joint motion checked for collisions besides its
    /// end (0: off, the thesis). Samples lie at equal times strictly inside the step.
    pub swept_samples: usize,
    /// Map positions and goals to [−1, 1] over the Search box and velocities by
    /// `step_size / step_duration` (false: raw metres and m/s, as the thesis).
    pub normalize_observations: bool,
    /// How the obstacle sphere is checked (its AABB, as the thesis).
    pub sphere_mode: SphereMode,
    /// Clearance added on every side of the obstacle (m) (0.002): the thesis checks the
    /// AABB PyBullet's `getAABB` gives for its sphere, a convex mesh, and that box is the
    /// mesh's bounds plus 2 mm per side at every scale (measured with pybullet 3.2.7:
    /// `results/pybullet-check/`). 0: the bare sphere or its bare AABB.
    pub obstacle_margin: f64,
    /// What a colliding step does to the episode; `None`: the task's rule
    /// ([`crate::Task::collision`]), else truncation, as the thesis. Resolved in
    /// [`crate::EnvSpec::collision`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision: Option<EndRule>,
    /// Subtracted from the reward of a step that collides with the obstacle or the robot
    /// itself; `None`: the task's ([`crate::Task::collision_penalty`]), else 0, as the thesis.
    /// Hindsight relabelling recomputes rewards from the goals alone
    /// ([`crate::EnvSpec::compute_reward`]), so a relabelled colliding step carries no
    /// penalty (its `terminated` flag is kept as stored).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision_penalty: Option<f64>,
    /// What a step whose IK is refused (joint limit, singular, not converged, numerical) or
    /// that would leave the Search box does to the episode; `None`: the task's rule
    /// ([`crate::Task::failure`]), else truncation, as the thesis. Resolved in
    /// [`crate::EnvSpec::failure`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<EndRule>,
    /// Subtracted from the reward of such a step; `None`: the task's, else 0, as the thesis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure_penalty: Option<f64>,
}

impl Default for EnvConfig {
    fn default() -> Self {
        EnvConfig {
            task: "e1".into(),
            step_size: 0.04,
            max_steps: 100,
            reward: None,
            obstacle_penalty: 0.01,
            success_distance: 0.01,
            terminate_on_success: true,
            ik: IkConfig::default(),
            profile: JointProfile::Quintic,
            step_duration: 0.1,
            velocity: VelocityObservation::Final,
            swept_samples: 0,
            normalize_observations: false,
            sphere_mode: SphereMode::Aabb,
            obstacle_margin: 0.002,
            collision: None,
            collision_penalty: None,
            failure: None,
            failure_penalty: None,
        }
    }
}

impl EnvConfig {
    /// The same configuration with the IK settings written out ([`IkConfig::explicit`]):
    /// serialised, every key of the `[environment]` section is present but `reward`,
    /// `collision`, `collision_penalty`, `failure` and `failure_penalty` when they follow the
    /// task.
    pub fn explicit(&self) -> EnvConfig {
        EnvConfig {
            ik: self.ik.explicit(),
            ..self.clone()
        }
    }

    /// The defaults with another task.
    pub fn for_task(task: &str) -> EnvConfig {
        EnvConfig {
            task: task.into(),
            ..EnvConfig::default()
        }
    }

    /// Parses a configuration from TOML text holding its keys at the top level (the body of
    /// an `[environment]` section). `file` only names it in messages.
    ///
    /// # Errors
    /// [`EnvError::Parse`] for unknown or mistyped keys (with line); as [`EnvConfig::validate`].
    pub fn parse(text: &str, file: &Path) -> Result<EnvConfig, EnvError> {
        let c: EnvConfig = toml::from_str(text).map_err(|e| EnvError::Parse {
            file: file.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        c.validate(file, "")?;
        Ok(c)
    }

    /// Checks every value's range; `section` prefixes the keys in messages (e.g.
    /// `"environment"`; empty for none).
    ///
    /// # Errors
    /// [`EnvError::Invalid`] naming the first bad key and what was expected.
    pub fn validate(&self, file: &Path, section: &str) -> Result<(), EnvError> {
        let key = |k: &str| {
            if section.is_empty() {
                k.to_string()
            } else {
                format!("{section}.{k}")
            }
        };
        let bad = |k: &str, expected: String| {
            Err(EnvError::Invalid {
                file: file.to_path_buf(),
                key: key(k),
                expected,
            })
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if self.task.trim().is_empty() {
            return bad(
                "task",
                "a task name (a [tasks.NAME] of the robot file)".into(),
            );
        }
        if !positive(self.step_size) {
            return bad(
                "step_size",
                format!("a finite step > 0 [m], got {}", self.step_size),
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", "at least 1".into());
        }
        if !non_negative(self.obstacle_penalty) {
            return bad(
                "obstacle_penalty",
                format!("a finite weight >= 0, got {}", self.obstacle_penalty),
            );
        }
        if !non_negative(self.success_distance) {
            return bad(
                "success_distance",
                format!("a finite distance >= 0 [m], got {}", self.success_distance),
            );
        }
        if !non_negative(self.obstacle_margin) {
            return bad(
                "obstacle_margin",
                format!("a finite margin >= 0 [m], got {}", self.obstacle_margin),
            );
        }
        if let Some(p) = self.collision_penalty.filter(|&p| !non_negative(p)) {
            return bad("collision_penalty", penalty_expected(p));
        }
        if let Some(p) = self.failure_penalty.filter(|&p| !non_negative(p)) {
            return bad("failure_penalty", penalty_expected(p));
        }
        if !positive(self.step_duration) {
            return bad(
                "step_duration",
                format!("a finite duration > 0 [s], got {}", self.step_duration),
            );
        }
        if self.swept_samples > MAX_SWEPT_SAMPLES {
            return bad(
                "swept_samples",
                format!(
                    "at most {MAX_SWEPT_SAMPLES} samples per step, got {}",
                    self.swept_samples
                ),
            );
        }
        let o = self.ik.options();
        if o.ik.waypoints == 0 {
            return bad("ik.waypoints", "at least 1".into());
        }
        if o.ik.max_iterations == 0 {
            return bad("ik.max_iterations", "at least 1".into());
        }
        if !non_negative(o.ik.tolerance) {
            return bad(
                "ik.tolerance",
                format!("a finite number >= 0, got {}", o.ik.tolerance),
            );
        }
        if !non_negative(o.singular_threshold) {
            return bad(
                "ik.singular_threshold",
                format!("a finite number >= 0, got {}", o.singular_threshold),
            );
        }
        if !non_negative(o.ik.damping_bias) {
            return bad(
                "ik.damping_bias",
                format!("a finite number >= 0, got {}", o.ik.damping_bias),
            );
        }
        Ok(())
    }
}
