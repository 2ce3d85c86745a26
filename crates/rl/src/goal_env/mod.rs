//! The interface the agents and the trainer need from an environment: a vectorised,
//! goal-conditioned environment in the shape of Gymnasium's `GoalEnv` run under a
//! Stable-Baselines3 `GoalVecEnv`.
//!
//! - N copies step together; every buffer is caller-owned and preallocated ([`GoalObs`],
//!   [`StepBuffers`]), so a step allocates nothing.
//! - Observations are the Gymnasium dict `{observation, achieved_goal, desired_goal}`, stored as
//!   three row-major `f32` arrays (row *i* is copy *i*). [`GoalObs::flatten_into`] gives the flat
//!   view non-HER agents use.
//! - Autoreset is SB3's: when copy *i* finishes (terminated or truncated), `step` resets it at
//!   once and returns the first observation of its next episode in [`StepBuffers::obs`]; the
//!   last observation of the finished episode goes to [`StepBuffers::final_obs`] (SB3's
//!   `infos[i]["terminal_observation"]`).
//! - [`GoalVecEnv::compute_reward`] is the vectorised `GoalEnv.compute_reward(achieved, desired)`
//!   that hindsight relabelling calls on whole batches.

pub(crate) mod reach;

use crate::error::{Result, RlError};

/// The sizes of a vectorised goal-conditioned environment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GoalEnvSpec {
    /// Number of copies N that step together.
    pub num_envs: usize,
    /// Length of the `observation` part of one copy's observation.
    pub obs_dim: usize,
    /// Length of `achieved_goal` and of `desired_goal` (3 for an end-effector position).
    pub goal_dim: usize,
    /// Length of one copy's action; every component lies in [−1, 1].
    pub act_dim: usize,
}

impl GoalEnvSpec {
    /// Length of the flat observation: `2 · goal_dim + obs_dim`.
    pub fn flat_obs_dim(&self) -> usize {
        flat_dim(self.obs_dim, self.goal_dim)
    }
}

/// Length of a flat observation built from parts of these sizes.
pub fn flat_dim(obs_dim: usize, goal_dim: usize) -> usize {
    obs_dim + 2 * goal_dim
}

/// Writes one flat observation row from its parts: `[observation, achieved_goal,
/// desired_goal]`, the flat row of `armgym-env` (for the arm: p, velocity, p, target).
///
/// `out` must hold exactly `observation.len() + achieved.len() + desired.len()` values.
pub fn flatten_row(observation: &[f32], achieved: &[f32], desired: &[f32], out: &mut [f32]) {
    let (o, g) = (observation.len(), achieved.len());
    out[..o].copy_from_slice(observation);
    out[o..o + g].copy_from_slice(achieved);
    out[o + g..o + 2 * g].copy_from_slice(desired);
}

/// Where the desired goal sits in a flat row (the part hindsight relabelling rewrites).
pub fn desired_goal_range(obs_dim: usize, goal_dim: usize) -> std::ops::Range<usize> {
    obs_dim + goal_dim..obs_dim + 2 * goal_dim
}

/// The observations of N copies, struct of arrays, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalObs {
    num_envs: usize,
    obs_dim: usize,
    goal_dim: usize,
    /// `N × obs_dim`: the `observation` part (for the arm: end-effector position and velocity).
    pub observation: Vec<f32>,
    /// `N × goal_dim`: the goal reached (end-effector position).
    pub achieved_goal: Vec<f32>,
    /// `N × goal_dim`: the goal asked for (target position).
    pub desired_goal: Vec<f32>,
}

impl GoalObs {
    /// Zeroed observations for `num_envs` copies of the given sizes.
    pub fn new(num_envs: usize, obs_dim: usize, goal_dim: usize) -> Self {
        Self {
            num_envs,
            obs_dim,
            goal_dim,
            observation: vec![0.0; num_envs * obs_dim],
            achieved_goal: vec![0.0; num_envs * goal_dim],
            desired_goal: vec![0.0; num_envs * goal_dim],
        }
    }

