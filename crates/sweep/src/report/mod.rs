//! `armgym report`: run directories grouped by experiment and variant; per group and metric
//! n, median, interquartile mean, mean and a 95 % stratified-bootstrap interval of the IQM,
//! beside the thesis's published figure with a verdict; report.md, report.csv, runs.csv,
//! learning curves and interval plots (SVG).
//!
//! Runs that never reached the training criterion are right-censored for the first step at
//! the criterion: they count with their length (a lower bound), the report marks such figures
//! with `≥` and shows how many runs reached the criterion, and a lower-is-better verdict on a
//! censored figure is only ever "misses" or "undecided". Figures defined only from the
//! criterion on (mean reward and length) leave such runs out (their n is smaller).

pub mod csv;
pub mod curves;
pub mod markdown;
pub mod metric;
pub mod plot;
pub mod runs;
pub mod stats;
pub mod thesis;
pub mod verdict;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{io_err, Result, SweepError};
use metric::{Metric, PREDICTION, TRAINING};
use runs::RunRecord;
use stats::Estimate;
use thesis::{PredictionRow, RowKey, Table, TrainingRow};
use verdict::Verdict;

/// Time steps of the thesis's runs: training figures of other lengths are not compared.
pub const THESIS_STEPS: u64 = 100_000;

/// The runs of one group.
#[derive(Clone, Debug)]
pub struct Group {
    /// The group's name (`experiment/variant`).
    pub name: String,
    /// What its runs are.
    pub row: RowKey,
    /// The algorithm as the thesis names it.
    pub algorithm: String,
    /// Its runs, by seed.
    pub runs: Vec<RunRecord>,
}

/// One metric of one group.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The metric's key in report.csv.
    pub key: String,
    /// The metric.
    pub metric: Metric,
    /// The estimate over the group's runs that have the value.
    pub estimate: Estimate,
    /// Values that are censored (never reached the criterion).
    pub censored: usize,
}

/// A group with its figures and the thesis rows it compares with.
#[derive(Clone, Debug)]
pub struct GroupReport {
    /// The group.
    pub group: Group,
    /// Its figures by key, in the metrics' order.
    pub figures: Vec<Figure>,
    /// The training tables it belongs to.
    pub training: Vec<(Table, TrainingRow)>,
    /// The prediction table it belongs to.
    pub prediction: Option<(Table, PredictionRow)>,
}

impl GroupReport {
    /// The figure of a metric key.
    pub fn figure(&self, key: &str) -> Option<&Figure> {
        self.figures.iter().find(|f| f.key == key)
    }

    /// The thesis's figure for a metric key in a table, if published.
    pub fn thesis(&self, table: Table, key: &str) -> Option<f64> {
        if table.is_prediction() {
            let (_, p) = self.prediction.filter(|(t, _)| *t == table)?;
            let m = key.split_once('.').map(|(_, m)| m)?;
            return Some(match m {
                "success" => p.success,
                "reward" => p.reward,
                "length" => p.length,
                _ => p.position_error,
            });
        }
        let (_, r) = self.training.iter().find(|(t, _)| *t == table)?;
        match key {
            "first_step" => r.first_step,
            "fraction_at_criterion" => Some(r.fraction_at_criterion),
            "mean_reward_from_criterion" => Some(r.mean_reward),
            "mean_length_from_criterion" => Some(r.mean_length),
            "max_success" => Some(r.max_success),
            "wall_s" => r.wall_s,
            _ => None,
        }
    }

    /// The verdict on a metric against a table's figure.
    pub fn verdict(&self, table: Table, key: &str) -> Option<Verdict> {
        let t = self.thesis(table, key)?;
        let f = self.figure(key)?;
        if !table.is_prediction()
            && self
                .group
                .runs
                .iter()
                .any(|r| r.total_timesteps != THESIS_STEPS)
        {
            return Some(Verdict::OtherLength);
        }
        // Wall time: the thesis's ran on other hardware; compared all the same, as being
        // faster is the project's goal.
        Some(verdict::verdict(
            f.estimate.lo,
            f.estimate.hi,
            t,
            f.metric.better,
            f.censored > 0,
        ))
    }
}

/// A whole report.
#[derive(Clone, Debug)]
pub struct Report {
    /// Groups, by name.
    pub groups: Vec<GroupReport>,
    /// Run directories left out, with why.
    pub skipped: Vec<(PathBuf, String)>,
}

