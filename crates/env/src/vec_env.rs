//! N environments stepped together in parallel, with autoreset.

use crate::env::{env_rng, EnvState, StepInfo};
use crate::snapshot::EnvSnapshot;
use crate::spec::{check_len, EnvSpec};
use crate::{EnvError, ACTION_LEN, OBS_LEN};
use rayon::prelude::*;
use std::sync::Arc;

/// Environments per parallel work item. Fixed, and each environment owns its random stream,
/// so results are the same for any number of threads.
pub const CHUNK: usize = 8;

/// Caller-owned output buffers of [`VecEnv::step_into`], one row per environment
/// (observations row-major, [`OBS_LEN`] values per row).
#[derive(Debug)]
pub struct StepOut<'a> {
    /// The observation to act on next: after autoreset, the first observation of the new
    /// episode where one ended.
    pub obs: &'a mut [f32],
    /// The observation the step actually led to, before any autoreset: for an episode that
    /// ended, its true final observation (equal to `obs` elsewhere). The `next_obs` of the
    /// transition for a replay buffer.
    pub next_obs: &'a mut [f32],
    /// Rewards.
    pub reward: &'a mut [f32],
    /// The episode ended by success.
    pub terminated: &'a mut [bool],
    /// The episode was cut short (failure or time limit); see `info[i].truncation`. Kept apart
    /// from `terminated`: a time limit is not a terminal state.
    pub truncated: &'a mut [bool],
    /// Per-step information (success flag, reason, episode length and return).
    pub info: &'a mut [StepInfo],
}

/// Owned output buffers for a batch of `n` environments; allocate once, step many times.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepBatch {
    /// See [`StepOut::obs`].
    pub obs: Vec<f32>,
    /// See [`StepOut::next_obs`].
    pub next_obs: Vec<f32>,
    /// See [`StepOut::reward`].
    pub reward: Vec<f32>,
    /// See [`StepOut::terminated`].
    pub terminated: Vec<bool>,
    /// See [`StepOut::truncated`].
    pub truncated: Vec<bool>,
    /// See [`StepOut::info`].
    pub info: Vec<StepInfo>,
}

impl StepBatch {
    /// Buffers for `n` environments.
    pub fn new(n: usize) -> StepBatch {
        StepBatch {
            obs: vec![0.0; n * OBS_LEN],
            next_obs: vec![0.0; n * OBS_LEN],
            reward: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            info: vec![StepInfo::default(); n],
        }
    }

    /// The buffers as a [`StepOut`].
    pub fn as_out(&mut self) -> StepOut<'_> {
        StepOut {
            obs: &mut self.obs,
            next_obs: &mut self.next_obs,
            reward: &mut self.reward,
            terminated: &mut self.terminated,
            truncated: &mut self.truncated,
            info: &mut self.info,
        }
    }

    /// Observation row `i` (after autoreset).
    pub fn obs_row(&self, i: usize) -> &[f32] {
        &self.obs[i * OBS_LEN..(i + 1) * OBS_LEN]
    }

    /// Next-observation row `i` (before autoreset).
    pub fn next_obs_row(&self, i: usize) -> &[f32] {
        &self.next_obs[i * OBS_LEN..(i + 1) * OBS_LEN]
    }
}

/// A batch of N copies of one environment.
///
/// The batch is one struct of flat arrays: the per-environment state (joints, end-effector
/// position and velocity, target, step count, return, random stream, collision scratch) in one
/// contiguous array indexed by environment, and all inputs and outputs as flat row-major
/// arrays (actions N×3, observations N×[`OBS_LEN`], rewards, flags, infos) that the caller
/// owns. Stepping splits the environments into fixed chunks of [`CHUNK`] and runs the chunks
/// on rayon's current pool (install a pool to choose the thread count). Each environment has
/// its own random stream keyed by (seed, index), so results do not depend on the number of
/// threads. A step allocates nothing.
///
/// Autoreset: an environment whose episode ended (terminated or truncated) is reset in the
/// same call; `next_obs` keeps the true final observation, `obs` holds the new episode's first.
#[derive(Clone, Debug)]
pub struct VecEnv {
    spec: Arc<EnvSpec>,
    states: Vec<EnvState>,
}

impl VecEnv {
    /// `n` environments with random streams `(seed, 0..n)`, each reset.
    pub fn new(spec: Arc<EnvSpec>, n: usize, seed: u64) -> VecEnv {
        let states = (0..n)
            .map(|i| {
                let mut s = EnvState::new(&spec, env_rng(seed, i as u64));
                s.reset(&spec);
                s
            })
            .collect();
        VecEnv { spec, states }
    }

