//! Tasks derived from the arm alone (`armgym_env::derive`): checked against the
//! environment's own stepping on fresh random targets (not the derivation's), for
//! self-collision and singularities along every path, for the E2 sphere's hit share and
//! detours; round trips through robot-file and experiment TOML; determinism; bad arms.

mod common;

use armgym_collision::{check_configuration, CollisionScratch, Obstacles};
use armgym_env::derive::{derive_tasks, output, Derivation, DeriveError, DeriveOptions};
use armgym_env::policy::proportional;
use armgym_env::{
    load_robot_with_tasks, EndReason, EndRule, Env, EnvConfig, EnvSpec, InlineTask, Task,
};
use armgym_kinematics::{jacobian, parse_robot, singularity};
use common::robot_file;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn options() -> DeriveOptions {
    DeriveOptions {
        samples: 300,
        ..DeriveOptions::default()
    }
}

fn derive(name: &str) -> Derivation {
    let file = robot_file(name);
    let (robot, model, _) = load_robot_with_tasks(&file).unwrap();
    derive_tasks(&robot, &model, &file, &options()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn spec_of(d: &Derivation, task: &Task) -> Arc<EnvSpec> {
    let (robot, _, _) = load_robot_with_tasks(&d.file).unwrap();
    Arc::new(
        EnvSpec::new(
            robot,
            d.model.clone(),
            task.clone(),
            EnvConfig::for_task(&task.name),
        )
        .unwrap(),
    )
}

/// One episode of the proportional controller from the home, checking every configuration
/// it passes for self-collision (the derivation's model) and σ_min.
fn episode(spec: &Arc<EnvSpec>, goal: [f64; 3]) -> (Option<EndReason>, f64, bool) {
    let mut env = Env::new(spec.clone(), 7, 0);
    let mut obs = env.reset_with_target(goal);
    let mut scratch = CollisionScratch::default();
    let opts = *spec.ik_options();
    let mut min_sv = f64::INFINITY;
    let mut self_collides = false;
    loop {
        let s = env.step(proportional(spec, &obs));
        obs = s.obs;
        let q = env.joints().to_vec();
        let check = check_configuration(
            spec.robot(),
            spec.model(),
            &Obstacles::default(),
            &q,
            &opts,
            &mut scratch,
        )
        .unwrap();
        self_collides |= check.self_collision.is_some();
        let j = jacobian(spec.robot(), &q).unwrap();
        min_sv = min_sv.min(singularity(spec.robot(), &j).min_singular_value);
        // The reason is kept whether a collision truncates or (derived E2) terminates.
        if s.terminated || s.truncated {
            return (s.info.truncation, min_sv, self_collides);
        }
    }
}

fn fresh_targets(task: &Task, n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut g = [0.0; 3];
            for (i, v) in g.iter_mut().enumerate() {
                *v = rng.random_range(task.target.min[i]..=task.target.max[i]);
            }
            g
        })
        .collect()
}

/// Property: every fresh random target of a derived E1 box is reached by the environment's
/// own stepping from the home, and no configuration on the way collides with the arm itself
/// or comes within the derivation's σ_min of a singularity. On a 6R arm (UR3) and the
/// SCARA with a prismatic joint (Epson LS3).
#[test]
fn derived_e1_boxes_are_reached_straight_without_self_collision() {
    for name in ["ur3", "epson_ls3"] {
        let d = derive(name);
        let e1 = d.e1.as_ref().unwrap();
        let spec = spec_of(&d, &e1.task);
        assert!(e1.task.target.min.iter().all(|v| v.is_finite()));
        for g in fresh_targets(&e1.task, 300, 99) {
            let (fail, min_sv, collides) = episode(&spec, g);
            assert_eq!(fail, None, "{name}: target {g:?} not reached");
            assert!(!collides, "{name}: self-collision on the way to {g:?}");
            assert!(
                min_sv >= d.options.min_singular_value,
                "{name}: σ_min {min_sv} on the way to {g:?}"
            );
        }
        assert_eq!(e1.summary.straight_success, 1.0);
        // The Search box holds the Target box and the home with a margin.
        let h = e1.task.home_position(spec.robot());
        let s = &e1.task.search;
        for i in 0..3 {
            assert!(s.min[i] < e1.task.target.min[i] && s.max[i] > e1.task.target.max[i]);
            assert!(s.min[i] < h[i] && h[i] < s.max[i]);
        }
        // The home keeps its margin from the limits and points the tool down.
        assert!(d.home.limit_margin > 0.0, "{name}: {:?}", d.home);
        assert_eq!(d.home.tool_direction, "-z");
    }
}

