//! report.md: the thesis's tables with our figures (IQM and 95 % interval over seeds) beside
//! the published ones and a verdict, then every group's full statistics.

use crate::report::stats::{BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED};
use crate::report::thesis::{row_label, row_order, Table};
use crate::report::{Figure, GroupReport, Report};

/// A value of a metric as report.md writes it (the share of rows at the criterion in %, as
/// the thesis).
fn value(f: &Figure, x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if f.key == "fraction_at_criterion" {
        format!("{:.2} %", x * 100.0)
    } else {
        format!("{x:.*}", f.metric.decimals)
    }
}

fn thesis_value(f: &Figure, x: f64) -> String {
    value(f, x)
}

/// `IQM [lo, hi]`, with `≥` where censored values enter.
fn estimate(f: &Figure) -> String {
    let ge = if f.censored > 0 { "≥ " } else { "" };
    let e = &f.estimate;
    if e.n == 1 {
        format!("{ge}{}", value(f, e.iqm))
    } else {
        format!(
            "{ge}{} [{}, {}]",
            value(f, e.iqm),
            value(f, e.lo),
            value(f, e.hi)
        )
    }
}

/// A table cell: our estimate, the thesis's figure and the verdict.
fn cell(g: &GroupReport, table: Table, key: &str) -> String {
    let Some(f) = g.figure(key) else {
        return "–".into();
    };
    match (g.thesis(table, key), g.verdict(table, key)) {
        (Some(t), Some(v)) => format!(
            "{} · {} · **{}**{}",
            estimate(f),
            thesis_value(f, t),
            v.word(),
            if f.estimate.n == 1 { " (1 seed)" } else { "" }
        ),
        _ => estimate(f),
    }
}

fn reached(g: &GroupReport) -> String {
    let n = g.group.runs.len();
    let k = g
        .group
        .runs
        .iter()
        .filter(|r| r.values.get("first_step").is_some_and(|v| !v.censored))
        .count();
    format!("{k}/{n}")
}

fn rows_of(report: &Report, table: Table) -> Vec<&GroupReport> {
    let mut rows: Vec<&GroupReport> = report.groups.iter().filter(|g| g.rows_in(table)).collect();
    rows.sort_by_key(|g| (row_order(table, &g.group.row), g.group.name.clone()));
    rows
}

fn training_table(report: &Report, table: Table, out: &mut String) {
    let first = if matches!(table, Table::T5_4 | Table::T5_5) {
        "Algorithm"
    } else {
        "Robot"
    };
    out.push_str(&format!(
        "| {first} | group | n | reached | highest success | % of rows at criterion | mean reward | mean length | first step at criterion | wall time [s] |\n\
         |---|---|---|---|---|---|---|---|---|---|\n"
    ));
    for g in rows_of(report, table) {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row_label(table, &g.group.row),
            g.group.name,
            g.group.runs.len(),
            reached(g),
            cell(g, table, "max_success"),
            cell(g, table, "fraction_at_criterion"),
            cell(g, table, "mean_reward_from_criterion"),
            cell(g, table, "mean_length_from_criterion"),
            cell(g, table, "first_step"),
            cell(g, table, "wall_s"),
        ));
    }
}

/// The prediction table's policy cell of a group's delivered test: the averaged actor (DDPG's
/// and TD3's target actor, SAC's averaged actor) or the trained actor (SAC: its mean action),
/// with counts when the group's runs differ (runs whose validation chose the trained actor,
/// SAC runs trained before SAC kept an averaged actor).
fn delivered_label(runs: &[crate::report::runs::RunRecord]) -> String {
    use crate::state::Prediction;
    let averaged = runs
        .iter()
        .filter(|r| r.delivered == Prediction::TargetActor)
        .count();
    let sac = runs.iter().any(|r| r.algorithm.starts_with("SAC"));
    let (name, other) = if sac {
        ("averaged actor", "mean action")
    } else {
        ("target actor", "trained actor")
    };
    match averaged {
        0 => format!("delivered: {other}"),
        n if n == runs.len() => format!("delivered: {name}"),
        n => {
            let count = |k: usize| format!("{k} run{}", if k == 1 { "" } else { "s" });
            format!(
                "delivered: {name} ({}), {other} ({})",
                count(n),
                count(runs.len() - n)
            )
        }
    }
}

fn prediction_table(report: &Report, table: Table, out: &mut String) {
    out.push_str(
        "| Robot | group | policy | n | success rate | mean reward | mean episode length | mean abs. position error [m] |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for g in rows_of(report, table) {
        let delivered = delivered_label(&g.group.runs);
        let delivered = delivered.as_str();
        for (prefix, actor) in [
            ("predict", "thesis's way: trained actor"),
            ("predict_delivered", delivered),
        ] {
            let Some(n) = g.figure(&format!("{prefix}.success")).map(|f| f.estimate.n) else {
                continue;
            };
            let c = |m: &str| cell(g, table, &format!("{prefix}.{m}"));
            out.push_str(&format!(
                "| {} | {} | {actor} | {n} | {} | {} | {} | {} |\n",
                row_label(table, &g.group.row),
                g.group.name,
                c("success"),
                c("reward"),
                c("length"),
                c("position_error"),
            ));
        }
    }
}

