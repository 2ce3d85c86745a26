//! Helpers shared by the environment tests.
#![allow(dead_code)]

use armgym_collision::{Aabb, Obstacle};
use armgym_env::{load_robot_with_tasks, EnvConfig, EnvSpec, Task};
use armgym_kinematics::fk;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The six thesis robots' file stems.
pub const ROBOTS: [&str; 6] = [
    "ur3",
    "irb120",
    "irb120_linear",
    "irb14000_left",
    "irb14000_right",
    "epson_ls3",
];

/// A shipped robot file.
pub fn robot_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../robots/{name}.toml"))
}

/// The environment of a shipped robot's task with a configuration.
pub fn spec(robot: &str, cfg: EnvConfig) -> Arc<EnvSpec> {
    match EnvSpec::load(&robot_file(robot), cfg) {
        Ok(s) => Arc::new(s),
        Err(e) => panic!("{robot}: {e}"),
    }
}

/// A constructed task on a shipped robot: home `home`, a Search box of edge `2·half` around
/// the world origin, targets at the home's end-effector position, an optional obstacle.
pub fn custom(
    robot: &str,
    home: &[f64],
    half: f64,
    obstacle: Option<Obstacle>,
    cfg: EnvConfig,
) -> Arc<EnvSpec> {
    let (r, model, _) = load_robot_with_tasks(&robot_file(robot)).unwrap_or_else(|e| panic!("{e}"));
    let p = fk(&r, home)
        .unwrap_or_else(|e| panic!("{e}"))
        .translation
        .vector;
    let search = Aabb::from_center_size(Vector3::zeros(), Vector3::repeat(2.0 * half));
    let target = Aabb::from_center_size(p, Vector3::zeros());
    let task = Task::new(&r, "constructed", home, search, target, obstacle)
        .unwrap_or_else(|e| panic!("{e}"));
    Arc::new(EnvSpec::new(r, model, task, cfg).unwrap_or_else(|e| panic!("{e}")))
}

/// A fresh temporary directory, unique per call.
pub fn temp_dir(tag: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "armgym-env-test-{}-{}-{tag}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}