/// E2: the sphere blocks a share of fresh straight paths near the derived share (inside the
/// requested [0.2, 0.4] up to sampling noise), and the derivation found a detour for every
/// one of its targets; the home is clear of the sphere.
#[test]
fn derived_e2_sphere_blocks_a_share_and_detours_exist() {
    for name in ["ur3", "irb120"] {
        let d = derive(name);
        let e2 =
            d.e2.as_ref()
                .unwrap_or_else(|| panic!("{name}: {:?}", d.e2_error));
        let s = &e2.summary;
        let hit = s.obstacle_hit_share.unwrap();
        assert!((0.2..=0.4).contains(&hit), "{name}: hit share {hit}");
        assert_eq!(s.detour_success, Some(1.0), "{name}");
        let spec = spec_of(&d, &e2.task);
        // It carries the collision rule under which going round is learnable.
        assert_eq!(
            (spec.collision(), spec.collision_penalty()),
            (EndRule::Terminate, 1.0),
            "{name}"
        );
        let mut scratch = CollisionScratch::default();
        let home_check = check_configuration(
            spec.robot(),
            spec.model(),
            spec.obstacles(),
            &e2.task.home,
            spec.ik_options(),
            &mut scratch,
        )
        .unwrap();
        assert!(
            home_check.obstacle.is_none(),
            "{name}: home touches the sphere"
        );
        let targets = fresh_targets(&e2.task, 300, 5);
        let blocked = targets
            .iter()
            .filter(|g| episode(&spec, **g).0 == Some(EndReason::Obstacle))
            .count() as f64
            / targets.len() as f64;
        // 300 draws: a binomial standard deviation below 0.03.
        assert!(
            (blocked - hit).abs() < 0.1,
            "{name}: fresh hit share {blocked} vs derived {hit}"
        );
    }
}

/// Round trips: the derived robot-file TOML, added to the file without its own homes and
/// tasks, reads back as exactly the derived tasks; the inline experiment table too. The same
/// seed derives the same text.
#[test]
fn derived_toml_reads_back_as_the_same_tasks_and_is_deterministic() {
    let d = derive("ur3");
    let text = output::robot_toml(&d, "test");
    let original = std::fs::read_to_string(&d.file).unwrap();
    let mut table: toml::Table = toml::from_str(&original).unwrap();
    table.remove("tasks");
    table.remove("homes");
    let joined = format!("{}\n{text}", toml::to_string(&table).unwrap());
    let doc = parse_robot(&joined, Path::new("joined.toml")).unwrap();
    let tasks = Task::all_from_document(&doc).unwrap();
    let derived: Vec<&Task> = d.tasks().map(|t| &t.task).collect();
    assert_eq!(tasks.iter().collect::<Vec<_>>(), derived);
    for t in d.tasks() {
        let inline = output::inline_task(&d, &t.task.name, "test").unwrap();
        let back = InlineTask::parse(&doc.robot, Path::new("exp.toml"), &inline).unwrap();
        let mut expected = t.task.clone();
        expected.home_name.clear();
        assert_eq!(back.task, expected);
        assert_eq!(back.pairs, None, "UR3 stores its pairs");
    }
    assert_eq!(output::robot_toml(&derive("ur3"), "test"), text);
}

