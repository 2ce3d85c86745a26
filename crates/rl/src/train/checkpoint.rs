//! Checkpoints (SB3's `CheckpointCallback` and `load`, made exact): a folder
//! `checkpoints/step_<N>` with the agent, the loop's counters and logs ([`TrainerState`]) and,
//! with `save_replay`, the replay buffer and the running episodes — built as `.partial-…` and
//! renamed into place, so a run killed at any moment has its last complete checkpoint; the
//! newest two are kept. Resuming reads one back and cuts the logs back to its step.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::algorithms::OffPolicyAlgorithm;
use crate::buffers::replay::ReplayBuffer;
use crate::error::{RlError, TrainError};
use crate::goal_env::{GoalEnvSpec, GoalVecEnv};
use crate::logging::csv::truncate_csv;
use crate::logging::LogRow;
use crate::rng::RngState;
use crate::train::stats::EpisodeStats;

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |source| TrainError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Everything besides the agent and the replay buffer that a checkpoint holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrainerState {
    /// Environment time steps done.
    pub num_timesteps: u64,
    /// Episodes finished.
    pub episodes: u64,
    /// Last 100 episode returns, lengths and successes.
    pub ep_rewards: VecDeque<f64>,
    /// See `ep_rewards`.
    pub ep_lengths: VecDeque<f64>,
    /// See `ep_rewards`.
    pub ep_success: VecDeque<bool>,
    /// Replay-sampling RNG.
    pub rng: RngState,
    /// Number of sessions before this one (a resumed run reseeds its environments with it).
    pub session: u64,
    /// Next evaluation and checkpoint steps.
    pub next_eval: u64,
    /// See `next_eval`.
    pub next_checkpoint: u64,
    /// Evaluations done.
    pub evaluations: u64,
    /// Rows logged so far, with the wall time of each.
    pub rows: Vec<LogRow>,
    /// See `rows`.
    pub row_times: Vec<f64>,
    /// Wall-clock seconds of previous sessions.
    pub elapsed_before_s: f64,
    /// Burn version.
    pub burn_version: String,
    /// armgym version.
    pub armgym_version: String,
    /// Agent algorithm.
    pub algorithm: String,
    /// Updates done by the agent.
    pub n_updates: u64,
    /// The mean losses of the last training round (actor, critic, entropy coefficient), which
    /// the next log rows repeat until the next round (absent in checkpoints written before
    /// it was kept).
    #[serde(default)]
    pub last_losses: (Option<f64>, Option<f64>, Option<f64>),
}

impl TrainerState {
    /// The state of a fresh run: nothing done, the replay-sampling RNG seeded from `seed`.
    pub(crate) fn fresh(
        seed: u64,
        eval_every: u64,
        checkpoint_every: u64,
        algorithm: &str,
    ) -> Self {
        Self {
            num_timesteps: 0,
            episodes: 0,
            ep_rewards: VecDeque::new(),
            ep_lengths: VecDeque::new(),
            ep_success: VecDeque::new(),
            rng: RngState::of(&crate::rng::rng_from_seed(seed ^ 0x7261_6e64_5f72_706c)),
            session: 0,
            next_eval: eval_every,
            next_checkpoint: checkpoint_every,
            evaluations: 0,
            rows: Vec::new(),
            row_times: Vec::new(),
            elapsed_before_s: 0.0,
            burn_version: BURN_VERSION.into(),
            armgym_version: env!("CARGO_PKG_VERSION").into(),
            algorithm: algorithm.into(),
            n_updates: 0,
            last_losses: (None, None, None),
        }
    }

    /// The episode statistics it holds, with `num_envs` copies starting new episodes.
    pub(crate) fn episode_stats(&self, num_envs: usize) -> EpisodeStats {
        EpisodeStats {
            episodes: self.episodes,
            rewards: self.ep_rewards.clone(),
            lengths: self.ep_lengths.clone(),
            successes: self.ep_success.clone(),
            ..EpisodeStats::new(num_envs)
        }
    }

