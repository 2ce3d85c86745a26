//! The arms added for issue 16 against Robotics Toolbox for Python 1.5 (an implementation
//! independent of this crate): tests/data/{stanford,cobra600,kr5,panda_link8}_fk.csv, written
//! by tests/data/rtb_added_arms.py (README there).

use armgym_kinematics::urdf::{import_urdf, ImportOptions};
use armgym_kinematics::{fk, load_robot, Pose, Robot};
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use std::path::Path;

fn dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Rows `(q, pose)` of a reference CSV (`q1..qn,x,y,z,qw,qx,qy,qz`).
fn reference(file: &str) -> Vec<(Vec<f64>, Pose)> {
    let path = dir().join("tests/data").join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let n = header
        .split(',')
        .filter(|h| h.starts_with('q') && h[1..].parse::<usize>().is_ok())
        .count();
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|e| panic!("{file}: {x}: {e}")))
                .collect();
            let t = Translation3::new(v[n], v[n + 1], v[n + 2]);
            let r = UnitQuaternion::from_quaternion(Quaternion::new(
                v[n + 3],
                v[n + 4],
                v[n + 5],
                v[n + 6],
            ));
            (v[..n].to_vec(), Pose::from_parts(t, r.to_rotation_matrix()))
        })
        .collect()
}

/// Largest difference over the file: position [m] and rotation-matrix entries.
fn worst(robot: &Robot, file: &str) -> f64 {
    let rows = reference(file);
    assert_eq!(rows.len(), 300, "{file}");
    let mut worst = 0.0f64;
    for (q, want) in rows {
        let got = fk(robot, &q).unwrap_or_else(|e| panic!("{e}"));
        let dt = (got.translation.vector - want.translation.vector).norm();
        let dr = (got.rotation.matrix() - want.rotation.matrix()).abs().max();
        worst = worst.max(dt).max(dr);
    }
    eprintln!("{file}: largest difference from Robotics Toolbox {worst:e}");
    worst
}

fn robot(name: &str) -> Robot {
    let p = dir().join("../../robots").join(format!("{name}.toml"));
    load_robot(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn dh_table_arms_match_robotics_toolbox() {
    for (name, file) in [
        ("stanford_arm", "stanford_fk.csv"),
        ("cobra600", "cobra600_fk.csv"),
        ("kuka_kr5", "kr5_fk.csv"),
    ] {
        let e = worst(&robot(name), file);
        assert!(e <= 1e-12, "{name}: {e:e}");
    }
}

/// RTB's Panda is its own URDF model (rtb-data's franka_description xacro), not pybullet's file:
/// the pybullet URDF imported to the flange (`panda_link8`) must reach the same poses, up to
/// the 11-digit π/2 (1.57079632679) pybullet's copy writes, about 1e-11.
#[test]
fn imported_panda_matches_robotics_toolbox_panda() {
    let path = dir().join("tests/fixtures/urdf/franka_panda.urdf");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
    let opts = ImportOptions {
        base: Some("panda_link0".into()),
        tip: Some("panda_link8".into()),
    };
    let import = import_urdf(&text, &path, &opts).unwrap_or_else(|e| panic!("{e}"));
    let e = worst(&import.robot, "panda_link8_fk.csv");
    assert!(e <= 1e-9, "{e:e}");
}
