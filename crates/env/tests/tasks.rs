//! Task geometry in the robot files: the thesis's boxes, homes and obstacles for all six
//! robots (THESIS_CODE.md §1.5–§1.6), targets inside their box, and errors naming file and key.

mod common;

use armgym_collision::{CollisionModel, Obstacle};
use armgym_env::{EnvConfig, EnvError, EnvSpec, Task};
use armgym_kinematics::parse_robot;
use common::{robot_file, spec, temp_dir, ROBOTS};
use nalgebra::Vector3;
use std::path::Path;

type V3 = [f64; 3];
/// A box as (centre, size).
type BoxCs = (V3, V3);

/// THESIS_CODE.md §1.6: Search (centre, size), Target E1, Target E2, obstacle centre, radius.
const BOXES: [(&str, BoxCs, BoxCs, BoxCs, V3, f64); 6] = [
    (
        "ur3",
        ([0.325, 0.0, 0.170], [0.20, 0.35, 0.30]),
        ([0.325, 0.0, 0.095], [0.125, 0.25, 0.10]),
        ([0.325, 0.1, 0.10], [0.125, 0.10, 0.125]),
        [0.325, -0.10, 0.20],
        0.015,
    ),
    (
        "irb120",
        ([0.375, 0.0, 0.245], [0.20, 0.375, 0.375]),
        ([0.375, 0.0, 0.155], [0.15, 0.25, 0.15]),
        ([0.375, 0.115, 0.155], [0.125, 0.10, 0.155]),
        [0.375, -0.085, 0.275],
        0.015,
    ),
    (
        "irb120_linear",
        ([0.375, 0.4, 0.358], [0.20, 0.375, 0.375]),
        ([0.375, 0.4, 0.273], [0.15, 0.25, 0.15]),
        ([0.375, 0.515, 0.268], [0.125, 0.10, 0.155]),
        [0.375, 0.29, 0.363],
        0.015,
    ),
    (
        "irb14000_right",
        ([0.385, -0.185, 0.135], [0.175, 0.275, 0.225]),
        ([0.385, -0.185, 0.065], [0.10, 0.20, 0.05]),
        ([0.385, -0.105, 0.095], [0.10, 0.075, 0.115]),
        [0.385, -0.280, 0.125],
        0.0075,
    ),
    (
        "irb14000_left",
        ([0.385, 0.185, 0.135], [0.175, 0.275, 0.225]),
        ([0.385, 0.185, 0.065], [0.10, 0.20, 0.05]),
        ([0.385, 0.105, 0.095], [0.10, 0.075, 0.115]),
        [0.385, 0.275, 0.13],
        0.0075,
    ),
    (
        "epson_ls3",
        ([0.25, 0.0, 0.08], [0.20, 0.30, 0.12]),
        ([0.25, 0.0, 0.06], [0.15, 0.25, 0.05]),
        ([0.25, 0.08, 0.075], [0.125, 0.075, 0.10]),
        [0.25, -0.05, 0.07],
        0.0075,
    ),
];

