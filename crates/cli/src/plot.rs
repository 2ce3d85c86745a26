//! Small SVG charts on plotters' SVG backend (text as SVG `<text>`, no font files), and
//! `armgym plot RUN_DIR`: the learning curves of a run, `RUN_DIR/curves.svg`.
//!
//! The pieces are reusable: a [`Panel`] is one chart (title, axis labels, [`Series`]), and
//! [`render`] lays panels out in a grid and returns the SVG text. [`write_curves`] is what
//! `armgym plot` and the end of `armgym train` call.
//!
//! The curves come from the run's `progress.csv` (one row every `log_interval` episodes, SB3's
//! quantities: `rollout/success_rate`, `rollout/ep_rew_mean` and `rollout/ep_len_mean` are
//! already means over the last 100 episodes, THESIS_CODE.md §2.2) and, when the run evaluated,
//! `eval.csv` (`eval/success_rate`, `eval/mean_reward`, `eval/mean_ep_length`), both against
//! `time/total_timesteps`. The success panel carries the summary criterion as a dashed line:
//! `training.criterion` of the run's `config.toml`, else 0.98 for E1 and 0.80 for E2.

use crate::error::InputError;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid polyline.
    Line,
    /// A dashed polyline.
    Dashed,
    /// A polyline with a disc at every point.
    LineDots,
    /// A large cross at every point (targets).
    Cross,
}

/// One data series of a [`Panel`].
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (also the SVG text a reader can search for).
    pub label: String,
    /// Points `(x, y)`; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub mark: Mark,
}

impl Series {
    /// A series from its parts.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        mark: Mark,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            mark,
        }
    }
}

/// Where a panel's legend goes.
pub use plotters::prelude::SeriesLabelPosition as LegendPosition;

/// One chart.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// Label of the horizontal axis (with its unit).
    pub x_label: String,
    /// Label of the vertical axis (with its unit).
    pub y_label: String,
    /// The data, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Both axes at one scale (geometry), rather than each fitted to the data.
    pub equal_aspect: bool,
    /// Vertical range to show at least (e.g. `0..1` for rates); the data widen it.
    pub y_at_least: Option<(f64, f64)>,
    /// Legend corner.
    pub legend: LegendPosition,
}

impl Panel {
    /// An empty panel with the legend at the lower right.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            equal_aspect: false,
            y_at_least: None,
            legend: LegendPosition::LowerRight,
        }
    }
}

/// Margin around a chart and the label areas left of and below its plotting area (px).
const MARGIN: u32 = 12;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 64;
/// Height of a panel's title band (px), as plotters' `titled` takes it for a 16 px font.
const TITLE_BAND: u32 = 24;

