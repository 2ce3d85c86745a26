//! Derives E1 and E2 for robot files and prints the figures, then runs the same checks on
//! the files' own (hand-made) tasks:
//! `cargo run --release --example derive_task -- robots/ur3.toml`.

use armgym_env::derive::{check_task, derive_tasks, DeriveOptions};
use armgym_env::load_robot_with_tasks;
use std::path::PathBuf;

fn main() {
    let files: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    for file in files {
        let loaded = load_robot_with_tasks(&file);
        if let Ok((robot, model, tasks)) = &loaded {
            for t in tasks {
                match check_task(robot, model, t, &DeriveOptions::default()) {
                    Ok(c) => println!(
                        "{} hand-made {}: straight {:.3}, hit {:?}, detour {:?} ({} targets)",
                        file.display(),
                        t.name,
                        c.straight_success,
                        c.obstacle_hit_share,
                        c.detour_success,
                        c.samples
                    ),
                    Err(e) => println!("{} hand-made {}: {e}", file.display(), t.name),
                }
            }
        }
        let start = std::time::Instant::now();
        let result = loaded
            .map_err(|e| e.to_string())
            .and_then(|(robot, model, _)| {
                derive_tasks(&robot, &model, &file, &DeriveOptions::default())
                    .map_err(|e| e.to_string())
            });
        let secs = start.elapsed().as_secs_f64();
        match result {
            Err(e) => println!("{}: FAILED ({secs:.2} s): {e}", file.display()),
            Ok(d) => {
                println!(
                    "{} ({secs:.2} s): reach {:.3} m, home {:?} tool {}, grid share {:.3}",
                    file.display(),
                    d.reach,
                    d.home.position,
                    d.home.tool_direction,
                    d.grid_reachable_share
                );
                for t in d.tasks() {
                    let s = &t.summary;
                    println!(
                        "  {}: target {:?} ({:.5} m3), straight {:.3}, hit {:?}, detour {:?}, \
                         obstacle {:?}",
                        s.name,
                        s.target,
                        s.target_volume,
                        s.straight_success,
                        s.obstacle_hit_share,
                        s.detour_success,
                        s.obstacle
                    );
                }
            }
        }
    }
}
