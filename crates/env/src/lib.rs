//! Kinematic reach environments E1 and E2 of the thesis (5.5.1; THESIS_CODE.md §1), native and
//! vectorised.
//!
//! An action `a ∈ [−1, 1]³` (clipped) moves the commanded end-effector position by
//! `a · step_size` (0.04 m), with the orientation held at the home's. A command outside the
//! task's Search box does not move the arm and truncates the episode. Otherwise informed IK
//! (Levenberg–Marquardt with waypoints, then self-collision, singularity and obstacle checks;
//! `armgym_collision::informed_ik`) solves it warm-started from the current joints, and the
//! joints move to its result — also when it failed, as the thesis's code does — which then
//! truncates the episode with the reason. The observation is computed from forward kinematics
//! of the new joints; the episode terminates when the end-effector is strictly within 0.01 m of
//! the target and is truncated after 100 steps. See [`EnvConfig`] for every setting and its
//! default.
//!
//! Observation layout ([`OBS_LEN`] = 12 f32, the Gymnasium `Dict` of goal-conditioned tasks
//! flattened in this order):
//!
//! | range | key | content |
//! |---|---|---|
//! | `0..3` | `observation` | end-effector position p (m) |
//! | `3..6` | `observation` | its linear velocity (m/s): zero by default, see below |
//! | `6..9` | `achieved_goal` | p |
//! | `9..12` | `desired_goal` | the target |
//!
//! The whole row is the flat view for agents without hindsight relabelling
//! ([`OBSERVATION`], [`ACHIEVED_GOAL`], [`DESIRED_GOAL`] name the ranges). With
//! `normalize_observations`, positions are mapped to [−1, 1] over the Search box and
//! velocities divided by `step_size / step_duration`.
//!
//! The velocity: the thesis reads `J_P(θ)·θ̇` from PyBullet's joint velocities after its
//! 0.1 s position-controlled motion along a quintic that ends at rest, a small residual of the
//! controller (the last 1 ms sample of the profile moves about 0.3 % of the step). A kinematic
//! model has no residual: with `velocity = "final"` (the default) these entries are zero, as
//! near as can be to what the thesis's agents saw. `velocity = "mean"` gives the mean of
//! `J_P·θ̇` over the step instead, exactly `Δp / T` for any profile (zero after a step that did
//! not move), which hands the agent its last displacement. `results/README.md` compares the
//! two on nine seeds of TD3 on UR3 E1.
//!
//! - [`Task`]: home, Search and Target boxes, obstacle, from the robot file's `[tasks.NAME]`.
//! - [`EnvConfig`]: the `[environment]` settings; [`Experiment`] reads an experiment file.
//! - [`EnvSpec`]: the resolved definition, shared by every copy; [`EnvSpec::compute_reward`] is
//!   the batch reward for hindsight relabelling.
//! - [`Env`]: one copy with an explicit reset; [`VecEnv`]: N copies stepped in parallel with
//!   autoreset into caller-owned buffers ([`StepOut`], [`StepBatch`]).
//! - [`EnvSnapshot`]: one copy's state as data ([`VecEnv::snapshot`], [`VecEnv::restore`]),
//!   for checkpoints that continue running episodes exactly.
//! - [`policy`]: the proportional controller and random actions.
//! - [`derive`]: tasks derived from the arm alone (home, boxes, E2 obstacle), verified by
//!   stepping this environment.
//! - [`stdio`]: one environment served over a line protocol to another process.
//! - [`write_atomic`]: the workspace's one atomic file write (checkpoints, outputs).

#![warn(missing_docs)]

pub mod config;
pub mod derive;
mod env;
mod error;
pub mod experiment;
mod files;
pub mod policy;
mod snapshot;
mod spec;
pub mod stdio;
pub mod task;
mod vec_env;

pub use config::{
    EndRule, EnvConfig, IkConfig, IkPreset, JointProfile, RewardKind, VelocityObservation,
};
pub use env::{env_rng, EndReason, Env, EnvRng, Step, StepInfo};
pub use error::EnvError;
pub use experiment::Experiment;
pub use files::write_atomic;
pub use snapshot::{EnvSnapshot, StreamState};
pub use spec::EnvSpec;
pub use task::{load_robot_with_tasks, InlineTask, Task};
pub use vec_env::{StepBatch, StepOut, VecEnv, CHUNK};

/// The rayon version [`VecEnv`] steps on, for building a pool of a chosen size
/// (`rayon::ThreadPoolBuilder`) and stepping inside `pool.install(..)`.
pub use rayon;

/// Values per observation row (see the crate docs for the layout).
pub const OBS_LEN: usize = 12;
/// Values per action.
pub const ACTION_LEN: usize = 3;
/// Values per goal (achieved or desired).
pub const GOAL_LEN: usize = 3;
/// The `observation` entry of a row: position and velocity.
pub const OBSERVATION: std::ops::Range<usize> = 0..6;
/// The `achieved_goal` entry of a row.
pub const ACHIEVED_GOAL: std::ops::Range<usize> = 6..9;
/// The `desired_goal` entry of a row.
pub const DESIRED_GOAL: std::ops::Range<usize> = 9..12;

/// The name of [`EnvConfig`] as a section of an experiment file (`[environment]`).
pub type EnvironmentConfig = EnvConfig;
