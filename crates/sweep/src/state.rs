//! What a run directory holds, decided from its files alone (never from a flag that can lie):
//! done means a complete `summary.json` for the run's steps and complete prediction files.

use std::path::{Path, PathBuf};

use armgym_rl::{latest_checkpoint, TrainSummary};
use serde::{Deserialize, Serialize};

use crate::error::{io_err, Result, SweepError};
use crate::expand::Run;

/// Targets of the prediction test run at the end of every run (THESIS_CODE.md §2.3).
pub const PREDICTION_TARGETS: usize = 100;
/// Seed of the prediction test's targets.
pub const PREDICTION_SEED: u64 = 12345;
/// The prediction test of the thesis's way: the trained actor, SAC sampling.
pub const PREDICTION_FILE: &str = "eval_prediction.txt";
/// The prediction test of the target actor (DDPG, TD3).
pub const PREDICTION_TARGET_FILE: &str = "eval_prediction_target.txt";
/// The prediction test of SAC's mean action.
pub const PREDICTION_MEAN_FILE: &str = "eval_prediction_deterministic.txt";

/// One of the prediction tests a run ends with (`armgym eval` on 100 targets, seed 12345):
/// the thesis's way, and the policy the run delivers where it differs from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prediction {
    /// As the thesis tested: the trained actor, acting as SB3's `predict` default (SAC samples;
    /// DDPG and TD3 are deterministic either way).
    Thesis,
    /// The delivered policy of an agent that keeps a Polyak-averaged actor: DDPG's and TD3's
    /// target actor, SAC's averaged actor (`actor_average_tau`), acting deterministically
    /// (SAC: the averaged actor's mean action).
    TargetActor,
    /// The trained SAC actor's mean action: what a SAC run without an averaged actor (one from
    /// before them, or `actor_average_tau = 0`) delivers.
    MeanAction,
}

impl Prediction {
    /// The delivered policy's test: the averaged actor where the agent keeps one (DDPG, TD3,
    /// SAC with `actor_average_tau` above 0), else the trained actor's mean action (SAC).
    pub fn delivered(has_target_actor: bool) -> Prediction {
        if has_target_actor {
            Prediction::TargetActor
        } else {
            Prediction::MeanAction
        }
    }

    /// The file in the run directory.
    pub fn file(self) -> &'static str {
        match self {
            Prediction::Thesis => PREDICTION_FILE,
            Prediction::TargetActor => PREDICTION_TARGET_FILE,
            Prediction::MeanAction => PREDICTION_MEAN_FILE,
        }
    }

    /// `armgym eval`'s `"actor"`.
    pub fn actor(self) -> &'static str {
        match self {
            Prediction::TargetActor => "target",
            Prediction::Thesis | Prediction::MeanAction => "online",
        }
    }

    /// `armgym eval`'s `"actions"` the file must say; `None`: either (a target actor is
    /// deterministic, and files from before `--sample` say `"predict"`).
    pub fn actions(self) -> Option<&'static str> {
        match self {
            Prediction::Thesis => Some("predict"),
            Prediction::TargetActor => None,
            Prediction::MeanAction => Some("deterministic"),
        }
    }

    /// The `armgym eval` options that give it.
    pub fn eval_args(self) -> &'static [&'static str] {
        match self {
            Prediction::Thesis => &["--actor", "online", "--sample"],
            Prediction::TargetActor => &["--actor", "target"],
            Prediction::MeanAction => &["--actor", "online"],
        }
    }

    /// Its name in messages and failure records.
    pub fn stage_name(self) -> &'static str {
        match self {
            Prediction::Thesis => "predict online",
            Prediction::TargetActor => "predict target",
            Prediction::MeanAction => "predict mean",
        }
    }
}
/// Whether a run directory's final policy (`policy/`) holds the averaged actor
/// (`actor_target.bpk`); `None` while it has no policy yet. A policy without one was trained
/// before its agent kept it (SAC before `actor_average_tau`, DDPG/TD3 before target actors)
/// and delivers its trained actor.
pub fn policy_has_average(run_dir: &Path) -> Option<bool> {
    let policy = run_dir.join("policy");
    let averaged = policy
        .join(armgym_rl::ActorWeights::Target.file())
        .is_file();
    let trained = policy
        .join(armgym_rl::ActorWeights::Online.file())
        .is_file();
    (averaged || trained).then_some(averaged)
}

