//! End-to-end tests of `armgym urdf`: stdout and `--out` give a URDF that `urdf-rs` parses, with
//! the robot's joints; a missing robot file is exit code 2 naming the file.

mod common;

use common::{armgym, robot_file};

use std::path::Path;

fn check_ur3(text: &str) {
    let u = urdf_rs::read_from_string(text).unwrap_or_else(|e| panic!("does not parse: {e}"));
    assert_eq!(u.name, "Universal Robots UR3");
    assert_eq!(
        u.joints.len(),
        7,
        "6 revolute joints and the fixed ee joint"
    );
    let revolute = u
        .joints
        .iter()
        .filter(|j| j.joint_type == urdf_rs::JointType::Revolute)
        .count();
    assert_eq!(revolute, 6);
    assert_eq!(u.links.len(), 8, "base_link, link1..link6, ee_link");
    assert!(u.links.iter().any(|l| l.name == "ee_link"));
}

#[test]
fn ur3_to_stdout_parses() {
    let ur3 = robot_file("ur3");
    let o = armgym(&[Path::new("urdf"), &ur3]);
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    check_ur3(&String::from_utf8_lossy(&o.stdout));
}

#[test]
fn ur3_to_file_parses_and_prints_nothing() {
    let dir = std::env::temp_dir().join(format!("armgym-cli-urdf-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let out = dir.join("ur3.urdf");
    let o = armgym(&[
        Path::new("urdf"),
        &robot_file("ur3"),
        Path::new("--out"),
        &out,
    ]);
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.stdout.is_empty());
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    check_ur3(&text);
    // Nothing but the URDF is left behind (no temporary file).
    let entries = std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0);
    assert_eq!(entries, 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_robot_file_is_exit_2_naming_it() {
    let missing = robot_file("no_such_robot");
    let o = armgym(&[Path::new("urdf"), &missing]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no_such_robot.toml"), "stderr: {err}");
    assert!(o.stdout.is_empty());
}
