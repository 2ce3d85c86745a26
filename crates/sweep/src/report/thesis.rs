//! The thesis's published results, Tables 5.4–5.9 (SPEC.md §8; the full tables as printed in
//! /work/shared/seed/thesis.txt, chapter 5.5), as data.

/// Which thesis table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Table {
    /// 5.4: UR3, E1, six algorithms, training.
    T5_4,
    /// 5.5: UR3, E2, six algorithms, training.
    T5_5,
    /// 5.6: six robots, E1, TD3, training.
    T5_6,
    /// 5.7: six robots, E2, DDPG, training.
    T5_7,
    /// 5.8: six robots, E1, TD3, prediction test.
    T5_8,
    /// 5.9: six robots, E2, DDPG, prediction test.
    T5_9,
}

impl Table {
    /// All tables in order.
    pub const ALL: [Table; 6] = [
        Table::T5_4,
        Table::T5_5,
        Table::T5_6,
        Table::T5_7,
        Table::T5_8,
        Table::T5_9,
    ];

    /// `5.4` …
    pub fn number(self) -> &'static str {
        match self {
            Table::T5_4 => "5.4",
            Table::T5_5 => "5.5",
            Table::T5_6 => "5.6",
            Table::T5_7 => "5.7",
            Table::T5_8 => "5.8",
            Table::T5_9 => "5.9",
        }
    }

    /// The table's caption, shortened.
    pub fn title(self) -> &'static str {
        match self {
            Table::T5_4 => "UR3, E1 (criterion 0.98): training, six algorithms",
            Table::T5_5 => "UR3, E2 (criterion 0.8): training, six algorithms",
            Table::T5_6 => "Six robots, E1, TD3 (criterion 0.98): training",
            Table::T5_7 => "Six robots, E2, DDPG (criterion 0.8): training",
            Table::T5_8 => "Six robots, E1, TD3: prediction test, 100 targets",
            Table::T5_9 => "Six robots, E2, DDPG: prediction test, 100 targets",
        }
    }

    /// Whether it is a prediction-test table.
    pub fn is_prediction(self) -> bool {
        matches!(self, Table::T5_8 | Table::T5_9)
    }
}

/// What a run is, as the thesis's tables key their rows.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RowKey {
    /// Robot file stem: `ur3`, `irb120`, `irb120_linear`, `irb14000_left`, `irb14000_right`,
    /// `epson_ls3`.
    pub robot: String,
    /// `e1` or `e2`.
    pub task: String,
    /// `td3`, `ddpg`, `sac`.
    pub algorithm: String,
    /// With hindsight experience replay.
    pub her: bool,
}

/// One published row of a training table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainingRow {
    /// The highest rolling success rate logged (the right end of "Success Rate 0.98 – 1.0").
    pub max_success: f64,
    /// "Percentage of Successful Targets" as a fraction: the share of logged rows at or above
    /// the criterion.
    pub fraction_at_criterion: f64,
    /// Mean reward per episode from the first row at the criterion on.
    pub mean_reward: f64,
    /// Mean episode length from then on.
    pub mean_length: f64,
    /// First time step at the criterion, where published (UR3 TD3 E1 only: 9 395).
    pub first_step: Option<f64>,
    /// Wall seconds of the run, where published (UR3 TD3 E1 only: 23 889 s).
    pub wall_s: Option<f64>,
}

/// One published row of a prediction table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PredictionRow {
    /// Success rate over 100 targets.
    pub success: f64,
    /// Mean reward (sum over successes / 100).
    pub reward: f64,
    /// Mean episode length (sum over successes / 100).
    pub length: f64,
    /// Mean absolute position error [m] (sum over successes / 100).
    pub position_error: f64,
}

/// The robots in the tables' order, with the thesis's names.
pub const ROBOTS: [(&str, &str); 6] = [
    ("ur3", "Universal Robots UR3"),
    ("irb120", "ABB IRB 120"),
    ("irb120_linear", "ABB IRB 120 Ext."),
    ("irb14000_left", "ABB IRB 14000 (L)"),
    ("irb14000_right", "ABB IRB 14000 (R)"),
    ("epson_ls3", "Epson LS3-B401S"),
];

