//! URDF import against the URDFs' own kinematics, on real URDFs armgym did not write
//! (tests/fixtures/urdf, from pybullet_data; see the README there), and its errors on bad input.
//!
//! The truth is composed here, independently of the conversion: the URDF parsed by urdf-rs,
//! each joint's `<origin>` as `Rz(yaw)·Ry(pitch)·Rx(roll)` and translation, each moving joint
//! as nalgebra's rotation about (translation along) its `<axis>`, multiplied base to tip.

use armgym_kinematics::urdf::{import_urdf, ImportOptions, UrdfProblem, IMPORT_TOLERANCE};
use armgym_kinematics::{fk, parse_robot, robot_file_text, Convention, Pose};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{rngs::StdRng, Rng, SeedableRng};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/urdf")
        .join(name)
}

fn read(name: &str) -> String {
    let p = fixture(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// FK through the URDF's joints from `base` to `tip` (walking child → parent), in the URDF's
/// own terms. Returns the pose and the moving joints' (name, lower, upper), base to tip.
fn urdf_truth(urdf: &urdf_rs::Robot, base: &str, tip: &str, q: &[f64]) -> Isometry3<f64> {
    let mut path = Vec::new();
    let mut link = tip.to_string();
    while link != base {
        let j = urdf
            .joints
            .iter()
            .find(|j| j.child.link == link)
            .unwrap_or_else(|| panic!("no joint above {link}"));
        path.push(j);
        link = j.parent.link.clone();
    }
    path.reverse();
    let mut t = Isometry3::identity();
    let mut k = 0;
    for j in path {
        let [x, y, z] = j.origin.xyz.0;
        let [r, p, yw] = j.origin.rpy.0;
        // URDF: fixed-axis roll, pitch, yaw = Rz(yaw)·Ry(pitch)·Rx(roll).
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yw)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
        t *= Isometry3::from_parts(Translation3::new(x, y, z), rot);
        let axis = Unit::new_normalize(Vector3::from(j.axis.xyz.0));
        match j.joint_type {
            urdf_rs::JointType::Fixed => {}
            urdf_rs::JointType::Revolute => {
                t *= Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&axis, q[k]),
                );
                k += 1;
            }
            urdf_rs::JointType::Prismatic => {
                t *= Isometry3::from_parts(
                    Translation3::from(axis.into_inner() * q[k]),
                    UnitQuaternion::identity(),
                );
                k += 1;
            }
            ref other => panic!("joint {} of type {other:?} in a test chain", j.name),
        }
    }
    assert_eq!(k, q.len(), "joint count");
    t
}

fn max_difference(a: &Pose, b: &Isometry3<f64>) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.matrix() - b.rotation.to_rotation_matrix().matrix())
        .abs()
        .max();
    dt.max(dr)
}