    /// Zeroed observations sized for `spec`.
    pub fn for_spec(spec: &GoalEnvSpec) -> Self {
        Self::new(spec.num_envs, spec.obs_dim, spec.goal_dim)
    }

    /// Number of copies (rows).
    pub fn num_envs(&self) -> usize {
        self.num_envs
    }

    /// Length of the `observation` part of one row.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Length of each goal of one row.
    pub fn goal_dim(&self) -> usize {
        self.goal_dim
    }

    /// Length of one flat row.
    pub fn flat_dim(&self) -> usize {
        flat_dim(self.obs_dim, self.goal_dim)
    }

    /// Row `i`'s `observation` part.
    pub fn observation_row(&self, i: usize) -> &[f32] {
        &self.observation[i * self.obs_dim..(i + 1) * self.obs_dim]
    }

    /// Row `i`'s achieved goal.
    pub fn achieved_row(&self, i: usize) -> &[f32] {
        &self.achieved_goal[i * self.goal_dim..(i + 1) * self.goal_dim]
    }

    /// Row `i`'s desired goal.
    pub fn desired_row(&self, i: usize) -> &[f32] {
        &self.desired_goal[i * self.goal_dim..(i + 1) * self.goal_dim]
    }

    /// Copies row `src_row` of `src` into row `dst_row` of `self` (same sizes).
    pub fn copy_row_from(&mut self, dst_row: usize, src: &GoalObs, src_row: usize) {
        let (o, g) = (self.obs_dim, self.goal_dim);
        self.observation[dst_row * o..(dst_row + 1) * o]
            .copy_from_slice(src.observation_row(src_row));
        self.achieved_goal[dst_row * g..(dst_row + 1) * g]
            .copy_from_slice(src.achieved_row(src_row));
        self.desired_goal[dst_row * g..(dst_row + 1) * g].copy_from_slice(src.desired_row(src_row));
    }

    /// Writes the flat view of every row into `out` (`N × flat_dim`, layout of
    /// [`flatten_row`]).
    ///
    /// # Panics
    /// If `out` does not hold exactly `N × flat_dim` values.
    pub fn flatten_into(&self, out: &mut [f32]) {
        let n = self.num_envs();
        let f = self.flat_dim();
        assert_eq!(
            out.len(),
            n * f,
            "flat observation buffer has the wrong length"
        );
        for (i, row) in out.chunks_exact_mut(f).enumerate() {
            flatten_row(
                self.observation_row(i),
                self.achieved_row(i),
                self.desired_row(i),
                row,
            );
        }
    }
}

/// What one vectorised step writes: caller-owned, preallocated by [`StepBuffers::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct StepBuffers {
    /// The observation after the step; for a copy that finished, the first observation of its
    /// next episode (autoreset).
    pub obs: GoalObs,
    /// For a copy that finished (`terminated[i] || truncated[i]`), the last observation of the
    /// finished episode; other rows are left as they were and mean nothing.
    pub final_obs: GoalObs,
    /// The reward of the step: `compute_reward(achieved_goal, desired_goal)` of the observation
    /// the step reached (row *i* of [`StepBuffers::next_obs_of`]`(i)`).
    pub rewards: Vec<f32>,
    /// The episode ended in a terminal state (for reaching: the target was reached); no
    /// bootstrapping past it.
    pub terminated: Vec<bool>,
    /// The episode was cut short (time limit, leaving the workspace, infeasible IK, collision);
    /// the value of the final observation is still bootstrapped.
    pub truncated: Vec<bool>,
    /// Gymnasium's `info["is_success"]` for the step's final observation.
    pub is_success: Vec<bool>,
}

