//! `armgym workspace`: Monte Carlo estimate of a robot's reachable workspace (thesis Fig. 5.8).
//!
//! Draws configurations uniformly within the joint limits from a seeded generator, so a run is
//! reproducible from (robot file, samples, seed); writes the end-effector positions as CSV and
//! three projections as an SVG scatter plot, and prints a JSON summary (bounding box, voxel
//! volume) on stdout.

use crate::csv;
use crate::error::{load_robot_file, InputError};
use armgym_kinematics::{sample_workspace, WorkspaceEstimate};
use nalgebra::Point3;
use plotters::prelude::*;
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::collections::HashSet;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Largest number of points drawn in the SVG (an evenly strided subset of the samples, which
/// come in random order); the CSV always holds all of them.
pub const MAX_PLOTTED: usize = 20_000;

/// Arguments of `armgym workspace`.
#[derive(clap::Args, Debug)]
pub struct WorkspaceArgs {
    /// Robot file (TOML, e.g. robots/ur3.toml).
    pub robot: PathBuf,
    /// Number of configurations, drawn uniformly within the joint limits (at least 1). The
    /// volume estimate's voxel edge shrinks as N^(-1/3).
    #[arg(long, value_name = "N")]
    pub samples: usize,
    /// Seed of the random draws: the same robot file, N and seed give identical output with
    /// the same armgym build (rand's StdRng algorithm may change between rand releases).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output directory for points.csv (all N end-effector positions, header x,y,z) and
    /// workspace.svg (xy, xz and yz projections, at most 20 000 of the points drawn so that
    /// the file stays small). Created if missing; default results/workspace/<robot file stem>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The JSON summary printed on stdout.
#[derive(serde::Serialize, Debug)]
struct Summary<'a> {
    /// The robot's name (from its file).
    robot: &'a str,
    /// The robot file as given.
    robot_file: String,
    samples: usize,
    seed: u64,
    /// World frame, metres.
    bbox_min: [f64; 3],
    bbox_max: [f64; 3],
    /// Voxel-occupancy volume (see `WorkspaceEstimate` for its bias).
    volume_m3: f64,
    voxel_edge_m: f64,
    points_csv: String,
    svg: String,
}

/// Samples the workspace, writes `points.csv` and `workspace.svg` into the output directory
/// (each through a temporary file and a rename) and prints the JSON summary to `out`.
pub fn run(args: &WorkspaceArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.samples == 0 {
        return Err(InputError("--samples: expected at least 1 sample, got 0".into()).into());
    }
    let robot = load_robot_file(&args.robot)?;
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => default_out_dir(&args.robot),
    };
    std::fs::create_dir_all(&dir)
        .map_err(|e| anyhow::anyhow!("{}: cannot create directory: {e}", dir.display()))?;

    let mut rng = StdRng::seed_from_u64(args.seed);
    let points = sample_workspace(&robot, args.samples, &mut rng);
    let estimate = WorkspaceEstimate::from_points(&points)?;

    let csv_path = dir.join("points.csv");
    write_atomic(&csv_path, |w| {
        csv::write_header(w, &["x".into(), "y".into(), "z".into()])?;
        for p in &points {
            csv::write_row(w, &[], &[p.x, p.y, p.z])?;
        }
        Ok(())
    })?;

    let title = format!(
        "Reachable workspace of {} ({} samples, seed {})",
        robot.name(),
        args.samples,
        args.seed
    );
    let svg = render_svg(&title, &points, &estimate)?;
    let svg_path = dir.join("workspace.svg");
    write_atomic(&svg_path, |w| w.write_all(svg.as_bytes()))?;

    let summary = Summary {
        robot: robot.name(),
        robot_file: args.robot.display().to_string(),
        samples: args.samples,
        seed: args.seed,
        bbox_min: estimate.bbox_min.coords.into(),
        bbox_max: estimate.bbox_max.coords.into(),
        volume_m3: estimate.volume,
        voxel_edge_m: estimate.voxel_edge,
        points_csv: csv_path.display().to_string(),
        svg: svg_path.display().to_string(),
    };
    serde_json::to_writer_pretty(&mut *out, &summary)?;
    writeln!(out)?;
    Ok(())
}

/// `results/workspace/<stem of the robot file>/`.
fn default_out_dir(robot_file: &Path) -> PathBuf {
    let stem = robot_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "robot".into());
    Path::new("results").join("workspace").join(stem)
}