/// The algorithms of Tables 5.4/5.5 in order, with the thesis's names.
pub const ALGORITHMS: [(&str, bool, &str); 6] = [
    ("ddpg", false, "DDPG"),
    ("ddpg", true, "DDPG + HER"),
    ("sac", false, "SAC"),
    ("sac", true, "SAC + HER"),
    ("td3", false, "TD3"),
    ("td3", true, "TD3 + HER"),
];

const fn tr(max_success: f64, pct: f64, mean_reward: f64, mean_length: f64) -> TrainingRow {
    TrainingRow {
        max_success,
        fraction_at_criterion: pct / 100.0,
        mean_reward,
        mean_length,
        first_step: None,
        wall_s: None,
    }
}

const UR3_TD3_E1: TrainingRow = TrainingRow {
    first_step: Some(9395.0),
    wall_s: Some(23889.0),
    ..tr(1.0, 96.61, -0.386, 5.298)
};

/// Table 5.4 (E1) and 5.5 (E2) rows in [`ALGORITHMS`]' order.
const UR3_E1: [TrainingRow; 6] = [
    tr(1.0, 95.86, -0.388, 5.299),
    tr(1.0, 89.83, -0.387, 5.431),
    tr(1.0, 96.52, -0.408, 5.682),
    tr(1.0, 94.85, -0.407, 5.701),
    UR3_TD3_E1,
    tr(1.0, 78.73, -0.395, 5.720),
];
const UR3_E2: [TrainingRow; 6] = [
    tr(0.97, 95.01, -0.710, 5.866),
    tr(0.96, 86.72, -0.711, 5.944),
    tr(0.85, 5.048, -0.709, 5.684),
    tr(0.88, 19.07, -0.713, 5.844),
    tr(0.96, 89.59, -0.711, 5.901),
    tr(0.94, 81.99, -0.718, 6.146),
];
/// Table 5.6 (TD3, E1) and 5.7 (DDPG, E2) in [`ROBOTS`]' order.
const ROBOTS_E1: [TrainingRow; 6] = [
    UR3_TD3_E1,
    tr(1.0, 84.32, -0.602, 6.073),
    tr(1.0, 87.65, -0.637, 6.647),
    tr(1.0, 94.51, -0.256, 4.593),
    tr(1.0, 91.69, -0.256, 4.608),
    tr(1.0, 94.39, -0.064, 2.474),
];
const ROBOTS_E2: [TrainingRow; 6] = [
    tr(0.97, 95.01, -0.710, 5.866),
    tr(0.98, 95.26, -0.874, 6.609),
    tr(0.98, 96.83, -1.031, 8.041),
    tr(0.97, 94.85, -0.503, 5.356),
    tr(0.96, 92.14, -0.499, 5.227),
    tr(0.99, 98.19, -0.396, 5.040),
];

const fn pr(success: f64, reward: f64, length: f64, position_error: f64) -> PredictionRow {
    PredictionRow {
        success,
        reward,
        length,
        position_error,
    }
}

/// Table 5.8 (TD3, E1) and 5.9 (DDPG, E2) in [`ROBOTS`]' order.
const PRED_E1: [PredictionRow; 6] = [
    pr(1.0, -0.365, 4.94, 0.0024),
    pr(1.0, -0.501, 5.26, 0.0055),
    pr(1.0, -0.502, 5.16, 0.0061),
    pr(1.0, -0.233, 4.21, 0.0024),
    pr(1.0, -0.228, 4.13, 0.0028),
    pr(1.0, -0.059, 2.32, 0.0030),
];
const PRED_E2: [PredictionRow; 6] = [
    pr(1.0, -0.711, 6.04, 0.0058),
    pr(1.0, -0.859, 6.45, 0.0023),
    pr(1.0, -0.945, 6.98, 0.0065),
    pr(1.0, -0.471, 5.15, 0.0040),
    pr(1.0, -0.470, 5.12, 0.0032),
    pr(1.0, -0.374, 4.79, 0.0027),
];

