//! The derived sections as text: robot-file TOML (`[homes]`, `[collision]`, `[tasks.NAME]`)
//! and an experiment's inline `[task]` table (what `armgym train` records in a run's
//! `config.toml` when it derived the task).
//!
//! Boxes are written as centre and size with Rust's shortest round-trip formatting, and the
//! derived boxes are already the [`Aabb::from_center_size`] of those numbers
//! ([`canonical_box`]), so reading the text back gives exactly the derived task.

use super::{Derivation, DerivedTask, DERIVED_HOME};
use crate::Task;
use armgym_collision::{Aabb, Obstacle};
use nalgebra::Vector3;
use std::fmt::Write;

/// Resolution the derived boxes, sphere and radius are rounded to [m].
pub const RESOLUTION: f64 = 1e-4;

/// Grid steps per metre (`1 / RESOLUTION`, exact): dividing an integer count of steps by it
/// gives the double nearest the decimal, which prints as that decimal (0.105, not
/// 0.10499999999999998).
const STEPS_PER_METRE: f64 = 10_000.0;

/// `b` with its faces rounded to [`RESOLUTION`] (inwards when `inward`, else outwards), as
/// the box of its centre and size: what reading it back from TOML gives.
pub fn canonical_box(b: &Aabb, inward: bool) -> Aabb {
    let snap = |v: f64, up: bool| {
        let x = v * STEPS_PER_METRE;
        // A face already on the grid (a canonical box's, off by rounding) stays where it is,
        // so canonicalising twice changes nothing.
        if (x - x.round()).abs() < 1e-6 {
            x.round()
        } else if up {
            x.ceil()
        } else {
            x.floor()
        }
    };
    let mut center = Vector3::zeros();
    let mut size = Vector3::zeros();
    for i in 0..3 {
        // Whole numbers of steps, so the sum and difference below are exact.
        let lo = snap(b.min[i], inward);
        let hi = snap(b.max[i], !inward).max(lo);
        center[i] = (lo + hi) / (2.0 * STEPS_PER_METRE);
        size[i] = (hi - lo) / STEPS_PER_METRE;
    }
    Aabb::from_center_size(center, size)
}