impl StepBuffers {
    /// Zeroed buffers sized for `spec`.
    pub fn new(spec: &GoalEnvSpec) -> Self {
        let n = spec.num_envs;
        Self {
            obs: GoalObs::for_spec(spec),
            final_obs: GoalObs::for_spec(spec),
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            is_success: vec![false; n],
        }
    }

    /// Whether copy `i` finished its episode in this step.
    pub fn done(&self, i: usize) -> bool {
        self.terminated[i] || self.truncated[i]
    }

    /// The observation that follows the step within copy `i`'s episode: `final_obs` where the
    /// episode finished, `obs` otherwise. This is the `next_obs` a replay buffer stores.
    pub fn next_obs_of(&self, i: usize) -> &GoalObs {
        if self.done(i) {
            &self.final_obs
        } else {
            &self.obs
        }
    }
}

/// A vectorised goal-conditioned environment (Gymnasium `GoalEnv` × SB3 `GoalVecEnv`).
pub trait GoalVecEnv {
    /// The sizes (fixed for the life of the environment).
    fn spec(&self) -> GoalEnvSpec;

    /// Resets every copy and writes the first observations into `obs`. With `Some(seed)`,
    /// copy *i* is seeded with `seed + i` (SB3's `GoalVecEnv.seed` convention), so a run is
    /// reproducible from one number.
    fn reset(&mut self, seed: Option<u64>, obs: &mut GoalObs);

    /// Applies `actions` (`N × act_dim`, row *i* for copy *i*, each component in [−1, 1]),
    /// writes everything the step produced into `out`, and resets the copies that finished
    /// (see [`StepBuffers`]).
    fn step(&mut self, actions: &[f32], out: &mut StepBuffers);

    /// The reward for reaching `achieved` when `desired` was asked for, for a batch of rows
    /// (`B × goal_dim` each, one reward per row into `out`, `B` values). Must equal the reward
    /// `step` returns for the same goals: hindsight relabelling relies on it.
    fn compute_reward(&self, achieved: &[f32], desired: &[f32], out: &mut [f32]);

    /// Whether reaching `achieved` when `desired` was asked for ends the episode (`terminated`),
    /// for a batch of rows laid out as in [`VecEnv::compute_reward`], into `out`. Returns
    /// `false` (the default) when the environment has no goal-dependent termination: hindsight
    /// relabelling then keeps each transition's stored flag (SB3 2.2.1's only behaviour).
    fn compute_terminated(&self, _achieved: &[f32], _desired: &[f32], _out: &mut [bool]) -> bool {
        false
    }

    /// Every copy's complete state as data, for a checkpoint that continues the running
    /// episodes exactly; `None` (the default) when this environment cannot be saved, and a
    /// resumed run then starts new episodes from a reseeded batch.
    fn save_state(&self) -> Option<serde_json::Value> {
        None
    }

    /// Puts the copies back into a state [`GoalVecEnv::save_state`] returned and writes their
    /// current observations into `obs`. On error nothing changes.
    ///
    /// # Errors
    /// [`RlError::Record`] when `state` is not a state of this environment (other number of
    /// copies, other robot, malformed); the default refuses every state.
    fn restore_state(&mut self, state: &serde_json::Value, obs: &mut GoalObs) -> Result<()> {
        let _ = (state, obs);
        Err(RlError::Record {
            path: "<environment state>".into(),
            message: "this environment cannot restore a saved state".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_rows_are_observation_achieved_desired() {
        let mut obs = GoalObs::new(2, 2, 1);
        obs.observation.copy_from_slice(&[1.0, 2.0, 5.0, 6.0]);
        obs.achieved_goal.copy_from_slice(&[3.0, 7.0]);
        obs.desired_goal.copy_from_slice(&[4.0, 8.0]);
        let mut flat = vec![0.0; 2 * obs.flat_dim()];
        obs.flatten_into(&mut flat);
        assert_eq!(flat, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(desired_goal_range(2, 1), 3..4);
        assert_eq!(flat[desired_goal_range(2, 1)], [4.0]);
    }
}