    /// Takes the finished episodes' statistics of `stats` (the running ones go to
    /// `env_state.json`).
    pub(crate) fn keep_episode_stats(&mut self, stats: &EpisodeStats) {
        self.episodes = stats.episodes;
        self.ep_rewards.clone_from(&stats.rewards);
        self.ep_lengths.clone_from(&stats.lengths);
        self.ep_success.clone_from(&stats.successes);
    }
}

/// The episodes running at a checkpoint (`env_state.json`, written with the replay buffer):
/// the environment's own state and each copy's return and length so far. With both, a resumed
/// run goes on exactly as the uninterrupted one would have.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RunningEpisodes {
    pub env: serde_json::Value,
    pub returns: Vec<f64>,
    pub lengths: Vec<u64>,
}

/// Reads `env_state.json` when the checkpoint has one, checking it holds `n` environments'
/// returns and lengths (the environment's own part is checked when it is restored).
fn read_running_episodes(path: &Path, n: usize) -> Result<Option<RunningEpisodes>, TrainError> {
    if !path.is_file() {
        return Ok(None);
    }
    let bad = |message: String| RlError::Record {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let e: RunningEpisodes = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if e.returns.len() != n || e.lengths.len() != n {
        return Err(bad(format!(
            "{} returns and {} lengths for {n} environments",
            e.returns.len(),
            e.lengths.len()
        ))
        .into());
    }
    Ok(Some(e))
}

/// File names in a checkpoint folder.
const TRAINER_STATE_FILE: &str = "trainer_state.json";
const REPLAY_FILE: &str = "replay.bin";
const ENV_STATE_FILE: &str = "env_state.json";

/// The Burn version this crate is built against.
pub const BURN_VERSION: &str = "0.22.1";

/// Names of checkpoint folders: `step_<9 digits>`.
fn checkpoint_name(step: u64) -> String {
    format!("step_{step:09}")
}

/// The folder of a run directory that holds the final actor alone (`actor.bpk`), written at
/// the end of training.
pub const POLICY_DIR: &str = "policy";

/// The newest checkpoint folder of a run, if any.
pub fn latest_checkpoint(run_dir: &Path) -> Option<PathBuf> {
    let dir = run_dir.join("checkpoints");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("step_") && dir.join(n).join("trainer_state.json").is_file())
        .collect();
    names.sort();
    names.pop().map(|n| dir.join(n))
}

/// What a checkpoint gives back besides the agent (which it loads in place).
pub(crate) struct Resumed {
    /// The loop's counters and logs, `session` counted up.
    pub state: TrainerState,
    /// The replay buffer: the saved one, or an empty one when the checkpoint has none.
    pub replay: ReplayBuffer,
    /// The running episodes, when the checkpoint has them (with the file they came from).
    pub episodes: Option<(PathBuf, RunningEpisodes)>,
}

/// Writes the checkpoints of one run directory and reads them back.
pub struct Checkpointer {
    run_dir: PathBuf,
    save_replay: bool,
}

impl Checkpointer {
    /// Checkpoints under `run_dir/checkpoints`; with `save_replay`, holding the replay buffer
    /// and the running episodes too (an exact resume).
    pub fn new(run_dir: &Path, save_replay: bool) -> Self {
        Self {
            run_dir: run_dir.to_path_buf(),
            save_replay,
        }
    }

