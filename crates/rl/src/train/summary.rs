//! What a run reports: the thesis's summary of its logged rows ([`TrainSummary`],
//! THESIS_CODE §2.2) and where the wall time went ([`TimeBreakdown`]).

use serde::{Deserialize, Serialize};

use crate::algorithms::UpdateTimes;
use crate::logging::LogRow;

/// The thesis's summary of a training log (THESIS_CODE §2.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainSummary {
    /// The criterion.
    pub criterion: f64,
    /// `total_timesteps` of the first row with success rate ≥ criterion.
    pub first_step_at_criterion: Option<u64>,
    /// Wall-clock seconds of training when that row was logged.
    pub first_time_at_criterion_s: Option<f64>,
    /// Fraction of rows with success rate ≥ criterion.
    pub fraction_at_criterion: f64,
    /// Mean `ep_rew_mean` from the first such row to the end.
    pub mean_reward_from_criterion: Option<f64>,
    /// Mean `ep_len_mean` from the first such row to the end.
    pub mean_length_from_criterion: Option<f64>,
    /// min |critic_loss| over rows.
    pub min_abs_critic_loss: Option<f64>,
    /// min |actor_loss| over rows.
    pub min_abs_actor_loss: Option<f64>,
    /// Rows logged.
    pub rows: usize,
    /// Success rate of the last row.
    pub final_success_rate: Option<f64>,
    /// Time steps done.
    pub total_timesteps: u64,
    /// Updates done.
    pub n_updates: u64,
    /// Wall-clock seconds of training (all sessions of a resumed run).
    pub elapsed_s: f64,
    /// Time steps per second.
    pub steps_per_s: f64,
    /// Where this session's wall time went (absent in summaries written before it existed).
    #[serde(default)]
    pub time_breakdown: Option<TimeBreakdown>,
    /// Which actor the run delivers as its policy, the one `eval` and `predict` load by
    /// default: the trainer writes [`crate::ActorWeights::delivered`] (`"target"`: the
    /// Polyak-averaged actor of DDPG, TD3 and SAC; `"online"` for SAC with
    /// `actor_average_tau = 0`), and [`crate::run::train`] then the one validation chose
    /// ([`crate::delivery`]). Absent in summaries written before it existed.
    #[serde(default)]
    pub policy_actor: Option<String>,
}

/// Seconds of wall time one training session spent in each part of the loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeBreakdown {
    /// Choosing actions (the actor's forward pass, exploration noise).
    pub act_s: f64,
    /// Stepping the environments.
    pub env_s: f64,
    /// Writing transitions into the replay buffer.
    pub replay_add_s: f64,
    /// Sampling minibatches (with HER relabelling).
    pub sample_s: f64,
    /// The updates, in all.
    pub update_s: f64,
    /// The updates, part by part.
    pub update: UpdateTimes,
    /// Evaluations on fresh targets.
    pub eval_s: f64,
    /// Checkpoints.
    pub checkpoint_s: f64,
    /// The whole session (the parts above plus logging and bookkeeping).
    pub total_s: f64,
}

/// THESIS_CODE §2.2 from logged rows (with wall times per row).
pub fn summarize(rows: &[LogRow], times: &[f64], criterion: f64) -> TrainSummary {
    let first = rows.iter().position(|r| r.success_rate >= criterion);
    let hits = rows.iter().filter(|r| r.success_rate >= criterion).count();
    let mean = |f: fn(&LogRow) -> f64| {
        first.map(|i| rows[i..].iter().map(f).sum::<f64>() / (rows.len() - i) as f64)
    };
    let min_abs = |f: fn(&LogRow) -> Option<f64>| {
        rows.iter()
            .filter_map(f)
            .map(f64::abs)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))))
    };
    TrainSummary {
        criterion,
        first_step_at_criterion: first.map(|i| rows[i].step),
        first_time_at_criterion_s: first.and_then(|i| times.get(i).copied()),
        fraction_at_criterion: if rows.is_empty() {
            0.0
        } else {
            hits as f64 / rows.len() as f64
        },
        mean_reward_from_criterion: mean(|r| r.ep_rew_mean),
        mean_length_from_criterion: mean(|r| r.ep_len_mean),
        min_abs_critic_loss: min_abs(|r| r.critic_loss),
        min_abs_actor_loss: min_abs(|r| r.actor_loss),
        rows: rows.len(),
        final_success_rate: rows.last().map(|r| r.success_rate),
        total_timesteps: 0,
        n_updates: 0,
        elapsed_s: 0.0,
        steps_per_s: 0.0,
        time_breakdown: None,
        policy_actor: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: u64, sr: f64, rew: f64, len: f64) -> LogRow {
        LogRow {
            step,
            episodes: 0,
            ep_rew_mean: rew,
            ep_len_mean: len,
            success_rate: sr,
            actor_loss: Some(-(step as f64)),
            critic_loss: Some(step as f64 * 0.1),
            ent_coef: None,
            fps: 0.0,
        }
    }

    #[test]
    fn summary_is_the_thesis_computation() {
        let rows = [
            row(100, 0.5, -2.0, 10.0),
            row(200, 0.99, -1.0, 6.0),
            row(300, 0.97, -0.5, 5.0),
            row(400, 1.0, -0.3, 4.0),
        ];
        let s = summarize(&rows, &[1.0, 2.0, 3.0, 4.0], 0.98);
        assert_eq!(s.first_step_at_criterion, Some(200));
        assert_eq!(s.first_time_at_criterion_s, Some(2.0));
        assert_eq!(s.fraction_at_criterion, 0.5);
        assert!((s.mean_reward_from_criterion.unwrap() - (-1.8 / 3.0)).abs() < 1e-12);
        assert!((s.mean_length_from_criterion.unwrap() - 5.0).abs() < 1e-12);
        assert_eq!(s.min_abs_critic_loss, Some(10.0));
        assert_eq!(s.min_abs_actor_loss, Some(100.0));
        let none = summarize(&rows, &[], 1.5);
        assert_eq!(none.first_step_at_criterion, None);
        assert_eq!(none.fraction_at_criterion, 0.0);
    }
}
