//! [`GoalVecEnv`] for armgym-env's vectorised reach environments E1/E2 ([`armgym_env::VecEnv`]).
//!
//! The environment computes in f64 and writes f32 observation rows `[p, v, p, goal]`
//! ([`armgym_env::OBS_LEN`]); this adapter splits them into the three goal-conditioned parts
//! and copies flags and rewards, all into preallocated buffers: a step allocates nothing.
//! `reset(Some(seed))` rebuilds the copies with random streams `(seed, i)`;
//! `reset(None)` draws new targets from each copy's own stream.

use std::sync::Arc;

use serde::Deserialize;

use armgym_env::{
    EnvSnapshot, StepBatch, StepInfo, ACHIEVED_GOAL, ACTION_LEN, DESIRED_GOAL, GOAL_LEN, OBS_LEN,
};

use crate::error::{Result, RlError};
use crate::goal_env::{GoalEnvSpec, GoalObs, GoalVecEnv, StepBuffers};

/// Length of the `observation` part (position and velocity).
const OBSERVATION_LEN: usize = 6;

/// N copies of a reach environment behind the agents' [`GoalVecEnv`] interface.
#[derive(Clone, Debug)]
pub struct ReachVecEnv {
    spec: Arc<armgym_env::EnvSpec>,
    inner: armgym_env::VecEnv,
    batch: StepBatch,
    obs_rows: Vec<f32>,
}

impl ReachVecEnv {
    /// `n` copies of `spec` with random streams `(seed, 0..n)`.
    pub fn new(spec: Arc<armgym_env::EnvSpec>, n: usize, seed: u64) -> Self {
        Self {
            inner: armgym_env::VecEnv::new(spec.clone(), n, seed),
            batch: StepBatch::new(n),
            obs_rows: vec![0.0; n * OBS_LEN],
            spec,
        }
    }

    /// The environment's definition.
    pub fn env_spec(&self) -> &Arc<armgym_env::EnvSpec> {
        &self.spec
    }

    /// The wrapped environments (joints, positions, goals in f64).
    pub fn inner(&self) -> &armgym_env::VecEnv {
        &self.inner
    }

    /// The per-copy information of the last step (distance to the target in metres, end
    /// reason, episode return and length).
    pub fn last_info(&self) -> &[StepInfo] {
        &self.batch.info
    }

    /// The raw observation rows of the last step before autoreset (`N × OBS_LEN`).
    pub fn last_next_obs(&self) -> &[f32] {
        &self.batch.next_obs
    }
}

/// Splits environment rows (`N × OBS_LEN`) into the three parts of `out`.
fn split_rows(rows: &[f32], out: &mut GoalObs) {
    for (i, row) in rows.chunks_exact(OBS_LEN).enumerate() {
        out.observation[i * OBSERVATION_LEN..(i + 1) * OBSERVATION_LEN]
            .copy_from_slice(&row[..OBSERVATION_LEN]);
        out.achieved_goal[i * GOAL_LEN..(i + 1) * GOAL_LEN].copy_from_slice(&row[ACHIEVED_GOAL]);
        out.desired_goal[i * GOAL_LEN..(i + 1) * GOAL_LEN].copy_from_slice(&row[DESIRED_GOAL]);
    }
}

impl GoalVecEnv for ReachVecEnv {
    fn spec(&self) -> GoalEnvSpec {
        GoalEnvSpec {
            num_envs: self.inner.len(),
            obs_dim: OBSERVATION_LEN,
            goal_dim: GOAL_LEN,
            act_dim: ACTION_LEN,
        }
    }

    fn reset(&mut self, seed: Option<u64>, obs: &mut GoalObs) {
        match seed {
            Some(seed) => {
                self.inner = armgym_env::VecEnv::new(self.spec.clone(), self.inner.len(), seed);
                self.inner
                    .observe(&mut self.obs_rows)
                    .expect("buffers sized for the environment");
            }
            None => self
                .inner
                .reset(&mut self.obs_rows)
                .expect("buffers sized for the environment"),
        }
        split_rows(&self.obs_rows, obs);
    }

    fn step(&mut self, actions: &[f32], out: &mut StepBuffers) {
        self.inner
            .step(actions, &mut self.batch)
            .expect("buffers sized for the environment");
        split_rows(&self.batch.obs, &mut out.obs);
        let n = self.inner.len();
        for i in 0..n {
            out.rewards[i] = self.batch.reward[i];
            out.terminated[i] = self.batch.terminated[i];
            out.truncated[i] = self.batch.truncated[i];
            out.is_success[i] = self.batch.info[i].is_success;
        }
        if (0..n).any(|i| out.done(i)) {
            split_rows(&self.batch.next_obs, &mut out.final_obs);
        }
    }

