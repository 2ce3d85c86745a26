//! The off-policy training loop (SB3 2.2.1 `OffPolicyAlgorithm.learn`): collect `train_freq`
//! steps or episodes from the vectorised environments (random actions before
//! `learning_starts`), store them with their final observations, then `gradient_steps`
//! updates (−1: as many as environment steps were collected), with HER sampling when
//! configured. Every `log_interval` finished episodes a row of SB3's quantities is logged
//! (means over the last 100 episodes); every `eval_every` steps the deterministic policy is
//! evaluated on fresh targets; every `checkpoint_every` steps (and at the end) a checkpoint is
//! written. At the end, the thesis's summary (THESIS_CODE §2.2).
//!
//! The parts are their own types — [`Rollout`] (a collection step), [`EpisodeStats`],
//! [`RunLogger`], [`Checkpointer`], evaluation — and a caller observes the loop through
//! [`TrainHooks`]; [`Trainer::train_with_hooks`] is the loop itself.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::algorithms::core::Lap;
use crate::algorithms::{OffPolicyAlgorithm, Schedule, TrainFreq, UpdateTimes};
use crate::buffers::her::{HerConfig, HerSampler};
use crate::buffers::replay::{Batch, ReplayBuffer};
use crate::error::{RlError, TrainError};
use crate::logging::{LogRow, RunLogger};
use crate::rng::{AgentRng, RngState};
use crate::train::checkpoint::{Checkpointer, Resumed, RunningEpisodes, TrainerState};
use crate::train::evaluation::{evaluate, EpisodeEnv, EvalActions, Scores};
use crate::train::hooks::{EvalEvent, NoHooks, RolloutEvent, StepEvent, TrainHooks};
use crate::train::rollout::Rollout;
use crate::train::stats::EpisodeStats;
use crate::train::summary::{summarize, TimeBreakdown, TrainSummary};

/// Settings of the loop (the `[training]` section and what the run adds).
#[derive(Clone, Debug, PartialEq)]
pub struct TrainerConfig {
    /// Environment steps in all.
    pub total_timesteps: u64,
    /// Seed of environments and replay sampling.
    pub seed: u64,
    /// Steps between evaluations (0: none).
    pub eval_every: u64,
    /// Steps between checkpoints (0: at the end only).
    pub checkpoint_every: u64,
    /// Episodes between logged rows.
    pub log_interval: u64,
    /// Success-rate criterion of the summary.
    pub criterion: f64,
    /// Hindsight relabelling.
    pub her: Option<HerConfig>,
    /// Replay buffer in checkpoints.
    pub save_replay: bool,
    /// End at the first logged row at the criterion.
    pub stop_at_criterion: bool,
    /// Write CSV logs.
    pub csv: bool,
    /// Write TensorBoard events.
    pub tensorboard: bool,
    /// Show a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

/// The training loop over one agent and its environments.
pub struct Trainer<'a, E: EpisodeEnv> {
    config: TrainerConfig,
    run_dir: PathBuf,
    agent: &'a mut dyn OffPolicyAlgorithm,
    env: &'a mut E,
    eval_env: Option<&'a mut E>,
    replay: ReplayBuffer,
    her: Option<HerSampler>,
    /// Counters, logged rows and what else a checkpoint keeps of the loop.
    state: TrainerState,
    /// Replay sampling.
    rng: AgentRng,
    stats: EpisodeStats,
    logger: RunLogger,
    checkpointer: Checkpointer,
    times: TimeBreakdown,
    /// The running episodes of the checkpoint resumed from, restored when training starts.
    resumed_episodes: Option<(PathBuf, RunningEpisodes)>,
}

/// The wall clock of one training session.
struct Clock {
    start: Instant,
    /// Seconds of the sessions before this one.
    before: f64,
    /// Time steps done when this session started.
    start_steps: u64,
}

