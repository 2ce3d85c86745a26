//! The metrics a report gives per group: the training summary and the prediction test.

/// Which way is better.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Better {
    /// Larger values are better.
    Higher,
    /// Smaller values are better.
    Lower,
    /// No direction (e.g. wall time on another machine is not compared).
    Neither,
}

/// One metric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metric {
    /// Column name in report.csv (`first_step`, `predict.position_error`, …).
    pub key: &'static str,
    /// Heading in report.md.
    pub label: &'static str,
    /// Which way is better.
    pub better: Better,
    /// Decimals in report.md.
    pub decimals: usize,
}

const fn m(key: &'static str, label: &'static str, better: Better, decimals: usize) -> Metric {
    Metric {
        key,
        label,
        better,
        decimals,
    }
}

/// The training metrics, from `summary.json` and `progress.csv`.
pub const TRAINING: [Metric; 9] = [
    m("first_step", "first step at criterion", Better::Lower, 0),
    m("first_time", "wall time to criterion [s]", Better::Lower, 1),
    m(
        "fraction_at_criterion",
        "share of rows at criterion",
        Better::Higher,
        4,
    ),
    m(
        "mean_reward_from_criterion",
        "mean reward from criterion",
        Better::Higher,
        3,
    ),
    m(
        "mean_length_from_criterion",
        "mean length from criterion",
        Better::Lower,
        3,
    ),
    m("max_success", "highest success rate", Better::Higher, 2),
    m("final_success", "final success rate", Better::Higher, 2),
    m("wall_s", "wall time [s]", Better::Lower, 0),
    m("steps_per_s", "steps per second", Better::Higher, 0),
];

/// The prediction-test metrics of one policy; `predict.` (the thesis's way: the trained actor,
/// SAC sampling) or `predict_delivered.` (the delivered policy: DDPG's/TD3's target actor,
/// SAC's averaged actor, or a SAC run's mean action where it has none) prefixes them in
/// report.csv.
pub const PREDICTION: [Metric; 4] = [
    m("success", "success rate", Better::Higher, 2),
    m("reward", "mean reward", Better::Higher, 3),
    m("length", "mean episode length", Better::Lower, 2),
    m(
        "position_error",
        "mean abs. position error [m]",
        Better::Lower,
        4,
    ),
];

/// The prediction file's JSON key of a prediction metric.
pub fn prediction_json_key(metric: &str) -> &'static str {
    match metric {
        "success" => "success_rate",
        "reward" => "mean_reward",
        "length" => "mean_episode_length",
        _ => "mean_abs_position_error",
    }
}