/// Imports, writes the robot file, reads it back, and compares FK of the file with the URDF's
/// on 1 000 random configurations within the limits and at the limits.
fn check_real(file: &str, base: &str, tip: &str, dof: usize, seed: u64) {
    let text = read(file);
    let opts = ImportOptions {
        base: Some(base.into()),
        tip: Some(tip.into()),
    };
    let import = import_urdf(&text, &fixture(file), &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(import.robot.dof(), dof, "{file}");
    assert_eq!(import.robot.convention(), Convention::Modified);
    assert!(import.max_fk_error <= IMPORT_TOLERANCE, "{file}");
    let toml = robot_file_text(&import.robot, "test", &[]);
    let doc = parse_robot(&toml, Path::new("<written>")).unwrap_or_else(|e| panic!("{e}\n{toml}"));
    let robot = doc.robot;
    let urdf = urdf_rs::read_from_string(&text).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = StdRng::seed_from_u64(seed);
    let limits: Vec<[f64; 2]> = robot.joints().iter().map(|j| j.limits).collect();
    let mut worst = 0.0f64;
    for k in 0..1000 {
        let q: Vec<f64> = limits
            .iter()
            .map(|l| match k {
                0 => l[0],
                1 => l[1],
                _ => rng.random_range(l[0]..=l[1]),
            })
            .collect();
        let ours = fk(&robot, &q).unwrap_or_else(|e| panic!("{e}"));
        let truth = urdf_truth(&urdf, base, tip, &q);
        let e = max_difference(&ours, &truth);
        assert!(e <= 1e-12, "{file}: q = {q:?}: FK differs by {e:e}");
        worst = worst.max(e);
    }
    eprintln!("{file}: {dof} joints, max FK difference {worst:e} over 1000 configurations");
}

#[test]
fn kuka_iiwa_fk_equals_urdf() {
    check_real(
        "kuka_iiwa_model.urdf",
        "lbr_iiwa_link_0",
        "lbr_iiwa_link_7",
        7,
        1,
    );
}

#[test]
fn franka_panda_fk_equals_urdf() {
    check_real(
        "franka_panda.urdf",
        "panda_link0",
        "panda_grasptarget",
        7,
        2,
    );
}

#[test]
fn xarm6_fk_equals_urdf() {
    check_real("xarm6_robot.urdf", "world", "link6", 6, 3);
}

#[test]
fn default_base_and_tip_follow_an_unbranched_tree() {
    let text = read("kuka_iiwa_model.urdf");
    let import = import_urdf(&text, Path::new("iiwa.urdf"), &ImportOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(import.chain.base, "lbr_iiwa_link_0");
    assert_eq!(import.chain.tip, "lbr_iiwa_link_7");
    let names: Vec<&str> = import
        .chain
        .joints
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(names.len(), 7);
    assert_eq!(names[0], "lbr_iiwa_joint_1");
    // Limits are the URDF's.
    assert_eq!(
        import.robot.joints()[0].limits,
        [-2.96705972839, 2.96705972839]
    );
}

/// Franka's published modified-DH table (Franka Control Interface documentation,
/// "Robot and interface specifications": a = 0, 0, 0, 0.0825, −0.0825, 0, 0.088;
/// d = 0.333, 0, 0.316, 0, 0.384, 0, 0; α = 0, −π/2, π/2, π/2, −π/2, π/2, π/2; flange
/// d = 0.107), the same table as Robotics Toolbox's `models/DH/Panda.py`: an independent
/// model of the same arm. The imported URDF (to `panda_link8`, the flange) must match it up to
/// the URDF's 11-digit π/2 (1.57079632679), a difference of about 1e-11.
#[test]
fn panda_import_matches_franka_dh_table() {
    use armgym_kinematics::{Joint, Robot};
    use std::f64::consts::FRAC_PI_2;
    let text = read("franka_panda.urdf");
    let opts = ImportOptions {
        base: Some("panda_link0".into()),
        tip: Some("panda_link8".into()),
    };
    let import =
        import_urdf(&text, &fixture("franka_panda.urdf"), &opts).unwrap_or_else(|e| panic!("{e}"));
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let joints = (0..7)
        .map(|i| Joint::revolute(0.0, a[i], d[i], alpha[i], [-3.0, 3.0]))
        .collect();
    let flange = Pose::from_parts(
        Translation3::new(0.0, 0.0, 0.107),
        nalgebra::Rotation3::identity(),
    );
    let franka = Robot::new(
        "franka",
        Convention::Modified,
        joints,
        Pose::identity(),
        flange,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut rng = StdRng::seed_from_u64(4);
    for _ in 0..200 {
        let q: Vec<f64> = import
            .robot
            .joints()
            .iter()
            .map(|j| rng.random_range(j.limits[0]..=j.limits[1]))
            .collect();
        let ours = fk(&import.robot, &q).unwrap_or_else(|e| panic!("{e}"));
        let theirs = fk(&franka, &q).unwrap_or_else(|e| panic!("{e}"));
        let dt = (ours.translation.vector - theirs.translation.vector).norm();
        let dr = (ours.rotation.matrix() - theirs.rotation.matrix())
            .abs()
            .max();
        assert!(dt < 1e-9 && dr < 1e-9, "q = {q:?}: {dt:e} m, {dr:e}");
    }
    // The table itself: the same a and d up to the URDF's rounded π/2 (the import chooses the
    // same frames here).
    for (i, j) in import.robot.joints().iter().enumerate() {
        assert!((j.a - a[i]).abs() < 1e-9, "a[{i}] = {}", j.a);
        assert!((j.d - d[i]).abs() < 1e-9, "d[{i}] = {}", j.d);
    }
}

/// A two-link chain with a prismatic joint along −y between them, skew axes, and fixed joints
/// before, between and after: the conversion handles all of it exactly.
#[test]
fn synthetic_chain_with_prismatic_and_fixed_joints() {
    let text = r#"<robot name="synthetic">
      <link name="world"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <link name="e"/><link name="tcp"/>
      <joint name="mount" type="fixed"><parent link="world"/><child link="a"/>
        <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.7"/></joint>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
        <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
        <origin xyz="0.05 0.1 0.02" rpy="0.4 0.1 -0.3"/><axis xyz="0 -1 0"/>
        <limit lower="0" upper="0.4" effort="1" velocity="1"/></joint>
      <joint name="spacer" type="fixed"><parent link="c"/><child link="d"/>
        <origin xyz="0.01 0.02 0.03" rpy="0.1 0.2 0.3"/></joint>
      <joint name="j3" type="revolute"><parent link="d"/><child link="e"/>
        <origin xyz="0.3 0 0" rpy="0 1.2 0"/><axis xyz="0.6 0 0.8"/>
        <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
      <joint name="flange" type="fixed"><parent link="e"/><child link="tcp"/>
        <origin xyz="0 0 0.1" rpy="0 0 0.5"/></joint>
    </robot>"#;
    let import = import_urdf(text, Path::new("synthetic.urdf"), &ImportOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(import.chain.fixed, ["mount", "spacer", "flange"]);
    assert_eq!(import.robot.joints()[1].direction, -1.0);
    let toml = robot_file_text(&import.robot, "synthetic\ntwo lines", &[]);
    let robot = parse_robot(&toml, Path::new("<written>"))
        .unwrap_or_else(|e| panic!("{e}\n{toml}"))
        .robot;
    let urdf = urdf_rs::read_from_string(text).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..500 {
        let q = [
            rng.random_range(-3.0..3.0),
            rng.random_range(0.0..0.4),
            rng.random_range(-2.0..2.0),
        ];
        let e = max_difference(
            &fk(&robot, &q).unwrap_or_else(|e| panic!("{e}")),
            &urdf_truth(&urdf, "world", "tcp", &q),
        );
        assert!(e <= 1e-12, "q = {q:?}: {e:e}");
    }
}

fn problem(text: &str, opts: ImportOptions) -> UrdfProblem {
    match import_urdf(text, Path::new("bad.urdf"), &opts) {
        Ok(_) => panic!("imported a bad URDF"),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("bad.urdf: "),
                "message names the file: {msg}"
            );
            e.problem
        }
    }
}

const HEAD: &str = r#"<robot name="bad"><link name="l0"/><link name="l1"/><link name="l2"/>"#;
/// Two links, for one-joint files.
const HEAD2: &str = r#"<robot name="bad"><link name="l0"/><link name="l1"/>"#;

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>{extra}</joint>"#
    )
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

#[test]
fn branching_tree_needs_a_tip() {
    let text = format!(
        "{HEAD}{}{}</robot>",
        joint("ja", "revolute", "l0", "l1", LIMIT),
        joint("jb", "revolute", "l0", "l2", LIMIT)
    );
    let p = problem(&text, ImportOptions::default());
    let msg = p.to_string();
    assert!(matches!(p, UrdfProblem::NotSerial(_)), "{msg}");
    assert!(
        msg.contains("`l0`") && msg.contains("ja") && msg.contains("jb") && msg.contains("--tip"),
        "{msg}"
    );
    // With a tip, the other branch is ignored.
    let ok = import_urdf(
        &text,
        Path::new("bad.urdf"),
        &ImportOptions {
            base: None,
            tip: Some("l2".into()),
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.chain.joints[0].name, "jb");
}

#[test]
fn mimic_floating_continuous_and_missing_limits_name_the_joint() {
    let mimic = format!(
        "{HEAD}{}{}</robot>",
        joint("ja", "revolute", "l0", "l1", LIMIT),
        joint(
            "jm",
            "revolute",
            "l1",
            "l2",
            &format!(r#"{LIMIT}<mimic joint="ja"/>"#)
        )
    );
    assert_eq!(
        problem(&mimic, ImportOptions::default()),
        UrdfProblem::Mimic {
            joint: "jm".into(),
            of: "ja".into()
        }
    );
    let floating = format!("{HEAD2}{}</robot>", joint("jf", "floating", "l0", "l1", ""));
    let p = problem(
        &floating,
        ImportOptions {
            base: None,
            tip: Some("l1".into()),
        },
    );
    assert!(
        matches!(&p, UrdfProblem::UnsupportedJoint { joint, kind, .. } if joint == "jf" && kind == "floating"),
        "{p}"
    );
    let continuous = format!(
        "{HEAD2}{}</robot>",
        joint("jc", "continuous", "l0", "l1", "")
    );
    let p = problem(
        &continuous,
        ImportOptions {
            base: None,
            tip: Some("l1".into()),
        },
    );
    assert!(
        matches!(&p, UrdfProblem::UnsupportedJoint { joint, kind, .. } if joint == "jc" && kind == "continuous"),
        "{p}"
    );
    let no_limit = format!("{HEAD2}{}</robot>", joint("jn", "revolute", "l0", "l1", ""));
    let p = problem(
        &no_limit,
        ImportOptions {
            base: None,
            tip: Some("l1".into()),
        },
    );
    assert!(
        matches!(&p, UrdfProblem::Limits { joint, .. } if joint == "jn"),
        "{p}"
    );
    let unordered = format!(
        "{HEAD2}{}</robot>",
        joint(
            "ju",
            "prismatic",
            "l0",
            "l1",
            r#"<limit lower="0.5" upper="0.1" effort="1" velocity="1"/>"#
        )
    );
    let p = problem(
        &unordered,
        ImportOptions {
            base: None,
            tip: Some("l1".into()),
        },
    );
    assert!(
        matches!(&p, UrdfProblem::Limits { joint, .. } if joint == "ju"),
        "{p}"
    );
}

#[test]
fn unknown_links_and_a_tip_off_the_base_are_named() {
    let text = format!(
        "{HEAD}{}{}</robot>",
        joint("ja", "revolute", "l0", "l1", LIMIT),
        joint("jb", "revolute", "l0", "l2", LIMIT)
    );
    let p = problem(
        &text,
        ImportOptions {
            base: None,
            tip: Some("hand".into()),
        },
    );
    assert!(
        matches!(&p, UrdfProblem::NoSuchLink { link, .. } if link == "hand"),
        "{p}"
    );
    let p = problem(
        &text,
        ImportOptions {
            base: Some("nowhere".into()),
            tip: None,
        },
    );
    assert!(
        matches!(&p, UrdfProblem::NoSuchLink { link, .. } if link == "nowhere"),
        "{p}"
    );
    let p = problem(
        &text,
        ImportOptions {
            base: Some("l1".into()),
            tip: Some("l2".into()),
        },
    );
    assert_eq!(
        p,
        UrdfProblem::NotBelow {
            base: "l1".into(),
            tip: "l2".into()
        }
    );
    let fixed_only = format!("{HEAD2}{}</robot>", joint("jx", "fixed", "l0", "l1", ""));
    let p = problem(
        &fixed_only,
        ImportOptions {
            base: None,
            tip: Some("l1".into()),
        },
    );
    assert!(matches!(p, UrdfProblem::JointCount(_)), "{p}");
    let p = problem("<robot name=", ImportOptions::default());
    assert!(matches!(p, UrdfProblem::Xml(_)), "{p}");
}

/// Two revolute axes 0.3 m apart in one plane, tilted 1e-9 rad: they meet 3e8 m away, and
/// no DH row is within the tolerance, so the import refuses, naming the second joint.
#[test]
fn nearly_parallel_axes_are_refused_not_approximated() {
    let text = format!(
        "{HEAD}{}<joint name=\"jp\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>
        <origin xyz=\"0.3 0 0\" rpy=\"0 1e-9 0\"/><axis xyz=\"0 0 1\"/>{LIMIT}</joint><link name=\"l3\"/>
        <joint name=\"jt\" type=\"fixed\"><parent link=\"l2\"/><child link=\"l3\"/><origin xyz=\"0 0.5 0\"/></joint></robot>",
        joint("ja", "revolute", "l0", "l1", LIMIT)
    );
    let p = problem(&text, ImportOptions::default());
    assert!(
        matches!(&p, UrdfProblem::NotDh { joint, .. } if joint == "jp"),
        "{p}"
    );
    // Exactly parallel (rpy 0) is fine.
    let ok = text.replace("rpy=\"0 1e-9 0\"", "rpy=\"0 0 0\"");
    import_urdf(&ok, Path::new("ok.urdf"), &ImportOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
}

/// The robot files committed in robots/ from these URDFs (`armgym urdf import`, README) still
/// have the URDFs' FK: regenerating them is not needed to trust them.
#[test]
fn committed_robot_files_match_their_urdfs() {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    for (toml, urdf, base, tip) in [
        (
            "kuka_iiwa.toml",
            "kuka_iiwa_model.urdf",
            "lbr_iiwa_link_0",
            "lbr_iiwa_link_7",
        ),
        (
            "franka_panda.toml",
            "franka_panda.urdf",
            "panda_link0",
            "panda_grasptarget",
        ),
        ("xarm6.toml", "xarm6_robot.urdf", "world", "link6"),
    ] {
        let robot = armgym_kinematics::RobotDocument::load(&robots.join(toml))
            .unwrap_or_else(|e| panic!("{e}"))
            .robot;
        let u = urdf_rs::read_from_string(&read(urdf)).unwrap_or_else(|e| panic!("{e}"));
        let mut rng = StdRng::seed_from_u64(6);
        for _ in 0..200 {
            let q: Vec<f64> = robot
                .joints()
                .iter()
                .map(|j| rng.random_range(j.limits[0]..=j.limits[1]))
                .collect();
            let e = max_difference(
                &fk(&robot, &q).unwrap_or_else(|e| panic!("{e}")),
                &urdf_truth(&u, base, tip, &q),
            );
            assert!(e <= 1e-12, "{toml}: q = {q:?}: {e:e}");
        }
    }
}