impl Clock {
    /// Seconds since this session started.
    fn session(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
}

impl<'a, E: EpisodeEnv> Trainer<'a, E> {
    /// A fresh run writing into `run_dir` (created), or with `resume`, a run continuing from
    /// the checkpoint folder `resume` (agent, counters, RNG, logs cut back to its step).
    ///
    /// A checkpoint written with `save_replay` also holds the replay buffer and the running
    /// episodes, and the resumed run is then the uninterrupted one: same transitions, same
    /// updates, same logs (but for wall times). Without them the replay buffer starts empty
    /// and the environments are reseeded (new episodes, a stream that depends on the number
    /// of sessions).
    pub fn new(
        config: TrainerConfig,
        run_dir: &Path,
        agent: &'a mut dyn OffPolicyAlgorithm,
        env: &'a mut E,
        eval_env: Option<&'a mut E>,
        resume: Option<&Path>,
    ) -> Result<Self, TrainError> {
        std::fs::create_dir_all(run_dir).map_err(|source| TrainError::Io {
            path: run_dir.to_path_buf(),
            source,
        })?;
        let spec = env.spec();
        let buffer_size = agent.schedule().buffer_size;
        let checkpointer = Checkpointer::new(run_dir, config.save_replay);
        let Resumed {
            state,
            replay,
            episodes,
        } = match resume {
            None => Resumed {
                state: TrainerState::fresh(
                    config.seed,
                    config.eval_every,
                    config.checkpoint_every,
                    agent.name(),
                ),
                replay: ReplayBuffer::new(spec, buffer_size)?,
                episodes: None,
            },
            Some(ckpt) => checkpointer.resume(ckpt, agent, spec, buffer_size)?,
        };
        let evaluates = eval_env.is_some() && config.eval_every > 0;
        let logger = RunLogger::open(run_dir, config.csv, evaluates, config.tensorboard)?;
        Ok(Self {
            her: config.her.map(HerSampler::new),
            rng: state.rng.restore(),
            stats: state.episode_stats(spec.num_envs),
            config,
            run_dir: run_dir.to_path_buf(),
            agent,
            env,
            eval_env,
            replay,
            state,
            logger,
            checkpointer,
            times: TimeBreakdown::default(),
            resumed_episodes: episodes,
        })
    }

    /// The counters and logs so far (the episode statistics as of the last checkpoint).
    pub fn state(&self) -> &TrainerState {
        &self.state
    }

    /// Runs until `total_timesteps` (with `stop_at_criterion`, until the first logged row at
    /// the criterion, if sooner) and returns the summary (also written to `summary.json`).
    pub fn train(&mut self) -> Result<TrainSummary, TrainError> {
        self.train_with_hooks(&mut NoHooks)
    }