/// THESIS_CODE.md §1.5: end-effector position at the E1 and E2 homes.
const HOMES: [(&str, V3, V3); 6] = [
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

fn close(a: &Vector3<f64>, b: &V3, tol: f64) -> bool {
    (a - Vector3::from(*b)).amax() <= tol
}

#[test]
fn robot_files_hold_the_thesis_boxes_and_obstacles() {
    for (name, search, t1, t2, oc, radius) in BOXES {
        for (task, target) in [("e1", t1), ("e2", t2)] {
            let s = spec(name, EnvConfig::for_task(task));
            let t = s.task();
            assert_eq!(t.home_name, task, "{name} {task}");
            assert!(close(&t.search.center(), &search.0, 1e-12), "{name} {task}");
            assert!(close(&(2.0 * t.search.half_extents()), &search.1, 1e-12));
            assert!(close(&t.target.center(), &target.0, 1e-12), "{name} {task}");
            assert!(close(&(2.0 * t.target.half_extents()), &target.1, 1e-12));
            match (task, t.obstacle) {
                ("e1", None) => {}
                ("e2", Some(Obstacle::Sphere { center, radius: r })) => {
                    assert!(close(&center, &oc, 1e-12), "{name}");
                    assert_eq!(r, radius, "{name}");
                }
                other => panic!("{name}: unexpected obstacle {other:?}"),
            }
        }
    }
    // The bounds THESIS_CODE.md lists for the UR3 (inclusive min..max per axis).
    let s = spec("ur3", EnvConfig::default());
    let b = &s.task().search;
    assert!(close(&b.min, &[0.225, -0.175, 0.02], 1e-12));
    assert!(close(&b.max, &[0.425, 0.175, 0.32], 1e-12));
    let b = spec("ur3", EnvConfig::for_task("e2")).task().target;
    assert!(close(&b.min, &[0.2625, 0.05, 0.0375], 1e-12));
    assert!(close(&b.max, &[0.3875, 0.15, 0.1625], 1e-12));
}

#[test]
fn homes_reproduce_the_thesis_end_effector_positions() {
    for (name, e1, e2) in HOMES {
        // The homes are given to 1e-5 degree; the YuMi bases are the nearest rotations to the
        // code's 4-decimal matrices, which moves the end-effector by up to 2.3e-5 m.
        let tol = if name.starts_with("irb14000") {
            3e-5
        } else {
            1e-6
        };
        for (task, want) in [("e1", e1), ("e2", e2)] {
            let s = spec(name, EnvConfig::for_task(task));
            let p = s.home_position();
            assert!(
                close(&p, &want, tol),
                "{name} {task}: home end-effector at {:?}, thesis {want:?}",
                p.as_slice()
            );
            let obs = armgym_env::Env::new(s.clone(), 0, 0).observation();
            assert!(close(&s.decode_position(&obs[6..9]), &want, tol + 1e-7));
        }
    }
}

#[test]
fn targets_are_uniform_inside_their_box() {
    for name in ROBOTS {
        for task in ["e1", "e2"] {
            let s = spec(name, EnvConfig::for_task(task));
            let b = s.task().target;
            let mut env = armgym_env::Env::new(s.clone(), 11, 3);
            let mut lo = Vector3::repeat(f64::INFINITY);
            let mut hi = Vector3::repeat(f64::NEG_INFINITY);
            let mut mean = Vector3::zeros();
            let n = 4000;
            for _ in 0..n {
                env.reset();
                let g = Vector3::from(env.goal());
                assert!(b.contains(&g), "{name} {task}: target {g:?} outside {b:?}");
                lo = lo.inf(&g);
                hi = hi.sup(&g);
                mean += g / n as f64;
            }
            let size = b.max - b.min;
            for i in 0..3 {
                // The draws cover the box (within 1 % of each face) and centre on it.
                assert!(lo[i] - b.min[i] < 0.01 * size[i], "{name} {task} axis {i}");
                assert!(b.max[i] - hi[i] < 0.01 * size[i], "{name} {task} axis {i}");
                assert!((mean[i] - b.center()[i]).abs() < 0.03 * size[i]);
            }
        }
    }
}

fn ur3_text() -> String {
    std::fs::read_to_string(robot_file("ur3")).unwrap_or_else(|e| panic!("{e}"))
}

fn task_error(text: &str, task: &str) -> String {
    let doc = parse_robot(text, Path::new("robots/bad.toml")).unwrap_or_else(|e| panic!("{e}"));
    match Task::from_document(&doc, task) {
        Ok(t) => panic!("accepted {t:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn task_errors_name_the_file_and_key() {
    let text = ur3_text();
    let cases: Vec<(String, &str, &[&str])> = vec![
        (
            text.replace(
                "[tasks.e1]\nhome = \"e1\"",
                "[tasks.e1]\nhome = \"e1\"\ncolour = 1",
            ),
            "e1",
            &["robots/bad.toml", "tasks.e1", "colour", "line"],
        ),
        (
            text.replace("[tasks.e1]\nhome = \"e1\"", "[tasks.e1]\nhome = \"folded\""),
            "e1",
            &[
                "robots/bad.toml",
                "tasks.e1.home",
                "e1, e2, nominal",
                "folded",
            ],
        ),
        (
            text.replace(
                "target = { center = [0.325, 0.0, 0.095]",
                "target = { center = [0.425, 0.0, 0.095]",
            ),
            "e1",
            &[
                "robots/bad.toml",
                "tasks.e1.target",
                "inside tasks.e1.search",
            ],
        ),
        (
            text.replace(
                "radius = 0.015 }",
                "radius = 0.015, size = [0.1, 0.1, 0.1] }",
            ),
            "e2",
            &["robots/bad.toml", "tasks.e2.obstacle", "not both"],
        ),
        (
            text.replace(
                "[tasks.e2]\nhome = \"e2\"",
                "[tasks.e2]\nhome = \"e2\"\ncollision_penalty = -1.0",
            ),
            "e2",
            &[
                "robots/bad.toml",
                "tasks.e2.collision_penalty",
                ">= 0",
                "-1",
            ],
        ),
        (
            text.replace(
                "[tasks.e1]\nhome = \"e1\"",
                "[tasks.e1]\nhome = \"e1\"\nfailure = \"terminate\"\nfailure_penalty = -0.5",
            ),
            "e1",
            &[
                "robots/bad.toml",
                "tasks.e1.failure_penalty",
                ">= 0",
                "-0.5",
            ],
        ),
        (
            text.replace(
                "[tasks.e2]\nhome = \"e2\"",
                "[tasks.e2]\nhome = \"e2\"\ncollision = \"bounce\"",
            ),
            "e2",
            &[
                "robots/bad.toml",
                "tasks.e2",
                "bounce",
                "truncate",
                "terminate",
            ],
        ),
        (
            text.replace("radius = 0.015 }", "radius = -0.015 }"),
            "e2",
            &["robots/bad.toml", "tasks.e2.obstacle.radius", ">= 0"],
        ),
        (
            text.replacen("size = [0.2, 0.35, 0.3]", "size = [0.2, -0.35, 0.3]", 1),
            "e1",
            &["robots/bad.toml", "tasks.e1.search.size", ">= 0"],
        ),
        (
            text.replacen(
                "search = { center = [0.325, 0.0, 0.17], size = [0.2, 0.35, 0.3] }",
                "search = { center = [0.325, 0.0, 0.1], size = [0.2, 0.35, 0.2] }",
                1,
            ),
            "e1",
            &["robots/bad.toml", "tasks.e1.home", "end-effector lies in"],
        ),
        (
            text.replace("[tasks.e2]\nhome = \"e2\"\n", "[tasks.e2]\n"),
            "e2",
            &["robots/bad.toml", "tasks.e2", "home"],
        ),
        (
            text.clone(),
            "e3",
            &[
                "robots/bad.toml",
                "no task `e3`",
                "e1, e1_derived, e2, e2_derived",
            ],
        ),
    ];
    for (text, task, needles) in cases {
        let msg = task_error(&text, task);
        for n in needles {
            assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
        }
    }
}

#[test]
fn whole_robot_files_load_through_every_layer() {
    for name in ROBOTS {
        // The collision crate's loader accepts the `tasks` section it does not read …
        assert!(CollisionModel::load(&robot_file(name)).is_ok(), "{name}");
        // … and this crate's loader reads all three layers.
        let (robot, model, tasks) =
            armgym_env::load_robot_with_tasks(&robot_file(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(robot.dof() >= 4 && !model.is_empty());
        let names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
        // The thesis's tasks and those `armgym task derive --suffix _derived` wrote (IRB
        // 14000 right and Epson LS3 have no derived E2), in name order.
        let thesis: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| !n.ends_with("_derived"))
            .collect();
        assert_eq!(thesis, ["e1", "e2"], "{name}");
        assert!(names.contains(&"e1_derived"), "{name}: {names:?}");
    }
    // An unknown top-level key is still rejected, naming it.
    let dir = temp_dir("unknown-key");
    let bad = dir.join("ur3.toml");
    std::fs::write(&bad, format!("{}\n[taskz.e1]\nhome = \"e1\"\n", ur3_text()))
        .unwrap_or_else(|e| panic!("{e}"));
    match armgym_env::load_robot_with_tasks(&bad) {
        Err(EnvError::Kinematics(e)) => {
            let m = e.to_string();
            assert!(m.contains("taskz") && m.contains("tasks"), "{m}");
        }
        other => panic!("accepted or wrong error: {other:?}"),
    }
}

#[test]
fn a_user_robot_file_can_define_its_own_task() {
    let text = format!(
        "{}\n[tasks.shelf]\nhome = \"e1\"\nsource = \"a user's task\"\n\
         search = {{ center = [0.3, 0.0, 0.2], size = [0.3, 0.4, 0.4] }}\n\
         target = {{ center = [0.3, 0.1, 0.1], size = [0.05, 0.05, 0.05] }}\n\
         obstacle = {{ center = [0.3, -0.1, 0.1], size = [0.05, 0.05, 0.3] }}\n",
        ur3_text()
    );
    let dir = temp_dir("user-task");
    let file = dir.join("my_ur3.toml");
    std::fs::write(&file, text).unwrap_or_else(|e| panic!("{e}"));
    let s = EnvSpec::load(&file, EnvConfig::for_task("shelf")).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(s.task().obstacle, Some(Obstacle::Box(_))));
    // With an obstacle the default reward is E2.
    assert_eq!(s.reward_kind(), armgym_env::RewardKind::E2);
    let mut env = armgym_env::Env::new(std::sync::Arc::new(s), 0, 0);
    let step = env.step([0.0, 0.5, -0.5]);
    assert!(step.reward < 0.0);
}

#[test]
fn static_targets_are_the_thesis_s_and_inside_the_target_box() {
    // THESIS_CODE.md §2.4's example for the UR3's E1.
    let t = spec("ur3", EnvConfig::default()).task().static_target();
    assert!(
        close(&Vector3::from(t), &[0.35625, -0.0625, 0.095], 1e-12),
        "{t:?}"
    );
    // E2's Target box is [0.2625, 0.3875] × [0.05, 0.15] × [0.0375, 0.1625] (checked above):
    // centre (0.325, 0.10, 0.10), size (0.125, 0.10, 0.125).
    let t = spec("ur3", EnvConfig::for_task("e2"))
        .task()
        .static_target();
    assert!(
        close(&Vector3::from(t), &[0.35625, 0.075, 0.10], 1e-12),
        "{t:?}"
    );
    for (name, ..) in BOXES {
        for task in ["e1", "e2"] {
            let s = spec(name, EnvConfig::for_task(task));
            let t = Vector3::from(s.task().static_target());
            assert!(s.task().target.contains(&t), "{name} {task}: {t:?}");
        }
    }
}
