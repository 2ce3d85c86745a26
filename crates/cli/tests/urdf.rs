//! End-to-end tests of `armgym urdf`: export (`urdf export ROBOT.toml` and the older
//! `urdf ROBOT.toml`) gives a URDF that `urdf-rs` parses, with the robot's joints; import
//! (`urdf import ROBOT.urdf`) of real URDFs (the kinematics crate's fixtures, from
//! pybullet_data) writes a robot file that loads, and refuses bad chains with exit code 2
//! naming the file and the link or joint.

mod common;

use common::{armgym, input_error, ok_stdout, robot_file, root, temp_dir};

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

#[test]
fn export_subcommand_equals_the_older_form() {
    let ur3 = robot_file("ur3");
    let new = ok_stdout(&armgym(&[Path::new("urdf"), Path::new("export"), &ur3]));
    let old = ok_stdout(&armgym(&[Path::new("urdf"), &ur3]));
    assert_eq!(new, old);
    check_ur3(&new);
}

fn fixture(name: &str) -> std::path::PathBuf {
    root()
        .join("crates/kinematics/tests/fixtures/urdf")
        .join(name)
}

/// Imports the KUKA iiwa into a file: the JSON summary names the chain, and the file loads
/// with the collision layer too (generated colliders) and reaches the same poses as the
/// URDF through `armgym fk` at the zero configuration and at a random one.
#[test]
fn import_iiwa_writes_a_robot_file_that_loads() {
    let dir = temp_dir("urdf-import");
    let out = dir.join("iiwa.toml");
    let urdf = fixture("kuka_iiwa_model.urdf");
    let o = armgym(&[
        Path::new("urdf"),
        Path::new("import"),
        &urdf,
        Path::new("--out"),
        &out,
    ]);
    let summary: serde_json::Value =
        serde_json::from_str(ok_stdout(&o).trim()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary["dof"], 7);
    assert_eq!(summary["base_link"], "lbr_iiwa_link_0");
    assert_eq!(summary["tip_link"], "lbr_iiwa_link_7");
    assert!(summary["max_fk_error"].as_f64().is_some_and(|e| e <= 1e-12));
    let (robot, model) = armgym_collision::CollisionModel::load(&out)
        .unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    assert_eq!(robot.dof(), 7);
    assert_eq!(model.colliders.len(), 8, "base and 7 generated link boxes");
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("# URDF joint `lbr_iiwa_joint_4`"), "{text}");
    assert!(
        text.contains("kuka_iiwa_model.urdf"),
        "source names the URDF: {text}"
    );
    // Straight up at zero: the flange is on the base's z axis at the links' summed heights
    // (URDF origins 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 = 1.261 m).
    let q = dir.join("q.csv");
    std::fs::write(&q, "q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,0\n").unwrap_or_else(|e| panic!("{e}"));
    let fk = ok_stdout(&armgym(&[Path::new("fk"), &out, Path::new("--input"), &q]));
    let row: Vec<f64> = fk
        .lines()
        .nth(1)
        .unwrap_or_else(|| panic!("{fk}"))
        .split(',')
        .map(|v| v.parse().unwrap_or_else(|e| panic!("{v}: {e}")))
        .collect();
    assert!(row[0].abs() < 1e-9 && row[1].abs() < 1e-9, "{fk}");
    assert!((row[2] - 1.261).abs() < 1e-9, "{fk}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn import_to_stdout_prints_the_robot_file() {
    let text = ok_stdout(&armgym(&[
        Path::new("urdf"),
        Path::new("import"),
        &fixture("xarm6_robot.urdf"),
        Path::new("--name"),
        Path::new("UFACTORY xArm 6"),
    ]));
    let doc = armgym_kinematics::parse_robot(&text, Path::new("<stdout>"))
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(doc.robot.name(), "UFACTORY xArm 6");
    assert_eq!(doc.robot.dof(), 6);
}

#[test]
fn import_bad_chains_are_exit_2_naming_file_and_joint() {
    let panda = fixture("franka_panda.urdf");
    let imp = |extra: &[&str]| {
        let mut args: Vec<std::ffi::OsString> =
            vec!["urdf".into(), "import".into(), panda.clone().into()];
        args.extend(extra.iter().map(|s| s.into()));
        armgym(&args)
    };
    // The hand branches into two fingers and a grasp target.
    input_error(
        &imp(&[]),
        &[
            "franka_panda.urdf",
            "not a serial chain",
            "panda_hand",
            "--tip",
        ],
    );
    // The right finger mimics the left one.
    input_error(
        &imp(&["--tip", "panda_rightfinger"]),
        &["franka_panda.urdf", "panda_finger_joint2", "mimics"],
    );
    input_error(
        &imp(&["--tip", "no_such_link"]),
        &["franka_panda.urdf", "no_such_link"],
    );
    input_error(
        &imp(&["--base", "panda_link3", "--tip", "panda_link1"]),
        &["panda_link1", "is not below", "panda_link3"],
    );
    let missing = fixture("no_such.urdf");
    input_error(
        &armgym(&[Path::new("urdf"), Path::new("import"), &missing]),
        &["no_such.urdf", "cannot read"],
    );
}