    /// [`Trainer::train`], telling `hooks` of every step, collection round, evaluation and
    /// checkpoint.
    pub fn train_with_hooks(
        &mut self,
        hooks: &mut dyn TrainHooks,
    ) -> Result<TrainSummary, TrainError> {
        // The loop's own thread runs the updates (see `denormals`).
        crate::parallel::denormals::flush_denormals();
        let (schedule, spec) = (self.agent.schedule(), self.env.spec());
        let mut rollout = Rollout::new(&spec);
        let mut batch = Batch::new(schedule.batch_size, spec.flat_obs_dim(), spec.act_dim);
        self.start_episodes(&mut rollout)?;
        let clock = Clock {
            start: Instant::now(),
            before: self.state.elapsed_before_s,
            start_steps: self.state.num_timesteps,
        };
        let total = self.config.total_timesteps;
        let bar = progress_bar(self.config.progress, total, self.state.num_timesteps);
        let updates_before = self.agent.update_times();
        while self.state.num_timesteps < total && !self.stop_now() {
            // Collect `train_freq` steps or episodes,
            let (steps, episodes) = self.collect(&mut rollout, schedule, &clock, &bar, hooks)?;
            let trains = self.state.num_timesteps as usize > schedule.learning_starts;
            hooks.on_rollout_end(&RolloutEvent {
                num_timesteps: self.state.num_timesteps,
                steps,
                episodes,
                trains,
            });
            // then train: `gradient_steps` updates (−1: one per environment step collected),
            if trains {
                let gradient_steps = if schedule.gradient_steps >= 0 {
                    schedule.gradient_steps as u64
                } else {
                    steps * spec.num_envs as u64
                };
                self.agent.set_progress_remaining(
                    1.0 - self.state.num_timesteps as f64 / total.max(1) as f64,
                );
                self.train_round(gradient_steps, schedule.batch_size, &mut batch)?;
            }
            // and write a checkpoint when one is due (the last comes after the loop).
            if self.config.checkpoint_every > 0
                && self.state.num_timesteps >= self.state.next_checkpoint
                && self.state.num_timesteps < total
            {
                let mut lap = Lap::start();
                let path = self.checkpoint(clock.before + clock.session())?;
                self.times.checkpoint_s += lap.lap();
                hooks.on_checkpoint(&path, self.state.num_timesteps);
                while self.state.next_checkpoint <= self.state.num_timesteps {
                    self.state.next_checkpoint += self.config.checkpoint_every;
                }
            }
        }
        bar.finish_and_clear();
        let elapsed = clock.before + clock.session();
        let path = self.checkpoint(elapsed)?;
        hooks.on_checkpoint(&path, self.state.num_timesteps);
        self.checkpointer.save_policy(&*self.agent)?;
        self.finish(&clock, elapsed, updates_before)
    }

    /// With `stop_at_criterion`: whether a logged row has reached the criterion (so a resumed
    /// run that had reached it trains no further).
    fn stop_now(&self) -> bool {
        self.config.stop_at_criterion
            && self
                .state
                .rows
                .iter()
                .any(|r| r.success_rate >= self.config.criterion)
    }

    /// One collection round: vectorised steps until `train_freq` steps or episodes are done,
    /// each booked and shown to `hooks`, with the periodic evaluation when it falls due;
    /// returns the steps and the episodes finished.
    fn collect(
        &mut self,
        rollout: &mut Rollout,
        schedule: Schedule,
        clock: &Clock,
        bar: &indicatif::ProgressBar,
        hooks: &mut dyn TrainHooks,
    ) -> Result<(u64, u64), TrainError> {
        let (mut steps, mut episodes) = (0u64, 0u64);
        loop {
            let random = (self.state.num_timesteps as usize) < schedule.learning_starts;
            rollout.step(
                self.agent,
                self.env,
                &mut self.replay,
                random,
                &mut self.times,
            )?;
            self.state.num_timesteps += rollout.obs.num_envs() as u64;
            steps += 1;
            episodes += self.finish_episodes(rollout, clock, bar)?;
            hooks.on_step(&StepEvent {
                num_timesteps: self.state.num_timesteps,
                obs: &rollout.obs,
                actions: &rollout.actions,
                out: &rollout.out,
            });
            rollout.advance();
            bar.set_position(self.state.num_timesteps);
            if self.config.eval_every > 0 && self.state.num_timesteps >= self.state.next_eval {
                self.evaluate(hooks)?;
                self.state.next_eval += self.config.eval_every;
            }
            let done = match schedule.train_freq {
                TrainFreq::Steps(k) => steps >= k as u64,
                TrainFreq::Episodes(k) => episodes >= k as u64,
            };
            if done {
                return Ok((steps, episodes));
            }
        }
    }

    /// Resets the environments for this session (seeded by the number of sessions before it)
    /// and restores the running episodes of the checkpoint resumed from, if it has them.
    fn start_episodes(&mut self, rollout: &mut Rollout) -> Result<(), TrainError> {
        let env_seed = self
            .config
            .seed
            .wrapping_add(self.state.session.wrapping_mul(0x9e37_79b9));
        self.env.reset(Some(env_seed), &mut rollout.obs);
        match self.resumed_episodes.take() {
            Some((path, e)) => {
                self.env
                    .restore_state(&e.env, &mut rollout.obs)
                    .map_err(|err| RlError::Record {
                        path,
                        message: err.to_string(),
                    })?;
                self.stats.running_returns = e.returns;
                self.stats.running_lengths = e.lengths;
            }
            None => self.stats.restart_running(),
        }
        Ok(())
    }

