//! Hindsight experience replay (Andrychowicz et al. 2017), relabelling at sample time as SB3's
//! `HerReplayBuffer` (v2.2.1) does.
//!
//! Of a batch of B transitions, `⌊B · k/(k+1)⌋` get a new desired goal (k =
//! `n_sampled_goal`), the rest are used as stored. Transitions are drawn uniformly among those
//! of finished episodes. A new goal is the achieved goal after step *j* of the same episode of
//! the same environment, *j* chosen by the strategy ([`GoalSelection`]); the reward is then
//! recomputed with the environment's batch `compute_reward(next achieved goal, new goal)`.
//! `terminated` is kept as stored (as SB3 does), unless [`HerConfig::relabel_terminated`] asks
//! for the environment's own rule on the new goal ([`HerSampler::relabel_terminated`]).

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::buffers::replay::{Batch, ReplayBuffer};
use crate::error::{Result, RlError};
use crate::goal_env::{desired_goal_range, flat_dim};

/// Which step of the episode provides the new goal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GoalSelection {
    /// A step at or after the transition's own, uniformly (the published runs' choice).
    #[default]
    Future,
    /// The episode's last step.
    Final,
    /// Any step of the episode, uniformly.
    Episode,
}

/// HER settings (SB3 `replay_buffer_kwargs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HerConfig {
    /// Virtual goals per real one, k: a fraction k/(k+1) of each batch is relabelled.
    /// Default 4 (SB3 default and the published runs).
    pub n_sampled_goal: usize,
    /// Where new goals come from. Default `future` (SB3 default and the published runs).
    pub goal_selection_strategy: GoalSelection,
    /// Recompute `terminated` of relabelled transitions from their new goal with the
    /// environment's own rule ([`crate::vec_env::VecEnv::compute_terminated`]: for the reach
    /// tasks, success ends the episode), instead of keeping the stored flag. Default `false`:
    /// SB3 2.2.1's `HerReplayBuffer` keeps the stored flag, so a relabelled transition that
    /// reaches its new goal still bootstraps from the state after it, although the episode
    /// would have ended there.
    pub relabel_terminated: bool,
}

impl Default for HerConfig {
    fn default() -> Self {
        Self {
            n_sampled_goal: 4,
            goal_selection_strategy: GoalSelection::Future,
            relabel_terminated: false,
        }
    }
}

impl HerConfig {
    /// The fraction of a batch that is relabelled, `k/(k+1)`.
    pub fn relabel_fraction(&self) -> f64 {
        let k = self.n_sampled_goal as f64;
        k / (k + 1.0)
    }
}

/// How many draws from a mostly valid buffer to try before listing the valid rows.
const REJECTION_TRIES: usize = 64;

/// Samples relabelled batches from a [`ReplayBuffer`]; holds the scratch space so that a
/// sample allocates nothing once warm.
#[derive(Clone, Debug, Default)]
pub struct HerSampler {
    config: HerConfig,
    achieved: Vec<f32>,
    goals: Vec<f32>,
    rewards: Vec<f32>,
    valid_rows: Vec<usize>,
    relabelled: Vec<usize>,
    terminal: Vec<bool>,
}

impl HerSampler {
    /// A sampler with the given settings.
    pub fn new(config: HerConfig) -> Self {
        Self {
            config,
            ..Default::default()
        }
    }

    /// The settings.
    pub fn config(&self) -> &HerConfig {
        &self.config
    }

