//! What a run writes as it goes ([`RunLogger`]): SB3's `progress.csv` rows ([`LogRow`]) and `eval.csv`
//! rows ([`csv`]) and the same figures as TensorBoard scalars under SB3's tags
//! ([`tensorboard`]).

pub(crate) mod csv;
pub(crate) mod tensorboard;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::TrainError;
use csv::CsvLog;
use tensorboard::EventWriter;

/// `progress.csv`'s columns (SB3's names).
pub(crate) const PROGRESS_HEADER: &str = "time/total_timesteps,time/episodes,time/fps,\
time/time_elapsed,rollout/ep_rew_mean,rollout/ep_len_mean,rollout/success_rate,\
train/actor_loss,train/critic_loss,train/ent_coef,train/n_updates";
/// `eval.csv`'s columns.
pub(crate) const EVAL_HEADER: &str =
    "time/total_timesteps,eval/success_rate,eval/mean_reward,eval/mean_ep_length,eval/mean_distance";

/// A logged row (SB3 `progress.csv`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LogRow {
    /// `time/total_timesteps`.
    pub step: u64,
    /// `time/episodes`.
    pub episodes: u64,
    /// `rollout/ep_rew_mean`.
    pub ep_rew_mean: f64,
    /// `rollout/ep_len_mean`.
    pub ep_len_mean: f64,
    /// `rollout/success_rate`.
    pub success_rate: f64,
    /// `train/actor_loss` of the last training round.
    pub actor_loss: Option<f64>,
    /// `train/critic_loss`.
    pub critic_loss: Option<f64>,
    /// `train/ent_coef`.
    pub ent_coef: Option<f64>,
    /// `time/fps`.
    pub fps: f64,
}

/// The log files of one run directory; each is optional.
pub struct RunLogger {
    progress: Option<CsvLog>,
    eval: Option<CsvLog>,
    tensorboard: Option<EventWriter>,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |source| TrainError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An optional value as a CSV field: empty when absent.
fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

impl RunLogger {
    /// Opens (appending to what a resumed run left) `progress.csv` when `csv`, `eval.csv` when
    /// `csv` and `eval`, and a new TensorBoard event file under `tensorboard/` when
    /// `tensorboard`, in `run_dir`.
    pub fn open(
        run_dir: &Path,
        csv: bool,
        eval: bool,
        tensorboard: bool,
    ) -> Result<Self, TrainError> {
        let open = |name: &str, header: &str| {
            let path = run_dir.join(name);
            CsvLog::open(path.clone(), header).map_err(io_err(&path))
        };
        let progress = csv
            .then(|| open("progress.csv", PROGRESS_HEADER))
            .transpose()?;
        let eval = (csv && eval)
            .then(|| open("eval.csv", EVAL_HEADER))
            .transpose()?;
        let tensorboard = if tensorboard {
            let dir = run_dir.join("tensorboard");
            Some(EventWriter::create(&dir).map_err(io_err(&dir))?)
        } else {
            None
        };
        Ok(Self {
            progress,
            eval,
            tensorboard,
        })
    }

    /// One TensorBoard scalar, when there is a value and an event file.
    fn scalar(&mut self, tag: &str, step: u64, v: Option<f64>) -> Result<(), TrainError> {
        if let (Some(tb), Some(v)) = (self.tensorboard.as_mut(), v) {
            let path = tb.path().to_path_buf();
            tb.scalar(tag, step, v).map_err(io_err(&path))?;
        }
        Ok(())
    }

    /// A `progress.csv` row (with the wall time `elapsed` and the update count) and its
    /// scalars, with the learning rate.
    pub fn row(
        &mut self,
        row: &LogRow,
        elapsed: f64,
        n_updates: u64,
        learning_rate: f64,
    ) -> Result<(), TrainError> {
        if let Some(f) = self.progress.as_mut() {
            // One write per row: a run killed mid-row leaves one partial row at most.
            let line = format!(
                "{},{},{},{},{},{},{},{},{},{},{}\n",
                row.step,
                row.episodes,
                row.fps,
                elapsed,
                row.ep_rew_mean,
                row.ep_len_mean,
                row.success_rate,
                opt(row.actor_loss),
                opt(row.critic_loss),
                opt(row.ent_coef),
                n_updates
            );
            f.append(&line).map_err(io_err(f.path()))?;
        }
        let t = row.step;
        self.scalar("rollout/ep_rew_mean", t, Some(row.ep_rew_mean))?;
        self.scalar("rollout/ep_len_mean", t, Some(row.ep_len_mean))?;
        self.scalar("rollout/success_rate", t, Some(row.success_rate))?;
        self.scalar("train/actor_loss", t, row.actor_loss)?;
        self.scalar("train/critic_loss", t, row.critic_loss)?;
        self.scalar("train/ent_coef", t, row.ent_coef)?;
        self.scalar("train/learning_rate", t, Some(learning_rate))?;
        self.scalar("time/fps", t, Some(row.fps))
    }

    /// An `eval.csv` row at time step `t` and its scalars: the means over the evaluated
    /// episodes of success, reward, length and final distance
    /// ([`crate::Scores::means`]).
    pub fn eval(&mut self, t: u64, means: (f64, f64, f64, f64)) -> Result<(), TrainError> {
        let (sr, rew, len, dist) = means;
        if let Some(f) = self.eval.as_mut() {
            f.append(&format!("{t},{sr},{rew},{len},{dist}\n"))
                .map_err(io_err(f.path()))?;
        }
        self.scalar("eval/success_rate", t, Some(sr))?;
        self.scalar("eval/mean_reward", t, Some(rew))?;
        self.scalar("eval/mean_ep_length", t, Some(len))
    }

    /// Makes everything written so far durable (before a checkpoint refers to it).
    pub fn sync(&mut self, run_dir: &Path) -> Result<(), TrainError> {
        for f in [self.progress.as_mut(), self.eval.as_mut()]
            .into_iter()
            .flatten()
        {
            f.sync().map_err(io_err(run_dir))?;
        }
        if let Some(tb) = self.tensorboard.as_mut() {
            let p = tb.path().to_path_buf();
            tb.flush().map_err(io_err(&p))?;
        }
        Ok(())
    }
}