    /// Books the last step's rewards and finished episodes, logging a row every
    /// `log_interval` episodes; returns the number of episodes finished.
    fn finish_episodes(
        &mut self,
        rollout: &Rollout,
        clock: &Clock,
        bar: &indicatif::ProgressBar,
    ) -> Result<u64, TrainError> {
        let out = &rollout.out;
        let elapsed = clock.session();
        let mut finished = 0;
        for i in 0..rollout.obs.num_envs() {
            if !self
                .stats
                .step(i, out.rewards[i], out.done(i), out.is_success[i])
            {
                continue;
            }
            finished += 1;
            if self.stats.episodes.is_multiple_of(self.config.log_interval) {
                let steps = self.state.num_timesteps - clock.start_steps;
                let fps = steps as f64 / elapsed.max(1e-9);
                let row = self.log_row(clock.before + elapsed, fps)?;
                bar.set_message(format!(
                    "{:.0} steps/s, success {:.2}",
                    row.fps, row.success_rate
                ));
            }
        }
        Ok(finished)
    }

    /// Logs a row of the last 100 episodes' means and the last training round's losses.
    fn log_row(&mut self, elapsed: f64, fps: f64) -> Result<LogRow, TrainError> {
        let (ep_rew_mean, ep_len_mean, success_rate) = self.stats.means();
        let (actor_loss, critic_loss, ent_coef) = self.state.last_losses;
        let row = LogRow {
            step: self.state.num_timesteps,
            episodes: self.stats.episodes,
            ep_rew_mean,
            ep_len_mean,
            success_rate,
            actor_loss,
            critic_loss,
            ent_coef,
            fps,
        };
        let (n_updates, lr) = (self.agent.n_updates(), self.agent.learning_rate());
        self.logger.row(&row, elapsed, n_updates, lr)?;
        self.state.rows.push(row);
        self.state.row_times.push(elapsed);
        Ok(row)
    }

    /// The periodic evaluation: one deterministic episode per copy of the evaluation
    /// environment on fresh targets (a new seed each time), logged.
    fn evaluate(&mut self, hooks: &mut dyn TrainHooks) -> Result<(), TrainError> {
        let Some(env) = self.eval_env.as_deref_mut() else {
            return Ok(());
        };
        let mut lap = Lap::start();
        let seed = self.config.seed.wrapping_add(0x0e7a_1000) ^ (self.state.evaluations << 20);
        let rows = evaluate(self.agent, env, seed, EvalActions::Deterministic)?;
        self.state.evaluations += 1;
        let scores = Scores::of(&rows);
        let t = self.state.num_timesteps;
        self.logger.eval(t, scores.means())?;
        self.times.eval_s += lap.lap();
        hooks.on_eval(&EvalEvent {
            num_timesteps: t,
            rows: &rows,
            scores: &scores,
        });
        Ok(())
    }

    /// Writes a checkpoint of everything so far (`elapsed_now`: wall seconds of all sessions).
    pub fn checkpoint(&mut self, elapsed_now: f64) -> Result<PathBuf, TrainError> {
        self.logger.sync(&self.run_dir)?;
        self.state.keep_episode_stats(&self.stats);
        let mut state = self.state.clone();
        state.rng = RngState::of(&self.rng);
        state.n_updates = self.agent.n_updates();
        state.elapsed_before_s = elapsed_now;
        self.checkpointer
            .save(&state, &*self.agent, &self.replay, &*self.env, &self.stats)
    }