    /// Restores `agent` from the checkpoint folder `ckpt` and returns the rest, for
    /// environments of `spec` and a buffer of `buffer_size` when the checkpoint has none; the
    /// run's `progress.csv` and `eval.csv` lose the rows after the checkpoint's step.
    pub(crate) fn resume(
        &self,
        ckpt: &Path,
        agent: &mut dyn OffPolicyAlgorithm,
        spec: GoalEnvSpec,
        buffer_size: usize,
    ) -> Result<Resumed, TrainError> {
        let path = ckpt.join(TRAINER_STATE_FILE);
        let text = std::fs::read_to_string(&path).map_err(io_err(&path))?;
        let mut state: TrainerState = serde_json::from_str(&text).map_err(|e| RlError::Record {
            path: path.clone(),
            message: e.to_string(),
        })?;
        agent.load(&ckpt.join("agent"))?;
        let replay_path = ckpt.join(REPLAY_FILE);
        let episodes_path = ckpt.join(ENV_STATE_FILE);
        let (replay, episodes) = if replay_path.is_file() {
            let replay = ReplayBuffer::load(&replay_path)?;
            if replay.spec() != spec {
                return Err(RlError::Record {
                    path: replay_path,
                    message: format!(
                        "the buffer is for environments {:?}, the run has {spec:?}",
                        replay.spec()
                    ),
                }
                .into());
            }
            let episodes =
                read_running_episodes(&episodes_path, spec.num_envs)?.map(|e| (episodes_path, e));
            (replay, episodes)
        } else {
            (ReplayBuffer::new(spec, buffer_size)?, None)
        };
        state.session += 1;
        for f in ["progress.csv", "eval.csv"] {
            truncate_csv(&self.run_dir.join(f), state.num_timesteps)?;
        }
        Ok(Resumed {
            state,
            replay,
            episodes,
        })
    }

    /// Writes the checkpoint folder `checkpoints/step_<N>` of `state` (built as `.partial-…`,
    /// then renamed) and keeps the newest two; `env` and `stats` give the running episodes.
    pub fn save(
        &self,
        state: &TrainerState,
        agent: &dyn OffPolicyAlgorithm,
        replay: &ReplayBuffer,
        env: &dyn GoalVecEnv,
        stats: &EpisodeStats,
    ) -> Result<PathBuf, TrainError> {
        let root = self.run_dir.join("checkpoints");
        let name = checkpoint_name(state.num_timesteps);
        let tmp = root.join(format!(".partial-{name}"));
        let fin = root.join(&name);
        let _ = std::fs::remove_dir_all(&tmp);
        let agent_dir = tmp.join("agent");
        std::fs::create_dir_all(&agent_dir).map_err(io_err(&agent_dir))?;
        agent.save(&agent_dir)?;
        if self.save_replay {
            replay.save(&tmp.join(REPLAY_FILE))?;
            if let Some(env) = env.save_state() {
                let episodes = RunningEpisodes {
                    env,
                    returns: stats.running_returns.clone(),
                    lengths: stats.running_lengths.clone(),
                };
                let json = serde_json::to_vec(&episodes).expect("episodes serialise");
                crate::record::write_atomic(&tmp.join(ENV_STATE_FILE), &json)?;
            }
        }
        let json = serde_json::to_vec_pretty(state).expect("state serialises");
        crate::record::write_atomic(&tmp.join(TRAINER_STATE_FILE), &json)?;
        let _ = std::fs::remove_dir_all(&fin);
        std::fs::rename(&tmp, &fin).map_err(io_err(&fin))?;
        if let Ok(d) = std::fs::File::open(&root) {
            let _ = d.sync_all();
        }
        let mut names: Vec<String> = std::fs::read_dir(&root)
            .map_err(io_err(&root))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("step_"))
            .collect();
        names.sort();
        let keep = names.len().saturating_sub(2);
        for old in &names[..keep] {
            let _ = std::fs::remove_dir_all(root.join(old));
        }
        Ok(fin)
    }

    /// Writes the final actor alone into [`POLICY_DIR`], small enough to keep with a run's logs
    /// when its checkpoints go.
    pub fn save_policy(&self, agent: &dyn OffPolicyAlgorithm) -> Result<(), TrainError> {
        let policy = self.run_dir.join(POLICY_DIR);
        std::fs::create_dir_all(&policy).map_err(io_err(&policy))?;
        agent.save_policy(&policy)?;
        Ok(())
    }
}