    fn compute_reward(&self, achieved: &[f32], desired: &[f32], out: &mut [f32]) {
        self.spec
            .compute_reward(achieved, desired, out)
            .expect("compute_reward: rows of 3 values, one reward each");
    }

    fn compute_terminated(&self, achieved: &[f32], desired: &[f32], out: &mut [bool]) -> bool {
        // The step's own rule (env.rs `EnvState::step`): terminated = terminate_on_success and
        // distance strictly below the success distance. With `collision` or `failure` =
        // "terminate" a failure terminates too, which the goals cannot tell: the stored flags
        // are kept.
        let cfg = self.spec.config();
        let terminate = armgym_env::EndRule::Terminate;
        if !cfg.terminate_on_success
            || self.spec.collision() == terminate
            || self.spec.failure() == terminate
        {
            return false;
        }
        for ((a, d), t) in achieved
            .chunks_exact(GOAL_LEN)
            .zip(desired.chunks_exact(GOAL_LEN))
            .zip(out.iter_mut())
        {
            *t = self.spec.is_success(a, d);
        }
        true
    }

    fn save_state(&self) -> Option<serde_json::Value> {
        serde_json::to_value(self.inner.snapshot()).ok()
    }

    fn restore_state(&mut self, state: &serde_json::Value, obs: &mut GoalObs) -> Result<()> {
        let bad = |message: String| RlError::Record {
            path: "<environment state>".into(),
            message,
        };
        let snapshots = Vec::<EnvSnapshot>::deserialize(state).map_err(|e| bad(e.to_string()))?;
        self.inner
            .restore(&snapshots)
            .map_err(|e| bad(e.to_string()))?;
        self.inner
            .observe(&mut self.obs_rows)
            .expect("buffers sized for the environment");
        split_rows(&self.obs_rows, obs);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    pub(crate) fn ur3_spec(task: &str) -> Arc<armgym_env::EnvSpec> {
        let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        Arc::new(
            armgym_env::EnvSpec::load(&robot, armgym_env::EnvConfig::for_task(task))
                .expect("UR3 loads"),
        )
    }

    #[test]
    fn adapter_matches_the_environment_rows() {
        let spec = ur3_spec("e1");
        let mut env = ReachVecEnv::new(spec.clone(), 3, 5);
        let s = env.spec();
        assert_eq!(s.flat_obs_dim(), OBS_LEN);
        let mut obs = GoalObs::for_spec(&s);
        env.reset(Some(5), &mut obs);
        let mut reference = armgym_env::VecEnv::new(spec, 3, 5);
        let mut rows = vec![0.0; 3 * OBS_LEN];
        reference.observe(&mut rows).unwrap();
        let mut flat = vec![0.0; 3 * OBS_LEN];
        obs.flatten_into(&mut flat);
        assert_eq!(flat, rows);

        let mut out = StepBuffers::new(&s);
        let mut batch = StepBatch::new(3);
        let actions = [0.5, -0.2, 0.1, 1.0, 1.0, 1.0, -1.0, 0.0, 0.3];
        for _ in 0..30 {
            env.step(&actions, &mut out);
            reference.step(&actions, &mut batch).unwrap();
            out.obs.flatten_into(&mut flat);
            assert_eq!(flat, batch.obs);
            for i in 0..3 {
                assert_eq!(out.rewards[i], batch.reward[i]);
                assert_eq!(out.terminated[i], batch.terminated[i]);
                assert_eq!(out.truncated[i], batch.truncated[i]);
                if out.done(i) {
                    let mut row = vec![0.0; OBS_LEN];
                    crate::goal_env::flatten_row(
                        out.final_obs.observation_row(i),
                        out.final_obs.achieved_row(i),
                        out.final_obs.desired_row(i),
                        &mut row,
                    );
                    assert_eq!(row, batch.next_obs_row(i));
                }
                // The batch reward recomputed from the goals equals the step reward.
                let next = out.next_obs_of(i);
                let mut r = [0.0f32];
                env.compute_reward(next.achieved_row(i), next.desired_row(i), &mut r);
                assert!((r[0] - out.rewards[i]).abs() < 1e-6);
            }
        }
    }
}