    /// `gradient_steps` updates on minibatches sampled from the replay buffer (through HER
    /// when configured); keeps their mean losses for the next logged rows.
    fn train_round(
        &mut self,
        gradient_steps: u64,
        batch_size: usize,
        batch: &mut Batch,
    ) -> Result<(), TrainError> {
        let (mut critic, mut actor, mut ent) = (0.0f64, 0.0f64, 0.0f64);
        let (mut nc, mut na, mut ne) = (0u64, 0u64, 0u64);
        for _ in 0..gradient_steps {
            let mut clock = Lap::start();
            let sampled = match self.her.as_mut() {
                Some(her) => {
                    let env = &*self.env;
                    her.sample(
                        &self.replay,
                        batch_size,
                        &mut self.rng,
                        |a, d, o| env.compute_reward(a, d, o),
                        batch,
                    )
                }
                None => self.replay.sample(batch_size, &mut self.rng, batch),
            };
            self.times.sample_s += clock.lap();
            match sampled {
                Ok(()) => {}
                Err(RlError::EmptyBuffer(_)) => return Ok(()),
                Err(e) => return Err(e.into()),
            }
            // Opt-in (issue 19): relabelled transitions that reach their new goal are terminal.
            if let Some(her) = self.her.as_mut().filter(|h| h.config().relabel_terminated) {
                let env = &*self.env;
                her.relabel_terminated(&self.replay, batch, |a, d, t| {
                    env.compute_terminated(a, d, t)
                });
                self.times.sample_s += clock.lap();
            }
            let losses = self
                .agent
                .update(batch)
                .map_err(|source| TrainError::Update {
                    step: self.state.num_timesteps,
                    source,
                })?;
            self.times.update_s += clock.lap();
            critic += f64::from(losses.critic);
            nc += 1;
            if let Some(a) = losses.actor {
                actor += f64::from(a);
                na += 1;
            }
            if let Some(e) = losses.ent_coef {
                ent += f64::from(e);
                ne += 1;
            }
        }
        let mean = |s: f64, k: u64| (k > 0).then(|| s / k as f64);
        let last = &mut self.state.last_losses;
        *last = (
            mean(actor, na).or(last.0),
            mean(critic, nc).or(last.1),
            mean(ent, ne).or(last.2),
        );
        Ok(())
    }

    /// The summary of the run, with this session's time breakdown, written to `summary.json`.
    fn finish(
        &mut self,
        clock: &Clock,
        elapsed: f64,
        updates_before: UpdateTimes,
    ) -> Result<TrainSummary, TrainError> {
        let mut summary = summarize(
            &self.state.rows,
            &self.state.row_times,
            self.config.criterion,
        );
        summary.total_timesteps = self.state.num_timesteps;
        summary.n_updates = self.agent.n_updates();
        summary.elapsed_s = elapsed;
        summary.steps_per_s =
            (self.state.num_timesteps - clock.start_steps) as f64 / clock.session();
        let (now, then) = (self.agent.update_times(), updates_before);
        self.times.update = UpdateTimes {
            targets_s: now.targets_s - then.targets_s,
            critic_s: now.critic_s - then.critic_s,
            actor_s: now.actor_s - then.actor_s,
            polyak_s: now.polyak_s - then.polyak_s,
        };
        self.times.total_s = clock.session();
        summary.time_breakdown = Some(self.times);
        summary.policy_actor = Some(
            crate::ActorWeights::delivered(self.agent.has_target_actor())
                .name()
                .to_string(),
        );
        let json = serde_json::to_vec_pretty(&summary).expect("summary serialises");
        crate::record::write_atomic(&self.run_dir.join("summary.json"), &json)?;
        Ok(summary)
    }
}

/// A progress bar on stderr when `show` and stderr is a terminal; else a hidden one.
fn progress_bar(show: bool, total: u64, position: u64) -> indicatif::ProgressBar {
    if !(show && std::io::IsTerminal::is_terminal(&std::io::stderr())) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} steps {msg} [{elapsed_precise}<{eta_precise}]",
        )
        .expect("valid template"),
    );
    bar.set_position(position);
    bar
}
