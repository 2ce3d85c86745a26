//! The report's SVG plots, drawn with the workspace's plotting module (`armgym_report::plot`):
//! learning curves per group (median and 95 % band across seeds, each seed faint) and an
//! interval plot per thesis table (per row our IQM with its 95 % interval, the thesis's figure
//! as a red cross).

use std::path::Path;

use armgym_report::plot::{self, Band, Mark, Panel, Series};

use crate::error::{Result, SweepError};
use crate::report::curves::band;
use crate::report::runs::CurvePoint;
use crate::report::thesis::{row_label, row_order, Table};
use crate::report::{Group, GroupReport, Report};

/// A group name as a file name: `ur3_e1_td3/default` → `ur3_e1_td3__default`.
pub fn slug(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            '/' => "__".to_string(),
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_' | '+') => c.to_string(),
            _ => "_".to_string(),
        })
        .collect()
}

fn draw_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Backend(format!("{}: cannot draw: {e}", path.display()))
}

/// A quantity of a logged row.
type Quantity = fn(&CurvePoint) -> f64;

/// `curves/<group>.svg`: success rate, mean reward and mean length against the time step.
///
/// # Errors
/// The file cannot be drawn or written.
pub fn curves_svg(group: &Group, path: &Path) -> Result<()> {
    let runs: Vec<&[CurvePoint]> = group.runs.iter().map(|r| r.curve.as_slice()).collect();
    let quantities: [(&str, &str, Quantity); 3] = [
        ("success rate", "success rate", |p| p.success),
        ("mean episode reward", "reward", |p| p.reward),
        ("mean episode length", "steps", |p| p.length),
    ];
    let mut panels = Vec::new();
    for (title, y, f) in quantities {
        let mut p = Panel::new(title, "time step", y);
        if title == "success rate" {
            p.y_at_least = Some((0.0, 1.0));
        }
        for c in &runs {
            let pts = c.iter().map(|q| (q.step, f(q))).collect();
            p.series.push(Series::new("", pts, plot::GREY, Mark::Line));
        }
        let b = band(&runs, f);
        let xs = b.steps.iter().copied();
        p.bands.push(Band::new(
            "95 % interval of the median",
            xs.clone().zip(b.lo.iter().copied()).collect(),
            xs.clone().zip(b.hi.iter().copied()).collect(),
            plot::BLUE,
        ));
        p.series.push(Series::new(
            format!("median over {} seeds", runs.len()),
            xs.zip(b.median.iter().copied()).collect(),
            plot::BLUE,
            Mark::Line,
        ));
        panels.push(p);
    }
    let svg = plot::render(&group.name, &panels, 3, (460, 380)).map_err(|e| draw_err(path, e))?;
    crate::state::write_atomic(path, svg.as_bytes())
}

/// The metrics an interval plot shows for a table.
fn table_metrics(table: Table) -> Vec<(&'static str, &'static str)> {
    if table.is_prediction() {
        vec![
            (
                "predict.position_error",
                "position error [m], the thesis's way",
            ),
            (
                "predict_delivered.position_error",
                "position error [m], delivered policy",
            ),
            ("predict.reward", "mean reward, the thesis's way"),
            ("predict.length", "episode length, the thesis's way"),
        ]
    } else {
        vec![
            ("fraction_at_criterion", "share of rows at criterion"),
            ("mean_reward_from_criterion", "mean reward from criterion"),
            ("mean_length_from_criterion", "mean length from criterion"),
            ("first_step", "first step at criterion"),
        ]
    }
}

/// `table_<N>.svg`: per metric a panel with one line per row (y = −row): our interval, IQM
/// (dot), the thesis's figure (red cross); the legend names the rows.
///
/// # Errors
/// The file cannot be drawn or written.
pub fn table_svg(report: &Report, table: Table, path: &Path) -> Result<()> {
    let mut rows: Vec<&GroupReport> = report.groups.iter().filter(|g| g.rows_in(table)).collect();
    rows.sort_by_key(|g| (row_order(table, &g.group.row), g.group.name.clone()));
    let mut panels = Vec::new();
    for (key, title) in table_metrics(table) {
        let mut p = Panel::new(title, title, "row (legend)");
        let mut thesis_labelled = false;
        for (i, g) in rows.iter().enumerate() {
            let y = -(i as f64);
            let color = plot::PALETTE[i % plot::PALETTE.len()];
            if let Some(f) = g.figure(key) {
                let e = f.estimate;
                p.series.push(Series::new(
                    format!(
                        "{}: {} ({})",
                        i + 1,
                        row_label(table, &g.group.row),
                        g.group.name
                    ),
                    vec![(e.lo, y), (e.hi, y)],
                    color,
                    Mark::Line,
                ));
                p.series
                    .push(Series::new("", vec![(e.iqm, y)], color, Mark::Dots));
            }
            if let Some(t) = g.thesis(table, key) {
                let label = if thesis_labelled { "" } else { "thesis" };
                thesis_labelled = true;
                p.series
                    .push(Series::new(label, vec![(t, y)], plot::RED, Mark::Cross));
            }
        }
        p.y_at_least = Some((-(rows.len() as f64), 1.0));
        panels.push(p);
    }
    let height = 260 + 22 * rows.len() as u32;
    let svg = plot::render(
        &format!(
            "Table {}: {} (IQM and 95 % interval; thesis ×)",
            table.number(),
            table.title()
        ),
        &panels,
        2,
        (720, height),
    )
    .map_err(|e| draw_err(path, e))?;
    crate::state::write_atomic(path, svg.as_bytes())
}