/// A failed run's record.
pub const FAILED_FILE: &str = "failed.json";

/// Where a run stands.
#[derive(Clone, Debug, PartialEq)]
pub enum RunState {
    /// No run directory (or one without `config.toml`): start it.
    Fresh,
    /// A directory without a usable checkpoint: start again from nothing.
    Restart,
    /// Interrupted after this checkpoint: resume from it.
    Resume(PathBuf),
    /// Trained (complete summary), but a prediction file is missing or incomplete.
    Trained,
    /// Complete.
    Done,
    /// The last attempt failed (and nothing newer is complete).
    Failed(FailRecord),
}

impl RunState {
    /// A one-word name for status tables.
    pub fn word(&self) -> &'static str {
        match self {
            RunState::Fresh => "pending",
            RunState::Restart => "restart",
            RunState::Resume(_) => "resume",
            RunState::Trained => "predict",
            RunState::Done => "done",
            RunState::Failed(_) => "failed",
        }
    }
}

/// How a run failed: recorded in `failed.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailRecord {
    /// What was running: `train`, `resume`, `predict online`, `predict target`, `predict mean`.
    pub stage: String,
    /// The child's exit code (absent when a signal ended it).
    pub exit_code: Option<i32>,
    /// The signal that ended it, if one did.
    pub signal: Option<i32>,
    /// The last lines of its standard error.
    pub stderr_tail: String,
}

/// A complete training summary, if the file holds one: of at least `steps` steps, or, for a
/// run with `training.stop_at_criterion` (`stops_at_criterion`), one that reached its criterion
/// before (the summary is written when a run ends, so one at the criterion is a stopped run).
pub fn read_summary(run_dir: &Path, steps: u64, stops_at_criterion: bool) -> Option<TrainSummary> {
    let text = std::fs::read_to_string(run_dir.join("summary.json")).ok()?;
    let s: TrainSummary = serde_json::from_str(&text).ok()?;
    let long_enough =
        s.total_timesteps >= steps || (stops_at_criterion && s.first_step_at_criterion.is_some());
    (long_enough && s.steps_per_s.is_finite()).then_some(s)
}

/// The JSON object of a prediction file (`armgym eval`'s output: JSON, then Markdown rows),
/// when it is complete: 100 targets, seed 12345, the test's actor and actions, a finite
/// success rate.
pub fn read_prediction(file: &Path, which: Prediction) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(file).ok()?;
    let mut values = serde_json::Deserializer::from_str(&text).into_iter::<serde_json::Value>();
    let v = values.next()?.ok()?;
    let ok = v["targets"].as_u64() == Some(PREDICTION_TARGETS as u64)
        && v["seed"].as_u64() == Some(PREDICTION_SEED)
        && v["actor"].as_str() == Some(which.actor())
        && which
            .actions()
            .is_none_or(|a| v["actions"].as_str() == Some(a))
        && v["success_rate"].as_f64().is_some_and(f64::is_finite)
        // The Markdown rows follow the JSON: a file cut short has not got them.
        && text.trim_end().ends_with('|');
    ok.then_some(v)
}

/// Whether both prediction files a run needs are complete.
pub fn predictions_complete(run: &Run) -> bool {
    run.predictions()
        .iter()
        .all(|&p| read_prediction(&run.dir.join(p.file()), p).is_some())
}