/// A file without colliders and pairs gets generated colliders and a reduced pair list,
/// which the robot-file TOML carries and which reads back.
#[test]
fn a_bare_dh_file_gets_a_pair_list() {
    let src = std::fs::read_to_string(robot_file("ur3")).unwrap();
    let mut table: toml::Table = toml::from_str(&src).unwrap();
    for k in ["tasks", "homes", "colliders", "collision"] {
        table.remove(k);
    }
    let file = temp_file("bare_ur3.toml", &toml::to_string(&table).unwrap());
    let (robot, model, _) = load_robot_with_tasks(&file).unwrap();
    let opts = DeriveOptions {
        pair_samples: 20_000,
        ..options()
    };
    let d = derive_tasks(&robot, &model, &file, &opts).unwrap();
    let pairs = d.pairs.as_ref().expect("pairs derived");
    assert!(pairs.generated);
    assert_eq!(d.model.pairs, pairs.pairs);
    let joined = format!(
        "{}\n{}",
        toml::to_string(&table).unwrap(),
        output::robot_toml(&d, "test")
    );
    let doc = parse_robot(&joined, &file).unwrap();
    let back = armgym_collision::CollisionModel::from_document(&doc).unwrap();
    assert_eq!(back.pairs, d.model.pairs);
    assert_eq!(Task::all_from_document(&doc).unwrap().len(), 2);
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armgym-derive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join(name);
    std::fs::write(&f, text).unwrap();
    f
}

/// An arm whose colliders overlap in every configuration: a clear error naming the file and
/// the colliders, not a panic.
#[test]
fn an_arm_colliding_with_itself_everywhere_is_an_error_naming_the_file() {
    let text = r#"
name = "always colliding"
source = "test"
convention = "standard"
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.0
d = 0.1
alpha = 1.5707963267948966
limits = [-3.0, 3.0]
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.3
d = 0.0
alpha = 0.0
limits = [-3.0, 3.0]
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.3
d = 0.0
alpha = 0.0
limits = [-3.0, 3.0]
[[colliders]]
name = "table"
frame = "base"
center = [0.0, 0.0, 0.0]
size = [5.0, 5.0, 5.0]
[[colliders]]
name = "l1"
frame = 1
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[[colliders]]
name = "l2"
frame = 2
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[[colliders]]
name = "hand"
frame = 3
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[collision]
pairs = [[0, 3]]
"#;
    let file = temp_file("always_colliding.toml", text);
    let (robot, model, _) = load_robot_with_tasks(&file).unwrap();
    let e = derive_tasks(&robot, &model, &file, &options()).unwrap_err();
    assert!(matches!(e, DeriveError::AlwaysSelfColliding { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.contains("always_colliding.toml") && m.contains("`table`") && m.contains("`hand`"),
        "{m}"
    );
}

/// A 5-joint arm (the UR3 without its last joint) cannot hold a full orientation while it
/// moves: no region is reachable with one tool orientation — an error naming the file.
#[test]
fn an_arm_without_a_region_at_one_orientation_is_an_error_naming_the_file() {
    let src = std::fs::read_to_string(robot_file("ur3")).unwrap();
    let mut table: toml::Table = toml::from_str(&src).unwrap();
    for k in ["tasks", "homes", "colliders", "collision"] {
        table.remove(k);
    }
    if let Some(toml::Value::Array(j)) = table.get_mut("joints") {
        j.pop();
    }
    let file = temp_file("ur3_five_joints.toml", &toml::to_string(&table).unwrap());
    let (robot, model, _) = load_robot_with_tasks(&file).unwrap();
    assert_eq!(robot.dof(), 5);
    let opts = DeriveOptions {
        pair_samples: 5_000,
        ..options()
    };
    let e = derive_tasks(&robot, &model, &file, &opts).unwrap_err();
    assert!(matches!(e, DeriveError::NoTargetRegion { .. }), "{e}");
    assert!(e.to_string().contains("ur3_five_joints.toml"), "{e}");
}