    /// The definition.
    pub fn spec(&self) -> &Arc<EnvSpec> {
        &self.spec
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether the batch is empty.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Resets every environment (new targets from each one's stream) and writes the first
    /// observations into `obs` (N×[`OBS_LEN`]).
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when `obs` has the wrong length.
    pub fn reset(&mut self, obs: &mut [f32]) -> Result<(), EnvError> {
        check_len("obs", obs.len(), self.len() * OBS_LEN)?;
        let spec = &*self.spec;
        for (s, o) in self.states.iter_mut().zip(obs.chunks_exact_mut(OBS_LEN)) {
            s.reset(spec);
            s.observe(spec, o);
        }
        Ok(())
    }

    /// Writes the current observations into `obs` (N×[`OBS_LEN`]).
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when `obs` has the wrong length.
    pub fn observe(&self, obs: &mut [f32]) -> Result<(), EnvError> {
        check_len("obs", obs.len(), self.len() * OBS_LEN)?;
        for (s, o) in self.states.iter().zip(obs.chunks_exact_mut(OBS_LEN)) {
            s.observe(&self.spec, o);
        }
        Ok(())
    }

    /// Steps every environment with its action (row `i` of `actions`, N×3, clipped to
    /// [−1, 1]), autoresetting those whose episode ended, into `batch`.
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when a buffer has the wrong length.
    pub fn step(&mut self, actions: &[f32], batch: &mut StepBatch) -> Result<(), EnvError> {
        self.step_into(actions, batch.as_out())
    }

    /// [`VecEnv::step`] into caller-owned slices.
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when a buffer has the wrong length.
    pub fn step_into(&mut self, actions: &[f32], out: StepOut<'_>) -> Result<(), EnvError> {
        let n = self.len();
        check_len("actions", actions.len(), n * ACTION_LEN)?;
        check_len("obs", out.obs.len(), n * OBS_LEN)?;
        check_len("next_obs", out.next_obs.len(), n * OBS_LEN)?;
        check_len("reward", out.reward.len(), n)?;
        check_len("terminated", out.terminated.len(), n)?;
        check_len("truncated", out.truncated.len(), n)?;
        check_len("info", out.info.len(), n)?;
        let spec = &*self.spec;
        (
            self.states.par_chunks_mut(CHUNK),
            actions.par_chunks(CHUNK * ACTION_LEN),
            out.obs.par_chunks_mut(CHUNK * OBS_LEN),
            out.next_obs.par_chunks_mut(CHUNK * OBS_LEN),
            out.reward.par_chunks_mut(CHUNK),
            out.terminated.par_chunks_mut(CHUNK),
            out.truncated.par_chunks_mut(CHUNK),
            out.info.par_chunks_mut(CHUNK),
        )
            .into_par_iter()
            .for_each(|(states, acts, obs, next, rew, term, trunc, info)| {
                for (k, s) in states.iter_mut().enumerate() {
                    let o = s.step(spec, &acts[k * ACTION_LEN..(k + 1) * ACTION_LEN]);
                    let row = k * OBS_LEN..(k + 1) * OBS_LEN;
                    s.observe(spec, &mut next[row.clone()]);
                    if o.terminated || o.truncated {
                        s.reset(spec);
                        s.observe(spec, &mut obs[row]);
                    } else {
                        obs[row.clone()].copy_from_slice(&next[row]);
                    }
                    rew[k] = o.reward as f32;
                    term[k] = o.terminated;
                    trunc[k] = o.truncated;
                    info[k] = o.info;
                }
            });
        Ok(())
    }

    /// Every environment's state as data, for a checkpoint (see [`EnvSnapshot`]).
    pub fn snapshot(&self) -> Vec<EnvSnapshot> {
        self.states.iter().map(EnvSnapshot::of).collect()
    }

    /// Puts every environment back into the state `snapshots` describe (one per environment,
    /// in order), so that stepping continues exactly as from the saved batch. Nothing changes
    /// when an error is returned.
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when the number of snapshots or a snapshot's joint count is wrong;
    /// [`EnvError::Invalid`] when a saved value is not finite.
    pub fn restore(&mut self, snapshots: &[EnvSnapshot]) -> Result<(), EnvError> {
        check_len("snapshots", snapshots.len(), self.len())?;
        let mut states = self.states.clone();
        for (s, snap) in states.iter_mut().zip(snapshots) {
            snap.write_into(&self.spec, s)?;
        }
        self.states = states;
        Ok(())
    }

    /// Joint configuration of environment `i`.
    pub fn joints(&self, i: usize) -> &[f64] {
        &self.states[i].q
    }

    /// Target of environment `i` (m).
    pub fn goal(&self, i: usize) -> [f64; 3] {
        self.states[i].goal.into()
    }

    /// End-effector position of environment `i` (m).
    pub fn position(&self, i: usize) -> [f64; 3] {
        self.states[i].p.into()
    }
}
