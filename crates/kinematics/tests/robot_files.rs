//! The shipped robot files: homes, agreement with the thesis's tables, and loader errors.

mod common;
use armgym_kinematics::{
    fk, fk_dh, parse_robot, to_modified, to_standard, Convention, KinematicsError, Pose,
};
use common::*;
use std::path::Path;

/// End-effector positions at the environment homes, THESIS_CODE.md §1.5 (E1, E2).
const HOME_EE: [(&str, [f64; 3], [f64; 3]); 6] = [
    ("ur3", [0.35, 0.0, 0.28], [0.325, -0.125, 0.28]),
    ("irb120", [0.375, 0.0, 0.40], [0.375, -0.115, 0.375]),
    ("irb120_linear", [0.375, 0.40, 0.513], [0.375, 0.285, 0.485]),
    (
        "irb14000_right",
        [0.385, -0.185, 0.22],
        [0.385, -0.30, 0.22],
    ),
    ("irb14000_left", [0.385, 0.185, 0.22], [0.385, 0.30, 0.22]),
    ("epson_ls3", [0.25, 0.0, 0.12], [0.25, -0.10, 0.12]),
];

#[test]
fn homes_reproduce_thesis_end_effector_positions() {
    for (name, e1, e2) in HOME_EE {
        let r = robot(name);
        // The homes are given to 5 decimals of a degree; the YuMi base to 4 decimals (see its
        // `source`), which moves its end-effector by up to 2.3e-5 m.
        let tol = if name.starts_with("irb14000") {
            3e-5
        } else {
            2e-6
        };
        for (home, want) in [("e1", e1), ("e2", e2)] {
            let q = r
                .home(home)
                .unwrap_or_else(|| panic!("{name}: no home {home}"));
            let p = fk(&r, q).unwrap().translation.vector;
            for k in 0..3 {
                assert!(
                    (p[k] - want[k]).abs() < tol,
                    "{name} {home}: end-effector {p:?}, thesis {want:?}"
                );
            }
        }
        assert!(r.home("nominal").is_some(), "{name}: nominal home");
    }
}

#[test]
fn text_standard_and_modified_tables_agree() {
    let mut rng = Lcg(0x9e3779b97f4a7c15);
    for (name, std_rows, mod_rows, prismatic) in text_tables() {
        let s = table(
            name,
            Convention::Standard,
            &std_rows,
            &prismatic,
            Pose::identity(),
        );
        let m = table(
            name,
            Convention::Modified,
            &mod_rows,
            &prismatic,
            Pose::identity(),
        );
        let mut worst = 0.0f64;
        for _ in 0..10_000 {
            let q = rng.config(&s);
            worst = worst.max(pose_diff(&fk_dh(&s, &q).unwrap(), &fk_dh(&m, &q).unwrap()));
            worst = worst.max(pose_diff(&fk(&s, &q).unwrap(), &fk(&m, &q).unwrap()));
        }
        assert!(
            worst < 1e-14,
            "{name}: standard vs modified differ by {worst:e}"
        );
    }
}

#[test]
fn code_modified_tables_agree_with_shipped_files() {
    let mut rng = Lcg(12345);
    for (name, rows, prismatic) in code_modified_tables() {
        let shipped = robot(name);
        let m = table(
            name,
            Convention::Modified,
            &rows,
            &prismatic,
            *shipped.base(),
        );
        let mut worst = 0.0f64;
        for _ in 0..10_000 {
            let q = rng.config(&shipped);
            worst = worst.max(pose_diff(
                &fk_dh(&shipped, &q).unwrap(),
                &fk_dh(&m, &q).unwrap(),
            ));
        }
        assert!(
            worst < 1e-14,
            "{name}: code's modified table vs file differ by {worst:e}"
        );
    }
}

#[test]
fn conversion_round_trips_keep_poses_and_rows() {
    let mut rng = Lcg(77);
    for name in ROBOTS {
        let r = robot(name);
        let m = to_modified(&r).unwrap();
        let s = to_standard(&m).unwrap();
        assert_eq!(m.convention(), Convention::Modified);
        assert_eq!(
            s.joints(),
            r.joints(),
            "{name}: standard → modified → standard"
        );
        assert_eq!(s.homes(), r.homes());
        for _ in 0..1000 {
            let q = rng.config(&r);
            let want = fk_dh(&r, &q).unwrap();
            assert!(pose_diff(&want, &fk_dh(&m, &q).unwrap()) < 1e-14, "{name}");
            assert!(pose_diff(&want, &fk(&m, &q).unwrap()) < 1e-14, "{name}");
            assert!(pose_diff(&want, &fk(&s, &q).unwrap()) < 1e-14, "{name}");
        }
    }
}

