//! Path smoothing as in the thesis's static-target evaluation
//! (THESIS_CODE §2.4): the end-effector path an agent took to its target is
//! replaced by a cubic B-spline with 4 control points, fitted by least
//! squares with the 'Chord-Length' knot method, and sampled at N = 100
//! points for the inverse-kinematics tracker.
//!
//! Run with `cargo run -p armgym-trajectory --example smooth_path`.

use armgym_trajectory::{polyline_length, BSpline, KnotMethod, TrajectoryError};

fn main() -> Result<(), TrajectoryError> {
    // A short, slightly jagged path (m) ending at the UR3 E1 static target
    // (0.35625, -0.0625, 0.095).
    let path = [
        [0.2500, -0.1300, 0.2000],
        [0.2820, -0.1080, 0.1760],
        [0.3050, -0.0960, 0.1440],
        [0.3260, -0.0790, 0.1250],
        [0.3440, -0.0700, 0.1030],
        [0.35625, -0.0625, 0.095],
    ];

    let degree = 3;
    let control_points = 4;
    let samples = 100;
    let spline =
        BSpline::optimize_control_points(&path, degree, control_points, KnotMethod::ChordLength)?;

    println!("knots: {:?}", spline.knots());
    for (i, q) in spline.control_points().enumerate() {
        println!("Q{i} = [{:.5}, {:.5}, {:.5}]", q[0], q[1], q[2]);
    }

    let points = spline.sample(samples)?;
    println!("\n{samples} samples (every 11th shown):");
    for (k, p) in points.iter().enumerate() {
        if k % 11 == 0 || k == samples - 1 {
            println!("  #{k:3}: [{:.5}, {:.5}, {:.5}]", p[0], p[1], p[2]);
        }
    }

    println!(
        "\narc length: raw path {:.5} m, smoothed {:.5} m",
        polyline_length(&path),
        spline.arc_length()
    );
    Ok(())
}