    /// Fills `out` with `batch_size` transitions of finished episodes, the first
    /// `batch_size − ⌊batch_size·k/(k+1)⌋` as stored and the rest relabelled;
    /// `compute_reward(achieved, desired, rewards)` is the environment's batch reward
    /// ([`crate::goal_env::GoalVecEnv::compute_reward`]).
    pub fn sample<R, F>(
        &mut self,
        buffer: &ReplayBuffer,
        batch_size: usize,
        rng: &mut R,
        compute_reward: F,
        out: &mut Batch,
    ) -> Result<()>
    where
        R: Rng + ?Sized,
        F: Fn(&[f32], &[f32], &mut [f32]),
    {
        let spec = buffer.spec();
        let (o, g) = (spec.obs_dim, spec.goal_dim);
        let f = flat_dim(o, g);
        buffer.prepare(batch_size, out)?;
        self.valid_rows.clear();

        let n_virtual = (batch_size as f64 * self.config.relabel_fraction()) as usize;
        let n_real = batch_size - n_virtual;

        for b in 0..batch_size {
            let row = self.draw_finished_row(buffer, rng)?;
            buffer.write_row(row, b, out);
        }

        self.achieved.resize(n_virtual * g, 0.0);
        self.goals.resize(n_virtual * g, 0.0);
        self.rewards.resize(n_virtual, 0.0);
        for v in 0..n_virtual {
            let b = n_real + v;
            let row = out.indices[b];
            let start = buffer.episode_start(row);
            let len = buffer.episode_length(row);
            let j = match self.config.goal_selection_strategy {
                GoalSelection::Future => rng.random_range(buffer.step_in_episode(row)..len),
                GoalSelection::Final => len - 1,
                GoalSelection::Episode => rng.random_range(0..len),
            };
            let source = buffer.row_in_episode(buffer.env_of(row), start, j);
            let goal = buffer.next_achieved_goal(source);
            // The new desired goal, before and after the step alike.
            let d = desired_goal_range(o, g);
            out.obs[b * f + d.start..b * f + d.end].copy_from_slice(goal);
            out.next_obs[b * f + d.start..b * f + d.end].copy_from_slice(goal);
            out.goal_source[b] = Some(source);
            self.goals[v * g..(v + 1) * g].copy_from_slice(goal);
            self.achieved[v * g..(v + 1) * g].copy_from_slice(buffer.next_achieved_goal(row));
        }
        if n_virtual > 0 {
            compute_reward(&self.achieved, &self.goals, &mut self.rewards);
            out.rewards[n_real..].copy_from_slice(&self.rewards);
        }
        Ok(())
    }

    /// Recomputes `terminated` of the relabelled transitions of `out` (as [`HerSampler::sample`]
    /// left them: those with a `goal_source`) from their new goals:
    /// `compute_terminated(next achieved goal, new desired goal, flags)`, the environment's
    /// [`crate::vec_env::VecEnv::compute_terminated`]. Transitions used as stored keep their
    /// flag, and so does every one when `compute_terminated` returns `false` (no
    /// goal-dependent termination). Returns how many relabelled transitions are now terminal.
    pub fn relabel_terminated<G>(
        &mut self,
        buffer: &ReplayBuffer,
        out: &mut Batch,
        compute_terminated: G,
    ) -> usize
    where
        G: Fn(&[f32], &[f32], &mut [bool]) -> bool,
    {
        let g = buffer.spec().goal_dim;
        self.achieved.clear();
        self.goals.clear();
        self.relabelled.clear();
        for b in 0..out.len {
            if let Some(source) = out.goal_source[b] {
                self.relabelled.push(b);
                self.achieved
                    .extend_from_slice(buffer.next_achieved_goal(out.indices[b]));
                self.goals
                    .extend_from_slice(buffer.next_achieved_goal(source));
            }
        }
        let n = self.relabelled.len();
        self.terminal.clear();
        self.terminal.resize(n, false);
        debug_assert_eq!(self.goals.len(), n * g);
        if !compute_terminated(&self.achieved, &self.goals, &mut self.terminal) {
            return 0;
        }
        for (&b, &t) in self.relabelled.iter().zip(&self.terminal) {
            out.terminated[b] = if t { 1.0 } else { 0.0 };
        }
        self.terminal.iter().filter(|&&t| t).count()
    }