#[test]
fn modified_conversion_matches_code_tables() {
    // Converting a shipped (standard) file must give the code's modified rows exactly.
    for (name, rows, _) in code_modified_tables() {
        let m = to_modified(&robot(name)).unwrap();
        for (i, (j, row)) in m.joints().iter().zip(&rows).enumerate() {
            let got = (j.theta, j.a, j.d, j.alpha);
            assert!(
                (got.0 - row.0).abs() < 1e-15
                    && (got.1 - row.1).abs() < 1e-15
                    && (got.2 - row.2).abs() < 1e-15
                    && (got.3 - row.3).abs() < 1e-15,
                "{name} row {i}: {got:?} vs code {row:?}"
            );
        }
    }
}

fn parse_err(text: &str) -> String {
    match parse_robot(text, Path::new("robots/bad.toml")).and_then(|d| d.deny_rest(&[]).map(|_| d))
    {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const GOOD: &str = r#"
name = "two-link"
source = "test"
convention = "standard"
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.5
d = 0
alpha = 0.0
limits = [-3.0, 3.0]
[[joints]]
kind = "prismatic"
theta = 0.0
a = 0.0
d = 0.1
alpha = 0.0
limits = [0.0, 0.2]
direction = -1
"#;

#[test]
fn good_file_loads_with_defaults() {
    let d = parse_robot(GOOD, Path::new("x.toml")).unwrap();
    d.deny_rest(&[]).unwrap();
    assert_eq!(d.robot.dof(), 2);
    assert_eq!(d.robot.joints()[1].direction, -1.0);
    assert_eq!(*d.robot.base(), Pose::identity());
    // q2 = 0.1 with direction −1 cancels d = 0.1: the tip is at (0.5, 0, 0).
    let p = fk(&d.robot, &[0.0, 0.1]).unwrap().translation.vector;
    assert!((p - nalgebra::Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn errors_name_file_key_and_expectation() {
    let cases: Vec<(String, &[&str])> = vec![
        (
            GOOD.replace("limits = [-3.0, 3.0]", "limits = [3.0, -3.0]"),
            &["robots/bad.toml", "joints[0].limits", "lower <= upper"],
        ),
        (
            GOOD.replace("direction = -1", "direction = 2"),
            &["joints[1].direction", "1 or -1"],
        ),
        (
            GOOD.replace("a = 0.5", "a = nan"),
            &["joints[0].a", "finite"],
        ),
        (
            GOOD.replace("kind = \"revolute\"", "kind = \"rotary\""),
            &["robots/bad.toml", "rotary", "revolute"],
        ),
        (
            GOOD.replace(
                "alpha = 0.0\nlimits = [-3.0, 3.0]",
                "alpha = 0.0\nlimits = [-3.0, 3.0]\nbogus = 1",
            ),
            &["bogus", "line"],
        ),
        (
            GOOD.replace("convention = \"standard\"", "convention = \"craig\""),
            &["craig", "standard", "modified"],
        ),
        (
            GOOD.replace(
                "name = \"two-link\"",
                "name = \"two-link\"\nextra_section = 3",
            ),
            &["extra_section", "line 3", "expected one of"],
        ),
        (GOOD.replace("d = 0.1\n", ""), &["missing field `d`"]),
        (
            GOOD.replace("direction = -1", "direction = -1\naxis = \"y\""),
            &["y"],
        ),
        (
            GOOD.replace(
                "kind = \"revolute\"\n",
                "kind = \"revolute\"\naxis = \"x\"\n",
            ),
            &["joints[0].axis", "prismatic"],
        ),
        (
            format!("{GOOD}\n[homes]\nh = [0.0, 0.5]\n"),
            &["homes.h[1]", "limits"],
        ),
        (
            format!("{GOOD}\n[homes]\nh = [0.0]\n"),
            &["homes.h", "2 joint values"],
        ),
        (
            format!("{GOOD}\n[base]\ntranslation = [0, 0, 0]\nrpy = [0, 0]\n"),
            &["rpy"],
        ),
        (
            format!("{GOOD}\n[tool]\ntranslation = [0, 0, 0]\nrpy = [0, 0, 0]\nscale = 2\n"),
            &["scale"],
        ),
        (
            "name = \"x\"\nsource = \"s\"\nconvention = \"standard\"\njoints = []\n".to_string(),
            &["joints", "1 to 8 joints"],
        ),
        ("not toml at all [".to_string(), &["robots/bad.toml"]),
    ];
    for (text, needles) in cases {
        let msg = parse_err(&text);
        for n in needles {
            assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
        }
    }
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let e = armgym_kinematics::load_robot(Path::new("robots/nope.toml")).unwrap_err();
    assert!(matches!(e, KinematicsError::Io { .. }));
    assert!(e.to_string().contains("robots/nope.toml"));
}