/// Writes `path` through a temporary file in the same directory and a rename, so a reader
/// never sees a half-written file; the temporary file is removed on failure.
fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp.{}", std::process::id()));
    let written = std::fs::File::create(&tmp).and_then(|f| {
        let mut w = BufWriter::new(f);
        body(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()
    });
    let result = written
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", tmp.display()))
        .and_then(|()| {
            std::fs::rename(&tmp, path)
                .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Size of one projection's panel, title band included [px].
const PANEL: (u32, u32) = (480, 520);
/// Chart margin and the label areas left of and below each plotting area [px].
const MARGIN: u32 = 12;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 58;
/// Points are drawn as discs of radius 1 px; of several falling into one 2 × 2 px cell only
/// the first is drawn, which leaves the picture as it is and the file a fraction of the size.
const DEDUP_PX: i32 = 2;

/// Three scatter plots side by side (xy, xz, yz), all at one scale so that shapes compare, of
/// at most [`MAX_PLOTTED`] points (see [`DEDUP_PX`]).
fn render_svg(
    title: &str,
    points: &[Point3<f64>],
    estimate: &WorkspaceEstimate,
) -> anyhow::Result<String> {
    let plot_err = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot draw the SVG: {e}");
    let stride = points.len().div_ceil(MAX_PLOTTED).max(1);
    let drawn: Vec<&Point3<f64>> = points.iter().step_by(stride).collect();

    // One scale for all panels, in metres per pixel: the largest extent plus a margin (at
    // least 1 cm, so that a flat workspace still gets a readable axis) fits the shorter side
    // of every plotting area, and both axes of a panel get the same scale.
    let span = (estimate.extent().max() * 1.08).max(0.01);
    let centre = nalgebra::center(&estimate.bbox_min, &estimate.bbox_max);

    let mut svg = String::new();
    {
        let size = (3 * PANEL.0, PANEL.1);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(&e))?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| plot_err(&e))?;
        let panels = root.split_evenly((1, 3));
        let axis = ["x", "y", "z"];
        for (panel, (u, v, name)) in panels.iter().zip([
            (0, 1, "top view"),
            (0, 2, "side view"),
            (1, 2, "front view"),
        ]) {
            let area = panel
                .titled(
                    &format!("{}{} ({name})", axis[u], axis[v]),
                    ("sans-serif", 16),
                )
                .map_err(|e| plot_err(&e))?;
            let (w, h) = area.dim_in_pixel();
            let pw = f64::from(w.saturating_sub(2 * MARGIN + Y_LABELS).max(1));
            let ph = f64::from(h.saturating_sub(2 * MARGIN + X_LABELS).max(1));
            let per_px = span / pw.min(ph);
            let range = |k: usize, px: f64| {
                (centre[k] - per_px * px / 2.0)..(centre[k] + per_px * px / 2.0)
            };
            let mut chart = ChartBuilder::on(&area)
                .margin(MARGIN)
                .x_label_area_size(X_LABELS)
                .y_label_area_size(Y_LABELS)
                .build_cartesian_2d(range(u, pw), range(v, ph))
                .map_err(|e| plot_err(&e))?;
            chart
                .configure_mesh()
                .x_desc(format!("{} [m]", axis[u]))
                .y_desc(format!("{} [m]", axis[v]))
                .x_labels(6)
                .y_labels(6)
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .disable_mesh()
                .draw()
                .map_err(|e| plot_err(&e))?;
            let mut seen = HashSet::new();
            let colour = RGBColor(31, 119, 180);
            let dots = drawn
                .iter()
                .map(|p| (p[u], p[v]))
                .filter(|&c| {
                    let (px, py) = chart.backend_coord(&c);
                    seen.insert((px / DEDUP_PX, py / DEDUP_PX))
                })
                .map(|c| Circle::new(c, 1, colour.filled()))
                .collect::<Vec<_>>();
            chart.draw_series(dots).map_err(|e| plot_err(&e))?;
        }
        root.present().map_err(|e| plot_err(&e))?;
    }
    Ok(svg)
}

/// Axis tick label [m], two decimals, without the "-0.00" that rounding a tiny negative gives.
fn tick(t: &f64) -> String {
    let r = (t * 100.0).round() / 100.0;
    // Adding 0.0 turns -0.0 into 0.0.
    format!("{:.2}", r + 0.0)
}