    /// A row drawn uniformly among the rows of finished episodes.
    fn draw_finished_row<R: Rng + ?Sized>(
        &mut self,
        buffer: &ReplayBuffer,
        rng: &mut R,
    ) -> Result<usize> {
        let rows = buffer.len();
        if rows == 0 {
            return Err(RlError::EmptyBuffer("nothing stored yet"));
        }
        if self.valid_rows.is_empty() {
            for _ in 0..REJECTION_TRIES {
                let row = rng.random_range(0..rows);
                if buffer.episode_length(row) > 0 {
                    return Ok(row);
                }
            }
            self.valid_rows
                .extend((0..rows).filter(|&row| buffer.episode_length(row) > 0));
            if self.valid_rows.is_empty() {
                return Err(RlError::EmptyBuffer("no episode has finished yet"));
            }
        }
        Ok(self.valid_rows[rng.random_range(0..self.valid_rows.len())])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::goal_env::{GoalEnvSpec, GoalObs, StepBuffers};
    use crate::rng::rng_from_seed;

    const LENGTHS: [usize; 3] = [2, 3, 5];

    /// Three environments whose episodes last 2, 3 and 5 steps; the achieved goal of step t of
    /// episode k of environment e is `[e, k, t]`, so every goal says where it came from.
    fn filled_buffer(capacity: usize, steps: usize) -> ReplayBuffer {
        let spec = GoalEnvSpec {
            num_envs: 3,
            obs_dim: 1,
            goal_dim: 3,
            act_dim: 1,
        };
        let mut buffer = ReplayBuffer::new(spec, capacity).expect("valid");
        let mut obs = GoalObs::for_spec(&spec);
        let mut step = StepBuffers::new(&spec);
        let (mut t, mut k) = ([0usize; 3], [0usize; 3]);
        for _ in 0..steps {
            for e in 0..3 {
                let g = [e as f32, k[e] as f32, t[e] as f32];
                obs.observation[e] = t[e] as f32;
                obs.achieved_goal[3 * e..3 * e + 3].copy_from_slice(&g);
                obs.desired_goal[3 * e..3 * e + 3].copy_from_slice(&[9.0, 9.0, 9.0]);
                let next = [e as f32, k[e] as f32, (t[e] + 1) as f32];
                let done = t[e] + 1 == LENGTHS[e];
                let target = if done {
                    &mut step.final_obs
                } else {
                    &mut step.obs
                };
                target.observation[e] = (t[e] + 1) as f32;
                target.achieved_goal[3 * e..3 * e + 3].copy_from_slice(&next);
                target.desired_goal[3 * e..3 * e + 3].copy_from_slice(&[9.0, 9.0, 9.0]);
                step.rewards[e] = 123.0;
                step.terminated[e] = done && e == 0;
                step.truncated[e] = done && e != 0;
                if done {
                    // Autoreset: the reset observation of the next episode.
                    step.obs.observation[e] = 0.0;
                    step.obs.achieved_goal[3 * e..3 * e + 3].copy_from_slice(&[
                        e as f32,
                        (k[e] + 1) as f32,
                        0.0,
                    ]);
                    t[e] = 0;
                    k[e] += 1;
                } else {
                    t[e] += 1;
                }
            }
            buffer.add(&obs, &[0.0; 3], &step).expect("sizes match");
        }
        buffer
    }

    fn distance_reward(achieved: &[f32], desired: &[f32], out: &mut [f32]) {
        for (i, r) in out.iter_mut().enumerate() {
            let d: f32 = (0..3)
                .map(|j| (achieved[3 * i + j] - desired[3 * i + j]).powi(2))
                .sum();
            *r = -d.sqrt();
        }
    }

    fn sample(buffer: &ReplayBuffer, strategy: GoalSelection, seed: u64) -> Batch {
        let mut sampler = HerSampler::new(HerConfig {
            n_sampled_goal: 4,
            goal_selection_strategy: strategy,
            ..HerConfig::default()
        });
        let mut batch = Batch::default();
        sampler
            .sample(
                buffer,
                256,
                &mut rng_from_seed(seed),
                distance_reward,
                &mut batch,
            )
            .expect("episodes have finished");
        batch
    }

    /// Checks every relabelled transition of `batch` and returns the steps its goals came from
    /// relative to the transition's own.
    fn check(buffer: &ReplayBuffer, batch: &Batch, strategy: GoalSelection) {
        let f = batch.obs_dim;
        let relabelled = batch.goal_source.iter().filter(|s| s.is_some()).count();
        assert_eq!(relabelled, 256 * 4 / 5);
        for b in 0..batch.len {
            let row = batch.indices[b];
            let env = buffer.env_of(row);
            let own = buffer.achieved_goal(row);
            // Only transitions of finished episodes, and the bookkeeping agrees with the data.
            assert!(buffer.episode_length(row) > 0);
            assert_eq!(buffer.episode_length(row), LENGTHS[env]);
            assert_eq!(buffer.step_in_episode(row) as f32, own[2]);
            assert_eq!(own[0], env as f32);
            let goal = &batch.obs[b * f + 4..b * f + 7];
            match batch.goal_source[b] {
                None => {
                    assert_eq!(goal, &[9.0, 9.0, 9.0]);
                    assert_eq!(batch.rewards[b], 123.0);
                }
                Some(source) => {
                    assert_eq!(buffer.env_of(source), env, "same environment");
                    assert_eq!(goal, buffer.next_achieved_goal(source));
                    assert_eq!(&batch.next_obs[b * f + 4..b * f + 7], goal);
                    assert_eq!(goal[0], env as f32, "same environment");
                    assert_eq!(goal[1], own[1], "same episode");
                    let (t, j) = (own[2] as usize, goal[2] as usize - 1);
                    let len = LENGTHS[env];
                    match strategy {
                        GoalSelection::Future => assert!(t <= j && j < len, "t={t} j={j}"),
                        GoalSelection::Final => assert_eq!(j, len - 1),
                        GoalSelection::Episode => assert!(j < len),
                    }
                    let mut expected = [0.0];
                    distance_reward(buffer.next_achieved_goal(row), goal, &mut expected);
                    assert_eq!(batch.rewards[b], expected[0]);
                }
            }
        }
    }

    #[test]
    fn future_goals_come_from_the_same_episode_at_a_later_or_equal_step() {
        let buffer = filled_buffer(300, 40);
        let batch = sample(&buffer, GoalSelection::Future, 5);
        check(&buffer, &batch, GoalSelection::Future);
        // Some goals are the transition's own next achieved goal, some strictly later.
        let later = (0..batch.len)
            .filter_map(|b| batch.goal_source[b].map(|s| (batch.indices[b], s)))
            .filter(|(row, s)| row != s)
            .count();
        assert!(later > 0 && later < 204);
    }

    #[test]
    fn final_and_episode_strategies() {
        let buffer = filled_buffer(300, 40);
        for strategy in [GoalSelection::Final, GoalSelection::Episode] {
            check(&buffer, &sample(&buffer, strategy, 6), strategy);
        }
    }

    #[test]
    fn overwritten_episodes_are_never_mixed() {
        // 3 × 7 positions, 50 steps: the buffer wraps many times and cuts episodes.
        let buffer = filled_buffer(21, 50);
        assert!(buffer.is_full());
        for seed in 0..5 {
            check(
                &buffer,
                &sample(&buffer, GoalSelection::Future, seed),
                GoalSelection::Future,
            );
        }
    }

    /// Property over 48 random cases (a seeded loop: proptest as a dev-dependency here changes
    /// the features this crate's Burn build unifies to, a second Burn build): any buffer size and fill level, wrapped or not, any
    /// strategy and seed — every relabelled goal comes from the transition's own environment
    /// and episode, at a step the strategy allows, with the reward recomputed for it; stored
    /// transitions keep theirs.
    #[test]
    fn relabelling_bookkeeping_holds_for_any_fill() {
        let mut cases = rng_from_seed(48);
        for _ in 0..48 {
            let positions = cases.random_range(5usize..60);
            let steps = cases.random_range(5usize..200);
            let strategy = [
                GoalSelection::Future,
                GoalSelection::Final,
                GoalSelection::Episode,
            ][cases.random_range(0..3)];
            let seed = cases.random_range(0u64..1000);
            let buffer = filled_buffer(3 * positions, steps);
            check(&buffer, &sample(&buffer, strategy, seed), strategy);
        }
    }

    #[test]
    fn relabelled_sampling_is_reproducible() {
        let buffer = filled_buffer(300, 40);
        assert_eq!(
            sample(&buffer, GoalSelection::Future, 9),
            sample(&buffer, GoalSelection::Future, 9)
        );
    }

    #[test]
    fn nothing_finished_is_an_error() {
        let buffer = filled_buffer(300, 1);
        let mut batch = Batch::default();
        let result = HerSampler::new(HerConfig::default()).sample(
            &buffer,
            8,
            &mut rng_from_seed(0),
            distance_reward,
            &mut batch,
        );
        assert!(matches!(result, Err(RlError::EmptyBuffer(_))));
    }
}