/// Groups runs whose configurations are equal but for seed and bookkeeping; a group is named
/// by its first run's group name (made unique with `#2`, `#3`… if two groups share one).
pub fn group_runs(runs: Vec<RunRecord>) -> Vec<Group> {
    let mut by_key: BTreeMap<String, Vec<RunRecord>> = BTreeMap::new();
    for r in runs {
        by_key.entry(r.group_key.clone()).or_default().push(r);
    }
    let mut groups: Vec<Group> = by_key
        .into_values()
        .map(|mut rs| {
            rs.sort_by(|a, b| (a.seed, &a.dir).cmp(&(b.seed, &b.dir)));
            let mut names: Vec<&String> = rs.iter().map(|r| &r.group).collect();
            names.sort();
            Group {
                name: names[0].clone(),
                row: rs[0].row.clone(),
                algorithm: rs[0].algorithm.clone(),
                runs: rs,
            }
        })
        .collect();
    groups.sort_by(|a, b| a.name.cmp(&b.name));
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for g in &mut groups {
        let c = seen.entry(g.name.clone()).or_default();
        *c += 1;
        if *c > 1 {
            g.name = format!("{}#{c}", g.name);
        }
    }
    groups
}

/// Every metric key a report gives, with its metric.
pub fn metric_keys() -> Vec<(String, Metric)> {
    let mut out: Vec<(String, Metric)> = TRAINING.iter().map(|m| (m.key.to_string(), *m)).collect();
    for prefix in ["predict", "predict_delivered"] {
        for m in PREDICTION {
            out.push((format!("{prefix}.{}", m.key), m));
        }
    }
    out
}

/// The figures of a group.
pub fn figures(group: &Group) -> Vec<Figure> {
    metric_keys()
        .into_iter()
        .filter_map(|(key, metric)| {
            let vals: Vec<&runs::Value> = group
                .runs
                .iter()
                .filter_map(|r| r.values.get(&key))
                .collect();
            if vals.is_empty() {
                return None;
            }
            let xs: Vec<f64> = vals.iter().map(|v| v.x).collect();
            Some(Figure {
                censored: vals.iter().filter(|v| v.censored).count(),
                estimate: Estimate::of(&xs),
                key,
                metric,
            })
        })
        .collect()
}

/// Reads the run directories under `roots` and computes the report.
///
/// # Errors
/// A root that is not a folder, an unreadable configuration, no complete run at all.
pub fn build(roots: &[PathBuf]) -> Result<Report> {
    let mut records = Vec::new();
    let mut skipped = Vec::new();
    for dir in runs::find_runs(roots)? {
        match runs::read_run(&dir)? {
            Ok(r) => records.push(r),
            Err(why) => skipped.push((dir, why)),
        }
    }
    if records.is_empty() {
        let list: Vec<String> = roots.iter().map(|r| r.display().to_string()).collect();
        return Err(SweepError::Input(format!(
            "{}: no complete run directory (config.toml, summary.json and {}){}",
            list.join(", "),
            crate::state::PREDICTION_FILE,
            if skipped.is_empty() {
                String::new()
            } else {
                format!("; {} incomplete", skipped.len())
            }
        )));
    }
    let groups = group_runs(records)
        .into_iter()
        .map(|g| GroupReport {
            figures: figures(&g),
            training: thesis::training_rows(&g.row),
            prediction: thesis::prediction_row(&g.row),
            group: g,
        })
        .collect();
    Ok(Report { groups, skipped })
}

/// Writes report.md, report.csv, runs.csv, `curves/<group>.svg` and `table_<N>.svg` into
/// `out`; returns the files written.
///
/// # Errors
/// A file cannot be written or a plot cannot be drawn.
pub fn write(report: &Report, out: &Path, command: &str) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).map_err(io_err(out))?;
    let mut files = Vec::new();
    let mut put = |name: &str, text: String| -> Result<()> {
        let p = out.join(name);
        crate::state::write_atomic(&p, text.as_bytes())?;
        files.push(p);
        Ok(())
    };
    put("report.md", markdown::report_md(report, command))?;
    put("report.csv", csv::report_csv(report))?;
    put("runs.csv", csv::runs_csv(report))?;
    let curves_dir = out.join("curves");
    std::fs::create_dir_all(&curves_dir).map_err(io_err(&curves_dir))?;
    for g in &report.groups {
        let p = curves_dir.join(format!("{}.svg", plot::slug(&g.group.name)));
        plot::curves_svg(&g.group, &p)?;
        files.push(p);
    }
    for t in Table::ALL {
        if report.groups.iter().any(|g| g.rows_in(t)) {
            let p = out.join(format!("table_{}.svg", t.number().replace('.', "_")));
            plot::table_svg(report, t, &p)?;
            files.push(p);
        }
    }
    Ok(files)
}

impl GroupReport {
    /// Whether the group has a row in the table.
    pub fn rows_in(&self, table: Table) -> bool {
        self.training.iter().any(|(t, _)| *t == table)
            || self.prediction.is_some_and(|(t, _)| t == table)
    }
}