fn robot_index(robot: &str) -> Option<usize> {
    ROBOTS.iter().position(|(r, _)| *r == robot)
}

/// The row's label in a table: the algorithm (5.4/5.5) or the robot (5.6–5.9).
pub fn row_label(table: Table, key: &RowKey) -> String {
    match table {
        Table::T5_4 | Table::T5_5 => ALGORITHMS
            .iter()
            .find(|(a, h, _)| *a == key.algorithm && *h == key.her)
            .map(|(_, _, n)| n.to_string())
            .unwrap_or_else(|| key.algorithm.to_uppercase()),
        _ => robot_index(&key.robot)
            .map(|i| ROBOTS[i].1.to_string())
            .unwrap_or_else(|| key.robot.clone()),
    }
}

/// The position of a row in its table (for ordering), if the table has it.
pub fn row_order(table: Table, key: &RowKey) -> Option<usize> {
    match table {
        Table::T5_4 | Table::T5_5 => ALGORITHMS
            .iter()
            .position(|(a, h, _)| *a == key.algorithm && *h == key.her),
        _ => robot_index(&key.robot),
    }
}

/// The training tables a run belongs to, with their published row.
pub fn training_rows(key: &RowKey) -> Vec<(Table, TrainingRow)> {
    let mut out = Vec::new();
    let alg = ALGORITHMS
        .iter()
        .position(|(a, h, _)| *a == key.algorithm && *h == key.her);
    if key.robot == "ur3" {
        if let Some(i) = alg {
            match key.task.as_str() {
                "e1" => out.push((Table::T5_4, UR3_E1[i])),
                "e2" => out.push((Table::T5_5, UR3_E2[i])),
                _ => {}
            }
        }
    }
    if let Some(r) = robot_index(&key.robot) {
        match (key.task.as_str(), key.algorithm.as_str(), key.her) {
            ("e1", "td3", false) => out.push((Table::T5_6, ROBOTS_E1[r])),
            ("e2", "ddpg", false) => out.push((Table::T5_7, ROBOTS_E2[r])),
            _ => {}
        }
    }
    out
}

/// The prediction table a run belongs to, with its published row.
pub fn prediction_row(key: &RowKey) -> Option<(Table, PredictionRow)> {
    let r = robot_index(&key.robot)?;
    match (key.task.as_str(), key.algorithm.as_str(), key.her) {
        ("e1", "td3", false) => Some((Table::T5_8, PRED_E1[r])),
        ("e2", "ddpg", false) => Some((Table::T5_9, PRED_E2[r])),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(robot: &str, task: &str, alg: &str, her: bool) -> RowKey {
        RowKey {
            robot: robot.into(),
            task: task.into(),
            algorithm: alg.into(),
            her,
        }
    }

    #[test]
    fn rows_match_spec_section_8() {
        // SPEC.md §8: UR3 TD3 E1 96.61 %, −0.386, 5.298, first step 9 395.
        let t = training_rows(&key("ur3", "e1", "td3", false));
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].0, Table::T5_4);
        assert_eq!(t[1].0, Table::T5_6);
        assert!((t[0].1.fraction_at_criterion - 0.9661).abs() < 1e-12);
        assert_eq!(t[0].1.first_step, Some(9395.0));
        // SAC on E2: 5.05 %.
        let s = training_rows(&key("ur3", "e2", "sac", false));
        assert!((s[0].1.fraction_at_criterion - 0.05048).abs() < 1e-12);
        // Epson E2 DDPG prediction: 0.0027 m.
        let p = prediction_row(&key("epson_ls3", "e2", "ddpg", false)).unwrap();
        assert_eq!(p.0, Table::T5_9);
        assert_eq!(p.1.position_error, 0.0027);
        assert!(prediction_row(&key("ur3", "e1", "sac", false)).is_none());
        assert!(training_rows(&key("irb120", "e1", "sac", false)).is_empty());
    }
}
