//! Environment configuration and experiment files: the thesis's defaults, the presets, TOML
//! parsing with unknown keys rejected, and errors naming the file and key.

mod common;

use armgym_collision::SphereMode;
use armgym_env::{
    experiment::AGENT_SECTIONS, EnvConfig, EnvSpec, Experiment, IkPreset, JointProfile, RewardKind,
    VelocityObservation,
};
use common::{robot_file, spec, temp_dir};
use std::path::Path;

#[test]
fn defaults_are_the_thesis_code() {
    let c = EnvConfig::default();
    assert_eq!(c.task, "e1");
    assert_eq!(c.step_size, 0.04);
    assert_eq!(c.max_steps, 100);
    assert_eq!(c.reward, None);
    assert_eq!(c.obstacle_penalty, 0.01);
    assert_eq!(c.success_distance, 0.01);
    assert!(c.terminate_on_success);
    assert_eq!(c.profile, JointProfile::Quintic);
    assert_eq!(c.step_duration, 0.1);
    assert_eq!(c.swept_samples, 0);
    assert!(!c.normalize_observations);
    assert_eq!(c.sphere_mode, SphereMode::Aabb);
    assert_eq!(c.velocity, VelocityObservation::Final);
    assert_eq!(c.obstacle_margin, 0.002);
    // The collision rule follows the task unless given (EnvSpec resolves it).
    assert_eq!(c.collision, None);
    assert_eq!(c.collision_penalty, None);
    assert_eq!(c.failure, None);
    assert_eq!(c.failure_penalty, None);
    let o = c.ik.options();
    assert_eq!(o.ik.method, armgym_kinematics::IkMethod::LevenbergMarquardt);
    assert_eq!(o.ik.waypoints, 5);
    assert_eq!(o.ik.max_iterations, 100);
    assert_eq!(o.ik.tolerance, 1e-30);
    assert_eq!(o.ik.damping_bias, 1e-4);
    assert_eq!(o.singular_threshold, 1e-10);
    assert!(o.check_self_collision && o.check_obstacles);
    let f = IkPreset::Fast.options();
    assert_eq!((f.ik.waypoints, f.ik.tolerance), (1, 1e-20));
    assert_eq!(f.ik.max_iterations, 100);
    // The empty section is the default.
    assert_eq!(EnvConfig::parse("", Path::new("x.toml")).ok(), Some(c));
    // The reward follows the task: E1 without obstacle, E2 with.
    assert_eq!(
        spec("ur3", EnvConfig::default()).reward_kind(),
        RewardKind::E1
    );
    assert_eq!(
        spec("ur3", EnvConfig::for_task("e2")).reward_kind(),
        RewardKind::E2
    );
}

#[test]
fn toml_keys_override_and_unknown_keys_are_errors() {
    let text = "task = \"e2\"\nstep_size = 0.01\nreward = \"e1\"\nprofile = \"trapezoidal\"\n\
                swept_samples = 4\nsphere_mode = \"ball\"\nterminate_on_success = false\n\
                velocity = \"mean\"\n[ik]\npreset = \"fast\"\nmax_iterations = 50\n";
    let c = EnvConfig::parse(text, Path::new("x.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.step_size, 0.01);
    assert_eq!(c.reward, Some(RewardKind::E1));
    assert_eq!(c.profile, JointProfile::Trapezoidal);
    assert_eq!(c.sphere_mode, SphereMode::Ball);
    assert_eq!(c.velocity, VelocityObservation::Mean);
    let o = c.ik.options();
    assert_eq!(
        (o.ik.waypoints, o.ik.max_iterations, o.ik.tolerance),
        (1, 50, 1e-20)
    );
    let s = spec("ur3", c);
    assert_eq!(s.reward_kind(), RewardKind::E1);
    assert_eq!(s.sweep_fractions().len(), 4);

    for (text, needles) in [
        (
            "step_sise = 0.04",
            &["x.toml", "step_sise", "step_size"][..],
        ),
        ("[ik]\npreset = \"slow\"", &["x.toml", "slow", "thesis"]),
        ("[ik]\nwaypionts = 2", &["x.toml", "waypionts"]),
        ("step_size = -0.04", &["x.toml", "step_size", "> 0"]),
        ("max_steps = 0", &["x.toml", "max_steps"]),
        (
            "velocity = \"average\"",
            &["x.toml", "average", "final", "mean"],
        ),
        ("[ik]\nwaypoints = 0", &["x.toml", "ik.waypoints"]),
        ("swept_samples = 100000", &["x.toml", "swept_samples"]),
        (
            "obstacle_margin = -0.001",
            &["x.toml", "obstacle_margin", ">= 0"],
        ),
        (
            "collision_penalty = -1.0",
            &["x.toml", "collision_penalty", ">= 0"],
        ),
        (
            "failure_penalty = inf",
            &["x.toml", "failure_penalty", ">= 0"],
        ),
        (
            "failure = \"ignore\"",
            &["x.toml", "ignore", "truncate", "terminate"],
        ),
        (
            "collision = \"stop\"",
            &["x.toml", "stop", "truncate", "terminate"],
        ),
    ] {
        match EnvConfig::parse(text, Path::new("x.toml")) {
            Ok(c) => panic!("accepted {text:?}: {c:?}"),
            Err(e) => {
                let m = e.to_string();
                for n in needles {
                    assert!(m.contains(n), "{m:?} lacks {n:?}");
                }
            }
        }
    }
    // E2 reward on a task without an obstacle.
    let c = EnvConfig {
        reward: Some(RewardKind::E2),
        ..EnvConfig::default()
    };
    let e = EnvSpec::load(&robot_file("ur3"), c)
        .map(|_| ())
        .unwrap_err();
    assert!(e.to_string().contains("reward"), "{e}");
}

#[test]
fn the_example_experiment_loads() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/e1_ur3_random.toml");
    let exp = Experiment::load(&file).unwrap_or_else(|e| panic!("{e}"));
    // Every key it writes is the default (reward spelled out as the E1 it resolves to).
    let want = EnvConfig {
        reward: Some(RewardKind::E1),
        ..EnvConfig::default()
    };
    assert_eq!(exp.environment, want);
    assert!(exp.robot_file.ends_with("robots/ur3.toml"));
    let s = exp.spec().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.task().name, "e1");
}