/// Smallest and largest finite coordinate `k` (0: x, 1: y) over the panel's series.
fn bounds(panel: &Panel, k: usize) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &panel.series {
        for p in &s.points {
            let v = if k == 0 { p.0 } else { p.1 };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// `lo..hi` widened by 5 % on each side, and to at least `min_span`.
fn padded(lo: f64, hi: f64, min_span: f64) -> (f64, f64) {
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    (mid - 0.55 * span, mid + 0.55 * span)
}

/// Tick label with about three significant digits, without "-0".
fn tick(v: f64, step: f64) -> String {
    let decimals = if step > 0.0 && step.is_finite() {
        (1.0 - step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    let s = format!("{:.*}", decimals, v + 0.0);
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Renders `panels` in a grid of `columns` columns, each `panel_size` pixels, under `title`,
/// and returns the SVG document.
///
/// # Errors
/// When plotters cannot draw (it reports layout problems such as an area too small).
pub fn render(
    title: &str,
    panels: &[Panel],
    columns: usize,
    panel_size: (u32, u32),
) -> anyhow::Result<String> {
    let plot_err = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot draw the SVG: {e}");
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let cols_u32 = u32::try_from(columns).unwrap_or(1);
    let rows_u32 = u32::try_from(rows).unwrap_or(1);
    let size = (cols_u32 * panel_size.0, rows_u32 * panel_size.1 + 40);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(&e))?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| plot_err(&e))?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            draw_panel(panel, area).map_err(|e| plot_err(&e))?;
        }
        root.present().map_err(|e| plot_err(&e))?;
    }
    Ok(svg)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn draw_panel(panel: &Panel, area: &Area<'_>) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let area = area.titled(&panel.title, ("sans-serif", 16))?;
    let pw = f64::from(w.saturating_sub(2 * MARGIN + Y_LABELS).max(1));
    let ph = f64::from(h.saturating_sub(2 * MARGIN + X_LABELS + TITLE_BAND).max(1));
    let (x0, x1) = bounds(panel, 0).unwrap_or((0.0, 1.0));
    let (mut y0, mut y1) = bounds(panel, 1).unwrap_or((0.0, 1.0));
    if let Some((a, b)) = panel.y_at_least {
        y0 = y0.min(a);
        y1 = y1.max(b);
    }
    let (x_range, y_range) = if panel.equal_aspect {
        // One scale (units per pixel) for both axes: the larger need wins.
        let span = ((x1 - x0) / pw).max((y1 - y0) / ph).max(1e-6) * 1.1;
        let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (
            (xm - 0.5 * span * pw, xm + 0.5 * span * pw),
            (ym - 0.5 * span * ph, ym + 0.5 * span * ph),
        )
    } else {
        let min_x = (x1.abs().max(x0.abs()) * 1e-3).max(1e-9);
        let min_y = (y1.abs().max(y0.abs()) * 1e-3).max(1e-6);
        (padded(x0, x1, min_x), padded(y0, y1, min_y))
    };
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let x_step = (x_range.1 - x_range.0) / 6.0;
    let y_step = (y_range.1 - y_range.0) / 6.0;
    let fx = move |v: &f64| tick(*v, x_step);
    let fy = move |v: &f64| tick(*v, y_step);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    let mut labelled = false;
    for s in &panel.series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if pts.is_empty() {
            continue;
        }
        let c = s.color;
        let line = c.stroke_width(2);
        let anno = match s.mark {
            Mark::Line => chart.draw_series(std::iter::once(PathElement::new(pts, line)))?,
            Mark::Dashed => chart.draw_series(std::iter::once(DashedPathElement::new(
                pts,
                6,
                4,
                c.stroke_width(1),
            )))?,
            Mark::LineDots => {
                chart.draw_series(std::iter::once(PathElement::new(
                    pts.clone(),
                    c.stroke_width(1),
                )))?;
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?
            }
            Mark::Cross => {
                chart.draw_series(pts.iter().map(|&p| Cross::new(p, 6, c.stroke_width(2))))?
            }
        };
        if !s.label.is_empty() {
            labelled = true;
            let anno = anno.label(s.label.as_str());
            match s.mark {
                Mark::Line => anno.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                }),
                Mark::Dashed => anno.legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, c.stroke_width(1))
                }),
                Mark::LineDots => anno.legend(move |(x, y)| Circle::new((x + 9, y), 3, c.filled())),
                Mark::Cross => {
                    anno.legend(move |(x, y)| Cross::new((x + 9, y), 5, c.stroke_width(2)))
                }
            };
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(panel.legend.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    Ok(())
}

/// Colours (matplotlib's tab10, as the thesis's figures).
pub const BLUE: RGBColor = RGBColor(31, 119, 180);
/// Second colour.
pub const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// Fourth colour.
pub const RED: RGBColor = RGBColor(214, 39, 40);
/// Neutral colour (reference lines, control polygons).
pub const GREY: RGBColor = RGBColor(110, 110, 110);

/// A CSV file with a header row, as numbers by column name (empty or non-numeric cells are
/// `None`).
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<Option<f64>>>,
}

impl Table {
    /// Parses CSV text (comma-separated, no quoting: the trainer's logs).
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .map(|h| h.split(',').map(|c| c.trim().to_string()).collect())
            .unwrap_or_default();
        let rows = lines
            .map(|l| l.split(',').map(|c| c.trim().parse::<f64>().ok()).collect())
            .collect();
        Self { header, rows }
    }

    /// The `(x, y)` pairs of columns `x` and `y` where both are numbers; empty when either
    /// column is missing.
    pub fn xy(&self, x: &str, y: &str) -> Vec<(f64, f64)> {
        let find = |name: &str| self.header.iter().position(|h| h == name);
        let (Some(i), Some(j)) = (find(x), find(y)) else {
            return Vec::new();
        };
        self.rows
            .iter()
            .filter_map(|r| Some((r.get(i).copied()??, r.get(j).copied()??)))
            .collect()
    }
}

/// The success criterion of a run directory: the resolved experiment's (`training.criterion`,
/// else 0.98 E1 / 0.80 E2 by the environment's reward), or, when the experiment cannot be
/// resolved (a robot file moved), read from `config.toml` directly (`training.criterion`, else
/// by `environment.task`). `None` without a readable `config.toml`.
pub fn run_criterion(run_dir: &Path) -> Option<f64> {
    let file = run_dir.join("config.toml");
    let text = std::fs::read_to_string(&file).ok()?;
    let doc: toml::Table = toml::from_str(&text).ok()?;
    if let Ok(resolved) = armgym_rl::run::resolve(doc.clone(), &file) {
        if let Ok(spec) = armgym_rl::run::env_spec(&resolved) {
            return Some(armgym_rl::run::criterion(&resolved, &spec));
        }
    }
    let training = doc.get("training").and_then(|t| t.as_table());
    if let Some(c) = training.and_then(|t| t.get("criterion")) {
        return c.as_float().or_else(|| c.as_integer().map(|i| i as f64));
    }
    let task = doc
        .get("environment")
        .and_then(|e| e.get("task"))
        .and_then(|t| t.as_str())
        .unwrap_or("e1");
    Some(if task == "e2" { 0.80 } else { 0.98 })
}

