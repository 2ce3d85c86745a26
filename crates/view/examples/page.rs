//! Writes a view of a straight-line joint motion of a robot file's arm, from its first task's
//! home (or all zeros) to 0.4 rad further on every joint:
//!
//! `cargo run --release --example page -- [ROBOT.toml] [OUT.html]`
//! (default `robots/ur3.toml`, `view_example.html`).

use armgym_env::load_robot_with_tasks;
use armgym_view::{page, PageOptions, Scene, ViewEpisode};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let robot_file = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml"));
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("view_example.html"));
    let (robot, model, tasks) = load_robot_with_tasks(&robot_file)?;
    let task = tasks.first();
    let start: Vec<f64> = task.map_or_else(|| vec![0.0; robot.dof()], |t| t.home.to_vec());
    let frames: Vec<Vec<f64>> = (0..=40)
        .map(|k| start.iter().map(|q| q + 0.4 * k as f64 / 40.0).collect())
        .collect();
    let episode = ViewEpisode::trajectory(&robot, "straight joint motion", frames)?;
    let scene = Scene::new(&robot, &model, task);
    let html = page(
        &robot,
        &scene,
        &[episode],
        &PageOptions::titled(&format!("{}: a straight joint motion", robot.name())),
    )?;
    std::fs::write(&out, html)?;
    println!("wrote {}", out.display());
    Ok(())
}