/// The first key at which two tables differ, as a dotted path.
fn first_difference(a: &toml::Table, b: &toml::Table, prefix: &str) -> Option<String> {
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    for k in keys {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match (a.get(k), b.get(k)) {
            (Some(toml::Value::Table(x)), Some(toml::Value::Table(y))) => {
                if let Some(p) = first_difference(x, y, &path) {
                    return Some(p);
                }
            }
            // The robot file as two spellings of one path (another working folder or
            // sweep-file path): the same file.
            (Some(toml::Value::String(x)), Some(toml::Value::String(y)))
                if path == "robot.file" && same_file(x, y) => {}
            (x, y) if x != y => return Some(path),
            _ => {}
        }
    }
    None
}

fn same_file(a: &str, b: &str) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Checks that a run directory, if it holds a configuration, holds this run's.
///
/// # Errors
/// [`SweepError::Input`] naming the directory and the first key that differs: the folder
/// holds another run (the sweep file changed, or `out` points at other results), which a
/// sweep must neither overwrite nor report as this run.
pub fn check_config(run: &Run) -> Result<()> {
    let file = run.dir.join("config.toml");
    let Ok(text) = std::fs::read_to_string(&file) else {
        return Ok(());
    };
    let Ok(doc) = toml::from_str::<toml::Table>(&text) else {
        // Written atomically by `armgym train`: unreadable means damaged, and the run
        // restarts (see `inspect`).
        return Ok(());
    };
    // Resolved again by today's schema, so a key added since the run was written (at its
    // default) is no difference; a file that no longer resolves is compared as it stands.
    let stored = armgym_rl::run::resolve(doc.clone(), &file)
        .map(|r| r.document)
        .unwrap_or(doc);
    match first_difference(&stored, &run.resolved.document, "") {
        None => Ok(()),
        Some(key) => Err(SweepError::Input(format!(
            "{}: holds a run with another configuration (key `{key}` differs from the sweep's \
             run {}): move the folder away or change the sweep's `out`",
            file.display(),
            run.label()
        ))),
    }
}

/// Where a run stands, from its directory.
pub fn inspect(run: &Run) -> RunState {
    let dir = &run.dir;
    let config_ok = std::fs::read_to_string(dir.join("config.toml"))
        .ok()
        .and_then(|t| toml::from_str::<toml::Table>(&t).ok())
        .is_some();
    if !config_ok {
        return if dir.exists() {
            RunState::Restart
        } else {
            RunState::Fresh
        };
    }
    let trained = read_summary(dir, run.total_timesteps(), run.stops_at_criterion()).is_some();
    if trained && predictions_complete(run) {
        return RunState::Done;
    }
    if let Some(f) = read_failure(dir) {
        return RunState::Failed(f);
    }
    if trained {
        return RunState::Trained;
    }
    match latest_checkpoint(dir) {
        Some(c) => RunState::Resume(c),
        None => RunState::Restart,
    }
}

/// The failure record of a run directory, if one is there.
pub fn read_failure(run_dir: &Path) -> Option<FailRecord> {
    let text = std::fs::read_to_string(run_dir.join(FAILED_FILE)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Writes `bytes` to `path` atomically (the workspace's [`armgym_env::write_atomic`]).
///
/// # Errors
/// The file cannot be written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    armgym_env::write_atomic(path, bytes).map_err(io_err(path))
}

/// Records a failure in the run directory.
///
/// # Errors
/// The file cannot be written.
pub fn write_failure(run_dir: &Path, f: &FailRecord) -> Result<()> {
    let json = serde_json::to_vec_pretty(f).unwrap_or_default();
    write_atomic(&run_dir.join(FAILED_FILE), &json)
}

/// The last time step a run has logged (`progress.csv`'s last complete row), for progress
/// lines; 0 when nothing is logged yet.
pub fn logged_step(run_dir: &Path) -> u64 {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(run_dir.join("progress.csv")) else {
        return 0;
    };
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let start = len.saturating_sub(4096);
    if f.seek(SeekFrom::Start(start)).is_err() {
        return 0;
    }
    let mut tail = String::new();
    if f.read_to_string(&mut tail).is_err() {
        return 0;
    }
    tail.lines()
        .rev()
        .filter_map(|l| l.split(',').next()?.parse::<u64>().ok())
        .next()
        .unwrap_or(0)
}