/// The learning-curve panels of a run's logs: success rate (with the criterion line and the
/// evaluations), mean episode reward, mean episode length, each against the time step.
pub fn curve_panels(progress: &Table, eval: Option<&Table>, criterion: Option<f64>) -> Vec<Panel> {
    const X: &str = "time/total_timesteps";
    let x_label = "time step";
    let mut success = Panel::new("success rate", x_label, "success rate");
    success.y_at_least = Some((0.0, 1.0));
    let rate = progress.xy(X, "rollout/success_rate");
    let x_end = |pts: &[(f64, f64)]| pts.iter().map(|p| p.0).fold(f64::NAN, f64::max);
    let (first_x, last_x) = (
        rate.first().map_or(0.0, |p| p.0),
        x_end(&rate).max(eval.map_or(f64::NAN, |e| x_end(&e.xy(X, "eval/success_rate")))),
    );
    success.series.push(Series::new(
        "rollout/success_rate (last 100 episodes)",
        rate,
        BLUE,
        Mark::Line,
    ));
    if let Some(c) = criterion {
        let end = if last_x.is_finite() {
            last_x
        } else {
            first_x + 1.0
        };
        success.series.push(Series::new(
            format!("criterion {c}"),
            vec![(first_x.min(end), c), (end, c)],
            GREY,
            Mark::Dashed,
        ));
    }
    let mut reward = Panel::new("mean episode reward", x_label, "reward");
    reward.series.push(Series::new(
        "rollout/ep_rew_mean",
        progress.xy(X, "rollout/ep_rew_mean"),
        BLUE,
        Mark::Line,
    ));
    let mut length = Panel::new("mean episode length", x_label, "steps");
    length.legend = LegendPosition::UpperRight;
    length.series.push(Series::new(
        "rollout/ep_len_mean",
        progress.xy(X, "rollout/ep_len_mean"),
        BLUE,
        Mark::Line,
    ));
    if let Some(e) = eval {
        for (panel, col) in [
            (&mut success, "eval/success_rate"),
            (&mut reward, "eval/mean_reward"),
            (&mut length, "eval/mean_ep_length"),
        ] {
            let pts = e.xy(X, col);
            if !pts.is_empty() {
                panel
                    .series
                    .push(Series::new(col, pts, ORANGE, Mark::LineDots));
            }
        }
    }
    vec![success, reward, length]
}

/// Reads `RUN_DIR/progress.csv` (and `eval.csv`, `config.toml` when present) and returns the
/// learning-curve SVG.
///
/// # Errors
/// [`InputError`] naming `progress.csv` when it cannot be read or has no rows with
/// `time/total_timesteps`; drawing errors.
pub fn curves_svg(run_dir: &Path) -> anyhow::Result<String> {
    let file = run_dir.join("progress.csv");
    let text = std::fs::read_to_string(&file)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", file.display())))?;
    let progress = Table::parse(&text);
    if progress
        .xy("time/total_timesteps", "time/total_timesteps")
        .is_empty()
    {
        return Err(InputError(format!(
            "{}: no rows with a time/total_timesteps column",
            file.display()
        ))
        .into());
    }
    let eval = std::fs::read_to_string(run_dir.join("eval.csv"))
        .ok()
        .map(|t| Table::parse(&t));
    let panels = curve_panels(&progress, eval.as_ref(), run_criterion(run_dir));
    render(
        &format!("learning curves: {}", run_dir.display()),
        &panels,
        3,
        (520, 420),
    )
}

/// Writes `RUN_DIR/curves.svg` (see [`curves_svg`]) and returns its path.
///
/// # Errors
/// As [`curves_svg`], and the file's write error.
pub fn write_curves(run_dir: &Path) -> anyhow::Result<PathBuf> {
    let svg = curves_svg(run_dir)?;
    let path = run_dir.join("curves.svg");
    crate::files::write_atomic(&path, svg.as_bytes())?;
    Ok(path)
}

/// Arguments of `armgym plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// A run directory written by `armgym train` (reads progress.csv, eval.csv, config.toml).
    pub run_dir: PathBuf,
}

/// Runs `armgym plot`: writes the curves and prints `{"curves": PATH}`.
pub fn run(args: &PlotArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if !args.run_dir.is_dir() {
        return Err(InputError(format!(
            "RUN_DIR {}: not a directory",
            args.run_dir.display()
        ))
        .into());
    }
    let path = write_curves(&args.run_dir)?;
    let json = serde_json::json!({ "curves": path.display().to_string() });
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    Ok(())
}
