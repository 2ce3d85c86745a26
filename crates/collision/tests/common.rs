//! Shared helpers of the collision tests.
#![allow(dead_code)]

use armgym_collision::CollisionModel;
use armgym_kinematics::Robot;
use std::path::PathBuf;

/// The six thesis robots, by file stem.
pub const ROBOTS: [&str; 6] = [
    "ur3",
    "irb120",
    "irb120_linear",
    "irb14000_left",
    "irb14000_right",
    "epson_ls3",
];

/// Path of a shipped robot file.
pub fn robot_path(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots")).join(format!("{name}.toml"))
}

/// A shipped robot and its collision model.
pub fn load(name: &str) -> (Robot, CollisionModel) {
    CollisionModel::load(&robot_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}
