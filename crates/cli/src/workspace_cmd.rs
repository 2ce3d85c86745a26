//! `armgym workspace`: Monte Carlo estimate of a robot's reachable workspace (thesis Fig. 5.8).
//!
//! Draws configurations uniformly within the joint limits from a seeded generator, so a run is
//! reproducible from (robot file, samples, seed); writes the end-effector positions as CSV and
//! three projections as an SVG scatter plot, and prints a JSON summary (bounding box, voxel
//! volume) on stdout.

use crate::csv;
use crate::error::{load_robot_file, InputError};
use crate::files::write_atomic;
use armgym_kinematics::{sample_workspace, WorkspaceEstimate};
use armgym_report::plot::{self, Layout, Mark, Panel, Series, Ticks, View};
use nalgebra::Point3;
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::io::Write;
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
    let mut text = Vec::with_capacity(64 * points.len());
    csv::write_header(&mut text, &["x".into(), "y".into(), "z".into()])?;
    for p in &points {
        csv::write_row(&mut text, &[], &[p.x, p.y, p.z])?;
    }
    write_atomic(&csv_path, &text)?;

    let title = format!(
        "Reachable workspace of {} ({} samples, seed {})",
        robot.name(),
        args.samples,
        args.seed
    );
    let svg = render_svg(&title, &points, &estimate)?;
    let svg_path = dir.join("workspace.svg");
    write_atomic(&svg_path, svg.as_bytes())?;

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

/// Size of one projection's panel, title band included [px].
const PANEL: (u32, u32) = (480, 520);

/// Three scatter plots side by side (xy, xz, yz), all at one scale so that shapes compare, of
/// at most [`MAX_PLOTTED`] points (an evenly strided subset; see [`Mark::Dots`] for the
/// thinning).
fn render_svg(
    title: &str,
    points: &[Point3<f64>],
    estimate: &WorkspaceEstimate,
) -> anyhow::Result<String> {
    let stride = points.len().div_ceil(MAX_PLOTTED).max(1);
    let drawn: Vec<&Point3<f64>> = points.iter().step_by(stride).collect();

    // One scale for all panels: the largest extent plus a margin (at least 1 cm, so that a
    // flat workspace still gets a readable axis) fits the shorter side of every plotting area.
    let span = (estimate.extent().max() * 1.08).max(0.01);
    let centre = nalgebra::center(&estimate.bbox_min, &estimate.bbox_max);
    let axis = ["x", "y", "z"];
    let panels: Vec<Panel> = [
        (0, 1, "top view"),
        (0, 2, "side view"),
        (1, 2, "front view"),
    ]
    .into_iter()
    .map(|(u, v, name)| {
        let mut p = Panel::new(
            format!("{}{} ({name})", axis[u], axis[v]),
            format!("{} [m]", axis[u]),
            format!("{} [m]", axis[v]),
        );
        p.view = View::Centered {
            centre: (centre[u], centre[v]),
            span,
        };
        p.grid = false;
        p.ticks = Ticks::Decimals(2);
        p.y_label_area = 58;
        p.series.push(Series::new(
            "",
            drawn.iter().map(|p| (p[u], p[v])).collect(),
            plot::BLUE,
            Mark::Dots,
        ));
        p
    })
    .collect();
    let layout = Layout {
        columns: 3,
        panel_size: PANEL,
        title_size: 22,
        title_height: 0,
    };
    Ok(plot::render_layout(title, &panels, &layout)?)
}