/// report.md.
pub fn report_md(report: &Report, command: &str) -> String {
    let mut out = String::new();
    let runs: usize = report.groups.iter().map(|g| g.group.runs.len()).sum();
    out.push_str(&format!(
        "# armgym report\n\nGenerated by `{command}`: {runs} runs in {} groups.\n\n\
         Each cell: our interquartile mean (IQM) over the group's seeds with its 95 % \
         stratified-bootstrap percentile interval ({BOOTSTRAP_RESAMPLES} resamples, seed \
         {BOOTSTRAP_SEED}; Agarwal et al. 2021), then the thesis's figure and the verdict: \
         **beats** (interval entirely better), **within** (interval holds it), **misses** \
         (entirely worse). One seed gives a point, not an interval: its verdict says little. \
         Runs that never reached the criterion count with their length for the first step \
         (censored, marked ≥; `reached` shows how many did) and are left out of the figures \
         defined from the criterion on. Training figures come from `summary.json` and \
         `progress.csv`; prediction figures of two policies: the thesis's way \
         (`eval_prediction.txt`: the trained actor, acting as SB3's `predict` default, so SAC \
         samples) and the policy the run delivers, which `armgym eval` tests by default \
         (DDPG's and TD3's Polyak-averaged target actor, SAC's Polyak-averaged actor acting with \
         its mean action, `eval_prediction_target.txt`; a SAC run trained before SAC kept one: \
         its trained actor's mean action, `eval_prediction_deterministic.txt`): 100 targets, \
         seed 12345, sums over \
         the successes divided by 100 as the thesis. Wall time is this project's machine against \
         the thesis's. Full statistics (median, mean) are in the per-group section and \
         report.csv.\n\n",
        report.groups.len()
    ));
    for t in Table::ALL {
        if !report.groups.iter().any(|g| g.rows_in(t)) {
            continue;
        }
        out.push_str(&format!(
            "## Table {} — {}\n\n![interval plot](table_{}.svg)\n\n",
            t.number(),
            t.title(),
            t.number().replace('.', "_")
        ));
        if t.is_prediction() {
            prediction_table(report, t, &mut out);
        } else {
            training_table(report, t, &mut out);
        }
        out.push('\n');
    }
    out.push_str("## Every group\n\n");
    for g in &report.groups {
        out.push_str(&format!(
            "### {}\n\n{} on {}, {} — seeds {}; learning curves: [curves/{}.svg](curves/{}.svg); \
             {} (`predict_delivered`)\n\n\
             | metric | n | median | IQM | mean | 95 % interval of the IQM |\n|---|---|---|---|---|---|\n",
            g.group.name,
            g.group.algorithm,
            g.group.row.robot,
            g.group.row.task.to_uppercase(),
            g.group
                .runs
                .iter()
                .map(|r| r.seed.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            crate::report::plot::slug(&g.group.name),
            crate::report::plot::slug(&g.group.name),
            delivered_label(&g.group.runs),
        ));
        for f in &g.figures {
            let e = &f.estimate;
            let ge = if f.censored > 0 {
                format!(" ({} censored)", f.censored)
            } else {
                String::new()
            };
            out.push_str(&format!(
                "| {}{ge} | {} | {} | {} | {} | [{}, {}] |\n",
                f.key,
                e.n,
                value(f, e.median),
                value(f, e.iqm),
                value(f, e.mean),
                value(f, e.lo),
                value(f, e.hi)
            ));
        }
        out.push_str("\nRuns: ");
        out.push_str(
            &g.group
                .runs
                .iter()
                .map(|r| format!("`{}`", r.dir.display()))
                .collect::<Vec<_>>()
                .join(", "),
        );
        out.push_str("\n\n");
    }
    if !report.skipped.is_empty() {
        out.push_str("## Left out (incomplete run directories)\n\n");
        for (d, why) in &report.skipped {
            out.push_str(&format!("- `{}`: {why}\n", d.display()));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::runs::RunRecord;
    use crate::report::thesis::RowKey;
    use crate::state::Prediction;

    fn record(algorithm: &str, delivered: Prediction) -> RunRecord {
        RunRecord {
            dir: "runs/seed0".into(),
            seed: 0,
            total_timesteps: 100_000,
            group: "g".into(),
            group_key: "k".into(),
            row: RowKey {
                robot: "ur3".into(),
                task: "e1".into(),
                algorithm: algorithm.to_lowercase(),
                her: false,
            },
            algorithm: algorithm.into(),
            delivered,
            values: Default::default(),
            curve: Vec::new(),
        }
    }

    #[test]
    fn the_delivered_label_names_the_policy_and_counts_a_mixed_group() {
        use Prediction::{MeanAction, TargetActor};
        let label = |runs: &[(&str, Prediction)]| {
            let runs: Vec<RunRecord> = runs.iter().map(|&(a, p)| record(a, p)).collect();
            delivered_label(&runs)
        };
        assert_eq!(label(&[("TD3", TargetActor)]), "delivered: target actor");
        assert_eq!(
            label(&[("SAC", TargetActor), ("SAC", TargetActor)]),
            "delivered: averaged actor"
        );
        assert_eq!(label(&[("SAC", MeanAction)]), "delivered: mean action");
        assert_eq!(
            label(&[
                ("SAC", TargetActor),
                ("SAC", MeanAction),
                ("SAC", MeanAction)
            ]),
            "delivered: averaged actor (1 run), mean action (2 runs)"
        );
    }
}