#[test]
fn experiments_ignore_agent_sections_and_reject_other_keys() {
    let dir = temp_dir("experiment");
    let robot = robot_file("ur3");
    let robot = robot.to_str().unwrap_or_else(|| panic!("non-UTF-8 path"));
    let good = format!(
        "[robot]\nfile = {robot:?}\n[environment]\ntask = \"e2\"\n[environment.ik]\npreset = \"fast\"\n\
         [agent]\nkind = \"td3\"\n[training]\nsteps = 100\n[logging]\ndir = \"runs\"\n"
    );
    let exp = Experiment::parse(&good, &dir.join("x.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(exp.environment.task, "e2");
    assert_eq!(exp.environment.ik.preset, IkPreset::Fast);
    let mut kept: Vec<&str> = exp.agent_sections.keys().map(String::as_str).collect();
    let mut want = AGENT_SECTIONS.to_vec();
    kept.sort_unstable();
    want.sort_unstable();
    assert_eq!(kept, want);

    // A relative robot path resolves against the experiment file's ancestors.
    let nested = dir.join("experiments");
    std::fs::create_dir_all(dir.join("robots")).unwrap_or_else(|e| panic!("{e}"));
    std::fs::create_dir_all(&nested).unwrap_or_else(|e| panic!("{e}"));
    std::fs::copy(robot_file("ur3"), dir.join("robots/ur3.toml")).unwrap_or_else(|e| panic!("{e}"));
    let rel = "[robot]\nfile = \"robots/ur3.toml\"\n";
    let exp = Experiment::parse(rel, &nested.join("x.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(exp.robot_file, dir.join("robots/ur3.toml"));

    for (text, needles) in [
        (
            format!("[robot]\nfile = {robot:?}\n[agents]\nkind = \"td3\"\n"),
            &["x.toml", "agents", "environment"][..],
        ),
        (
            format!("[robot]\nfile = {robot:?}\n[environment]\nstep = 0.04\n"),
            &["x.toml", "environment", "step", "line 4"],
        ),
        (
            format!("[robot]\nfile = {robot:?}\n[environment]\nstep_size = 0\n"),
            &["x.toml", "environment.step_size"],
        ),
        (
            format!("[robot]\npath = {robot:?}\n"),
            &["x.toml", "robot", "path"],
        ),
        (
            "[robot]\nfile = \"robots/none.toml\"\n".to_string(),
            &["x.toml", "robot.file", "robots/none.toml"],
        ),
        (
            "[environment]\ntask = \"e1\"\n".to_string(),
            &["x.toml", "robot"],
        ),
    ] {
        match Experiment::parse(&text, &dir.join("x.toml")) {
            Ok(e) => panic!("accepted {text:?}: {e:?}"),
            Err(e) => {
                let m = e.to_string();
                for n in needles {
                    assert!(m.contains(n), "{m:?} lacks {n:?}");
                }
            }
        }
    }
    // A task the robot file does not define.
    let text = format!("[robot]\nfile = {robot:?}\n[environment]\ntask = \"e7\"\n");
    let exp = Experiment::parse(&text, &dir.join("x.toml")).unwrap_or_else(|e| panic!("{e}"));
    let m = exp.spec().map(|_| ()).unwrap_err().to_string();
    assert!(
        m.contains("e7") && m.contains("e1, e1_derived, e2, e2_derived"),
        "{m}"
    );
}

/// The E2 obstacle is checked grown by `obstacle_margin` per side: UR3's sphere (radius
/// 0.015 m, THESIS_CODE §1.6) as the 0.034 m box PyBullet's `getAABB` gives it by default, as
/// its bare 0.030 m box with margin 0, and as a ball of 0.017 m in ball mode.
#[test]
fn the_obstacle_grows_by_the_margin() {
    let default = spec("ur3", EnvConfig::for_task("e2"));
    let o = default.obstacles();
    assert_eq!((o.items.len(), o.margin), (1, 0.002));
    let c = o.items[0].aabb().center();
    let along = |d: f64| c + nalgebra::Vector3::new(d, 0.0, 0.0);
    let diagonal = |d: f64| c + nalgebra::Vector3::repeat(d);
    assert!((o.distance(&along(0.0165)) + 0.0005).abs() < 1e-12);
    assert!((o.distance(&along(0.020)) - 0.003).abs() < 1e-12);
    // A box: the corner is 0.017 out along every axis.
    assert!(o.distance(&diagonal(0.0169)) < 0.0);
    let bare = spec(
        "ur3",
        EnvConfig {
            obstacle_margin: 0.0,
            ..EnvConfig::for_task("e2")
        },
    );
    assert!((bare.obstacles().distance(&along(0.0165)) - 0.0015).abs() < 1e-12);
    let ball = spec(
        "ur3",
        EnvConfig {
            sphere_mode: SphereMode::Ball,
            ..EnvConfig::for_task("e2")
        },
    );
    let b = ball.obstacles();
    assert!((b.distance(&along(0.0165)) + 0.0005).abs() < 1e-12);
    let r = 0.0169 * 3f64.sqrt();
    assert!((b.distance(&diagonal(0.0169)) - (r - 0.017)).abs() < 1e-12);
}
