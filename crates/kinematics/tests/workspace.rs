//! Workspace sampling and its summary against a robot whose workspace is known exactly: a
//! Cartesian robot (three prismatic joints along x, y and z) reaches exactly the box
//! `[0, a] × [0, b] × [0, c]`, of volume `a·b·c`.

use armgym_kinematics::{
    fk, parse_robot, random_configuration, sample_workspace, Robot, WorkspaceEstimate,
};
use nalgebra::Point3;
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::path::Path;

const A: f64 = 0.4;
const B: f64 = 0.3;
const C: f64 = 0.2;

/// z first (d += q1), then x (a += q2), then y (θ = π/2 turns the x axis onto y, a += q3).
fn cartesian() -> Robot {
    let text = format!(
        r#"
name = "Cartesian {A} x {B} x {C}"
source = "test robot: three orthogonal prismatic joints"
convention = "standard"

[[joints]]
kind = "prismatic"
theta = 0.0
a = 0.0
d = 0.0
alpha = 0.0
limits = [0.0, {C}]

[[joints]]
kind = "prismatic"
axis = "x"
theta = 0.0
a = 0.0
d = 0.0
alpha = 0.0
limits = [0.0, {A}]

[[joints]]
kind = "prismatic"
axis = "x"
theta = 1.5707963267948966
a = 0.0
d = 0.0
alpha = 0.0
limits = [0.0, {B}]
"#
    );
    parse_robot(&text, Path::new("<cartesian>"))
        .map(|doc| doc.robot)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn estimate(points: &[Point3<f64>]) -> WorkspaceEstimate {
    WorkspaceEstimate::from_points(points).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn cartesian_robot_is_the_box_it_is_built_as() {
    // The independent truth: FK of (q1, q2, q3) is (q2, q3, q1).
    let robot = cartesian();
    for q in [[0.0, 0.0, 0.0], [0.2, 0.4, 0.3], [0.05, 0.1, 0.25]] {
        let t = fk(&robot, &q).unwrap_or_else(|e| panic!("{e}")).translation;
        let expected = [q[1], q[2], q[0]];
        for (got, want) in t.vector.iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{q:?}: {t:?}");
        }
    }
}

#[test]
fn box_workspace_bbox_and_volume() {
    let robot = cartesian();
    let volume = A * B * C;
    for (samples, tol_bbox, tol_volume) in [(20_000, 2e-3, 0.15), (1_000_000, 1e-4, 0.05)] {
        let points = sample_workspace(&robot, samples, &mut StdRng::seed_from_u64(7));
        assert_eq!(points.len(), samples);
        let e = estimate(&points);
        assert_eq!(e.points, samples);
        // The box is approached from inside: never beyond the limits, and close to them.
        for (k, hi) in [A, B, C].into_iter().enumerate() {
            assert!(e.bbox_min[k] >= -1e-15 && e.bbox_min[k] < tol_bbox, "{e:?}");
            assert!(
                e.bbox_max[k] <= hi + 1e-15 && e.bbox_max[k] > hi - tol_bbox,
                "{e:?}"
            );
        }
        // The documented bias. Voxels wholly inside the box expect ~8 samples and are
        // (almost) never empty; the ones straddling the upper faces count whole when a sample
        // fell into them: between those two counts, at most one voxel shell above the truth.
        let h = e.voxel_edge;
        let inside: f64 = (0..3).map(|k| (e.extent()[k] / h).floor()).product();
        let grid: f64 = (0..3).map(|k| (e.extent()[k] / h).ceil()).product();
        let occupied = e.occupied_voxels as f64;
        assert!(
            occupied <= grid && occupied >= 0.995 * inside,
            "{e:?}, {inside}..{grid}"
        );
        let shell = h * (1.0 / A + 1.0 / B + 1.0 / C);
        let rel = e.volume / volume - 1.0;
        assert!(
            rel > -0.005 && rel < shell,
            "{e:?}: rel {rel}, shell {shell}"
        );
        // ... and within a few per cent of the truth once the voxels are small.
        assert!(
            rel.abs() < tol_volume,
            "{samples} samples: {e:?}, rel {rel}"
        );
        // A grid that tiles the box exactly has no shell to overestimate and, at 20 000
        // samples, ~100 samples per voxel and no holes: the count is exact.
        let tiled =
            WorkspaceEstimate::with_voxel_edge(&points, 0.05).unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(tiled.occupied_voxels, 8 * 6 * 4, "{tiled:?}");
        assert!((tiled.volume - volume).abs() < 1e-12);
    }
}

#[test]
fn occupancy_biases_go_the_documented_ways() {
    let robot = cartesian();
    let points = sample_workspace(&robot, 100_000, &mut StdRng::seed_from_u64(3));
    let auto = estimate(&points);
    // Far too fine a grid for the sample count: most voxels empty, a large underestimate.
    let fine = WorkspaceEstimate::with_voxel_edge(&points, auto.voxel_edge / 8.0)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(fine.volume < 0.5 * A * B * C, "{fine:?}");
    // A coarse grid that does not tile the box: about one voxel shell too much.
    let h = 0.07;
    let coarse = WorkspaceEstimate::with_voxel_edge(&points, h).unwrap_or_else(|e| panic!("{e}"));
    let cells = (A / h).ceil() * (B / h).ceil() * (C / h).ceil();
    assert_eq!(coarse.occupied_voxels as f64, cells);
    assert!(coarse.volume > A * B * C);
}

#[test]
fn seeded_runs_are_reproducible_and_seeds_differ() {
    let robot = cartesian();
    let run = |seed: u64| {
        let points = sample_workspace(&robot, 5_000, &mut StdRng::seed_from_u64(seed));
        let e = estimate(&points);
        (points, e)
    };
    let (p1, e1) = run(42);
    let (p2, e2) = run(42);
    assert_eq!(p1, p2);
    assert_eq!(e1, e2);
    let (p3, e3) = run(43);
    assert_ne!(p1, p3);
    assert_ne!(e1.bbox_min, e3.bbox_min);
    assert_ne!(e1.bbox_max, e3.bbox_max);
}

#[test]
fn every_point_is_fk_of_its_configuration() {
    let robot = cartesian();
    let ur3 = armgym_kinematics::load_robot(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    for robot in [robot, ur3] {
        let points = sample_workspace(&robot, 1_000, &mut StdRng::seed_from_u64(11));
        let mut replay = StdRng::seed_from_u64(11);
        for p in &points {
            let q = random_configuration(&robot, &mut replay);
            assert!(robot.within_limits(&q), "{q:?}");
            let t = fk(&robot, &q)
                .unwrap_or_else(|e| panic!("{e}"))
                .translation
                .vector;
            assert_eq!(p.coords, t);
        }
        let e = estimate(&points);
        for p in &points {
            for k in 0..3 {
                assert!(e.bbox_min[k] <= p[k] && p[k] <= e.bbox_max[k]);
            }
        }
    }
}
