//! When the trainer collects and when it trains: SB3's `train_freq`, `learning_starts`,
//! `gradient_steps`.

use serde::{Deserialize, Serialize};

/// How often to train: every `n` environment steps or every `n` finished episodes (SB3
/// `train_freq`). In a configuration file: `train_freq = 1` (steps) or
/// `train_freq = [1, "episode"]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "TrainFreqRepr", into = "TrainFreqRepr")]
pub enum TrainFreq {
    /// Train after every `n` vectorised steps.
    Steps(usize),
    /// Train after every `n` finished episodes (of any environment copy).
    Episodes(usize),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum TrainFreqRepr {
    Steps(usize),
    WithUnit(usize, String),
}

impl TryFrom<TrainFreqRepr> for TrainFreq {
    type Error = String;
    fn try_from(value: TrainFreqRepr) -> std::result::Result<Self, Self::Error> {
        let freq = match value {
            TrainFreqRepr::Steps(n) => TrainFreq::Steps(n),
            TrainFreqRepr::WithUnit(n, unit) => match unit.as_str() {
                "step" | "steps" => TrainFreq::Steps(n),
                "episode" | "episodes" => TrainFreq::Episodes(n),
                other => {
                    return Err(format!(
                        "train_freq: unit must be \"step\" or \"episode\", got \"{other}\""
                    ))
                }
            },
        };
        match freq {
            TrainFreq::Steps(0) | TrainFreq::Episodes(0) => {
                Err("train_freq: the frequency must be at least 1".into())
            }
            _ => Ok(freq),
        }
    }
}

impl From<TrainFreq> for TrainFreqRepr {
    fn from(value: TrainFreq) -> Self {
        match value {
            TrainFreq::Steps(n) => TrainFreqRepr::Steps(n),
            TrainFreq::Episodes(n) => TrainFreqRepr::WithUnit(n, "episode".into()),
        }
    }
}

/// The parts of a configuration a trainer needs to drive an algorithm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Replay capacity in transitions.
    pub buffer_size: usize,
    /// Environment steps (summed over copies) with random actions before learning starts.
    pub learning_starts: usize,
    /// Minibatch size.
    pub batch_size: usize,
    /// How often to train.
    pub train_freq: TrainFreq,
    /// Updates per training round; `-1`: as many as environment steps were collected since the
    /// last round (SB3 `gradient_steps = -1`).
    pub gradient_steps: i64,
}
