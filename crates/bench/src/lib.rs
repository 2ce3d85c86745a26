//! Benchmarks that reproduce the thesis's tables and time armgym's hot paths: a leaf above the
//! libraries it measures (kinematics, collision, env); `armgym bench …` parses its options and
//! calls it.
//!
//! | module (file) | what |
//! |---|---|
//! | `kinematics` | [`kinematics::run`]: FK timings (Table 5.1), IK along a trajectory (Table 5.3), IK of environment steps |
//! | `collision` | [`collision::run`]: colliders and pair reduction (Table 5.2), self-collision check times |
//! | `env` | [`env::run`]: reach environments stepped in parallel, where a step's time goes, the proportional controller on every robot |
//! | `robots` | [`THESIS_ROBOTS`]: the six arms and the thesis's figures for them (one table) |
//! | `report` | [`median`], [`load_average`], [`cpu_model`], [`utc_now`], [`robots_dir`]: what every report shares |
//! | `error` | [`BenchError`] |
//!
//! Every bench returns its Markdown report as a string; writing it anywhere is the caller's
//! choice. Draws are seeded: two runs on one machine differ only in their time columns.

#![warn(missing_docs)]

pub mod collision;
pub mod env;
mod error;
pub mod kinematics;
mod report;
mod robots;

pub use error::BenchError;
pub use report::{
    civil_utc, command_line, cpu_model, load_average, median, robots_dir, spin_up, utc_now,
};
pub use robots::{ThesisRobot, THESIS_ROBOTS};

use armgym_collision::CollisionModel;
use armgym_kinematics::Robot;
use std::path::Path;

/// Loads a robot file with its collision model; any failure is [`BenchError::Input`] naming
/// the file and key.
fn load_robot_and_model(path: &Path) -> Result<(Robot, CollisionModel), BenchError> {
    CollisionModel::load(path).map_err(|e| BenchError::Input(e.to_string()))
}
