//! The collection step (SB3's `collect_rollouts`, one vectorised step of it): choose the
//! actions (uniform random before `learning_starts`, else the exploring policy), step the
//! environments, store the transitions with their final observations. Its buffers are
//! allocated once, so a step allocates nothing.

use crate::algorithms::core::Lap;
use crate::algorithms::OffPolicyAlgorithm;
use crate::buffers::replay::ReplayBuffer;
use crate::error::TrainError;
use crate::goal_env::{GoalEnvSpec, GoalObs, GoalVecEnv, StepBuffers};
use crate::train::summary::TimeBreakdown;

/// The collection loop's buffers.
pub(crate) struct Rollout {
    /// The observations the next actions are chosen for.
    pub obs: GoalObs,
    /// What the last step produced.
    pub out: StepBuffers,
    /// The flat view of `obs` the agent reads.
    flat: Vec<f32>,
    /// The last actions.
    pub actions: Vec<f32>,
}

impl Rollout {
    /// Buffers for environments of `spec`.
    pub fn new(spec: &GoalEnvSpec) -> Self {
        Self {
            obs: GoalObs::for_spec(spec),
            out: StepBuffers::new(spec),
            flat: vec![0.0; spec.num_envs * spec.flat_obs_dim()],
            actions: vec![0.0; spec.num_envs * spec.act_dim],
        }
    }

    /// One vectorised step: actions (`random`: warm-up actions), the environments' step, the
    /// transitions into `replay`; the time of each part added to `times`.
    pub fn step<E: GoalVecEnv + ?Sized>(
        &mut self,
        agent: &mut dyn OffPolicyAlgorithm,
        env: &mut E,
        replay: &mut ReplayBuffer,
        random: bool,
        times: &mut TimeBreakdown,
    ) -> Result<(), TrainError> {
        let mut clock = Lap::start();
        if random {
            agent.act_random(&mut self.actions);
        } else {
            self.obs.flatten_into(&mut self.flat);
            agent.act(&self.flat, false, &mut self.actions)?;
        }
        times.act_s += clock.lap();
        env.step(&self.actions, &mut self.out);
        times.env_s += clock.lap();
        replay.add(&self.obs, &self.actions, &self.out)?;
        times.replay_add_s += clock.lap();
        Ok(())
    }

    /// The step's next observations become the current ones.
    pub fn advance(&mut self) {
        self.obs.clone_from(&self.out.obs);
    }
}
