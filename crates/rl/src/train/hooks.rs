//! Lifecycle hooks (SB3's callbacks, observe-only): a caller passes a [`TrainHooks`] to
//! [`crate::Trainer::train_with_hooks`] and sees every step, the end of every collection
//! round, every evaluation and every checkpoint — a sweep runner's progress, a viewer's
//! frames — without editing the loop. Hooks cannot change the run: they get shared views only,
//! and a run with hooks gives the same numbers as one without.

use std::path::Path;

use crate::goal_env::{GoalObs, StepBuffers};
use crate::train::evaluation::{EpisodeRow, Scores};

/// One vectorised environment step as the loop saw it.
#[derive(Clone, Copy, Debug)]
pub struct StepEvent<'a> {
    /// Environment time steps done, this step's copies included.
    pub num_timesteps: u64,
    /// The observations the actions were chosen for.
    pub obs: &'a GoalObs,
    /// The actions applied (`N × act_dim`).
    pub actions: &'a [f32],
    /// What the step produced (rewards, flags, next and final observations).
    pub out: &'a StepBuffers,
}

/// The end of one collection round, before its updates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RolloutEvent {
    /// Environment time steps done.
    pub num_timesteps: u64,
    /// Vectorised steps in this round.
    pub steps: u64,
    /// Episodes finished in this round.
    pub episodes: u64,
    /// Whether updates follow (false during the warm-up before `learning_starts`).
    pub trains: bool,
}

/// One finished evaluation.
#[derive(Clone, Copy, Debug)]
pub struct EvalEvent<'a> {
    /// Environment time step of the evaluation.
    pub num_timesteps: u64,
    /// One row per evaluated episode.
    pub rows: &'a [EpisodeRow],
    /// Their figures.
    pub scores: &'a Scores,
}

/// Observers of a training run; every method does nothing by default.
pub trait TrainHooks {
    /// After every vectorised environment step.
    fn on_step(&mut self, event: &StepEvent<'_>) {
        let _ = event;
    }

    /// After every collection round (`train_freq` steps or episodes), before its updates.
    fn on_rollout_end(&mut self, event: &RolloutEvent) {
        let _ = event;
    }

    /// After every periodic evaluation.
    fn on_eval(&mut self, event: &EvalEvent<'_>) {
        let _ = event;
    }

    /// After every checkpoint folder is complete (the final one included), at time step
    /// `num_timesteps`.
    fn on_checkpoint(&mut self, checkpoint: &Path, num_timesteps: u64) {
        let _ = (checkpoint, num_timesteps);
    }
}

/// Hooks that observe nothing: [`crate::Trainer::train`].
#[derive(Clone, Copy, Debug, Default)]
pub struct NoHooks;

impl TrainHooks for NoHooks {}