/// `v` rounded to [`RESOLUTION`].
pub fn round(v: f64) -> f64 {
    (v * STEPS_PER_METRE).round() / STEPS_PER_METRE
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

fn boxed(b: &Aabb) -> String {
    // A canonical box's centre lies on the half-step grid and its size on the step grid:
    // print those decimals, not (min + max) / 2's rounding noise.
    let on_grid = |v: &Vector3<f64>, steps: f64| v.map(|x| (x * steps).round() / steps);
    format!(
        "{{ center = {}, size = {} }}",
        vec3(&on_grid(&b.center(), 2.0 * STEPS_PER_METRE)),
        vec3(&on_grid(&(b.max - b.min), STEPS_PER_METRE))
    )
}

fn obstacle(o: &Obstacle) -> String {
    match o {
        Obstacle::Sphere { center, radius } => {
            format!("{{ center = {}, radius = {radius:?} }}", vec3(center))
        }
        Obstacle::Box(b) => boxed(b),
    }
}

fn list(q: &[f64]) -> String {
    let items: Vec<String> = q.iter().map(|v| format!("{v:?}")).collect();
    format!("[{}]", items.join(", "))
}

fn pairs(p: &[[u16; 2]]) -> String {
    let items: Vec<String> = p.iter().map(|[i, j]| format!("[{i}, {j}]")).collect();
    format!("[{}]", items.join(", "))
}

/// A one-line provenance of a derived task: the command (`command`, e.g. `armgym task derive
/// --seed 0 --samples 1000`) and its figures.
pub fn task_source(command: &str, t: &DerivedTask) -> String {
    let s = &t.summary;
    let mut out = format!(
        "derived by `{command}`: straight-line controller reaches {:.1} % of {} random targets",
        100.0 * s.straight_success,
        s.samples
    );
    if let (Some(h), Some(d)) = (s.obstacle_hit_share, s.detour_success) {
        let _ = write!(
            out,
            "; the obstacle blocks {:.1} % of the straight paths, a detour through one or \
             two via-points reaches {:.1} %",
            100.0 * h,
            100.0 * d
        );
    }
    if s.shrinks > 0 {
        let times = if s.shrinks == 1 { "once" } else { "times" };
        let n = if s.shrinks == 1 {
            String::new()
        } else {
            format!("{} ", s.shrinks)
        };
        let _ = write!(out, " (the Target box shrunk {n}{times} to pass)");
    }
    out
}

/// The robot-file sections of a derivation: `[homes] derived`, `[collision]` when the pair
/// list was derived, and each `[tasks.NAME]`, with `source` keys saying how.
pub fn robot_toml(d: &Derivation, command: &str) -> String {
    let mut out = String::new();
    let h = &d.home;
    let _ = writeln!(
        out,
        "[homes]\n# derived: tool along {} ({:.2} deg off), manipulability {:.4}, sigma_min {:.4}, \
         limit margin {:.2} of the range\n{DERIVED_HOME} = {}\n",
        h.tool_direction,
        h.tool_angle_deg,
        h.manipulability,
        h.min_singular_value,
        h.limit_margin,
        list(&h.q)
    );
    if let Some(p) = &d.pairs {
        let _ = writeln!(
            out,
            "[collision]\noffset = {}\npairs = {}\nsource = \"pairs: derived by `{command}` ({} \
             random configurations; pairs overlapping in some but not all of them)\"\n",
            d.model.offset,
            pairs(&p.pairs),
            p.samples
        );
    }
    for t in d.tasks() {
        let task = &t.task;
        let _ = writeln!(out, "[tasks.{}]", task.name);
        let _ = writeln!(out, "home = \"{DERIVED_HOME}\"");
        let _ = writeln!(out, "search = {}", boxed(&task.search));
        let _ = writeln!(out, "target = {}", boxed(&task.target));
        if let Some(o) = &task.obstacle {
            let _ = writeln!(out, "obstacle = {}", obstacle(o));
        }
        out.push_str(&collision_rule(task));
        let _ = writeln!(
            out,
            "source = {}\n",
            toml::Value::String(task_source(command, t))
        );
    }
    out
}

/// A task's end-rule lines, `collision`, `collision_penalty`, `failure` and
/// `failure_penalty`, those it has (empty when none).
fn collision_rule(task: &Task) -> String {
    let mut out = String::new();
    for (key, rule, penalty) in [
        ("collision", task.collision, task.collision_penalty),
        ("failure", task.failure, task.failure_penalty),
    ] {
        if let Some(c) = rule {
            let _ = writeln!(out, "{key} = \"{}\"", c.name());
        }
        if let Some(p) = penalty {
            let _ = writeln!(out, "{key}_penalty = {}", toml::Value::Float(p));
        }
    }
    out
}

/// The inline `[task]` table of an experiment for task `name` of a derivation (`None` when it
/// was not derived): the home's joint values, the boxes, the obstacle and its collision rule,
/// the derived pair list (when the robot file has none) and the provenance.
pub fn inline_task(d: &Derivation, name: &str, command: &str) -> Option<toml::Table> {
    let t = d.tasks().find(|t| t.task.name == name)?;
    let text = {
        let task = &t.task;
        let mut s = format!(
            "name = \"{name}\"\nhome = {}\nsearch = {}\ntarget = {}\n",
            list(&task.home),
            boxed(&task.search),
            boxed(&task.target)
        );
        if let Some(o) = &task.obstacle {
            let _ = writeln!(s, "obstacle = {}", obstacle(o));
        }
        s.push_str(&collision_rule(task));
        if let Some(p) = &d.pairs {
            let _ = writeln!(s, "pairs = {}", pairs(&p.pairs));
        }
        let _ = writeln!(
            s,
            "source = {}",
            toml::Value::String(task_source(command, t))
        );
        s
    };
    toml::from_str(&text).ok()
}
