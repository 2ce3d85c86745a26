//! The episodes every derivation check runs: the environment's own stepping ([`Env`], informed
//! IK per step, the home's orientation held) driven by the proportional controller from the
//! home straight to a target, or through via-points first.

use crate::policy::proportional;
use crate::{EndReason, Env, EnvSpec};
use armgym_kinematics::{jacobian, singularity};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::sync::Arc;

/// A via-point counts as passed when the end-effector is this close to it [m] (the controller
/// commands it exactly once within a step, and the solver converges far below this).
const VIA_TOLERANCE: f64 = 1e-4;

/// How one episode ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathOutcome {
    /// The end-effector came within the success distance of the target.
    pub reached: bool,
    /// Why it ended otherwise (`None` when reached).
    pub failure: Option<EndReason>,
    /// Smallest singular value of the Jacobian over the configurations the episode visited
    /// (the home excluded).
    pub min_singular_value: f64,
    /// Steps taken.
    pub steps: u32,
}

/// One episode from the home towards `goal`, passing `via` in order first.
pub fn run_path(spec: &Arc<EnvSpec>, via: &[Vector3<f64>], goal: &Vector3<f64>) -> PathOutcome {
    let mut env = Env::new(spec.clone(), 0, 0);
    env.reset_with_target([goal.x, goal.y, goal.z]);
    let robot = spec.robot();
    let step_size = spec.config().step_size;
    let mut next = 0usize;
    let mut min_sv = f64::INFINITY;
    loop {
        let p = Vector3::from(env.position());
        while next < via.len() && (p - via[next]).norm() < VIA_TOLERANCE {
            next += 1;
        }
        let a = if next < via.len() {
            let d = (via[next] - p) / step_size;
            [
                d.x.clamp(-1.0, 1.0) as f32,
                d.y.clamp(-1.0, 1.0) as f32,
                d.z.clamp(-1.0, 1.0) as f32,
            ]
        } else {
            proportional(spec, &env.observation())
        };
        let s = env.step(a);
        if let Ok(j) = jacobian(robot, env.joints()) {
            let sv = singularity(robot, &j).min_singular_value;
            if sv.is_finite() {
                min_sv = min_sv.min(sv);
            } else {
                min_sv = 0.0;
            }
        }
        // Passing close to the target on the way to a via-point is a success too. (Success,
        // not `terminated`: with `collision = "terminate"` a collision terminates as well.)
        // A step that ends within the success distance but collides, or is refused, does not
        // reach the target: under the thesis's truncation `is_success` is the distance alone.
        let failed = s.info.truncation.is_some_and(|r| r != EndReason::TimeLimit);
        if s.info.is_success && !failed {
            return PathOutcome {
                reached: true,
                failure: None,
                min_singular_value: min_sv,
                steps: s.info.episode_length,
            };
        }
        if s.truncated || s.terminated {
            return PathOutcome {
                reached: false,
                failure: s.info.truncation,
                min_singular_value: min_sv,
                steps: s.info.episode_length,
            };
        }
    }
}

/// Straight episodes to every goal, in parallel, results in input order.
pub fn straight_batch(spec: &Arc<EnvSpec>, goals: &[Vector3<f64>]) -> Vec<PathOutcome> {
    goals.par_iter().map(|g| run_path(spec, &[], g)).collect()
}

/// The most frequent failure of a batch, as `name (count of total)`.
pub fn dominant_failure(outcomes: &[PathOutcome]) -> String {
    let mut counts = [0usize; EndReason::ALL.len()];
    for o in outcomes {
        if let Some(f) = o.failure {
            counts[f as usize] += 1;
        }
    }
    match counts.iter().enumerate().max_by_key(|(_, c)| **c) {
        Some((i, &c)) if c > 0 => format!(
            "most probes ended by {} ({c} of {})",
            EndReason::ALL[i].name(),
            outcomes.len()
        ),
        _ => "every probe was reached".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EndRule, EnvConfig};
    use std::path::Path;

    /// A straight path into UR3's E2 sphere fails by the obstacle whether the collision
    /// truncates (the thesis) or terminates the episode: a terminal collision is no success.
    #[test]
    fn a_terminal_collision_is_no_success() {
        let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        let goal = Vector3::new(0.325, -0.10, 0.10);
        for collision in [EndRule::Truncate, EndRule::Terminate] {
            let config = EnvConfig {
                collision: Some(collision),
                ..EnvConfig::for_task("e2")
            };
            let spec = Arc::new(EnvSpec::load(&robot, config).expect("UR3 loads"));
            let out = run_path(&spec, &[], &goal);
            assert!(!out.reached, "{collision:?}");
            assert_eq!(out.failure, Some(EndReason::Obstacle), "{collision:?}");
        }
    }

    /// A target reached only on a step that touches the sphere is not reached, under the
    /// thesis's truncation (whose `is_success` is the distance alone) as under termination.
    #[test]
    fn arriving_in_contact_is_not_reaching() {
        let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        let spec = |collision| {
            let config = EnvConfig {
                collision: Some(collision),
                ..EnvConfig::for_task("e2")
            };
            Arc::new(EnvSpec::load(&robot, config).expect("UR3 loads"))
        };
        let thesis = spec(EndRule::Truncate);
        let c = thesis.task().obstacle_center().expect("E2 has a sphere");
        // The first target around the sphere whose straight episode arrives in contact.
        let grid: Vec<f64> = (-6..=6).map(|i| f64::from(i) * 0.005).collect();
        let arrives_in_contact = |g: &Vector3<f64>| {
            let mut env = Env::new(thesis.clone(), 0, 0);
            env.reset_with_target([g.x, g.y, g.z]);
            loop {
                let s = env.step(proportional(&thesis, &env.observation()));
                if s.truncated || s.terminated {
                    return s.info.is_success && s.info.truncation == Some(EndReason::Obstacle);
                }
            }
        };
        let mut goals = Vec::new();
        for &x in &grid {
            for &y in &grid {
                for &z in &grid {
                    goals.push(c + Vector3::new(x, y, z));
                }
            }
        }
        let goal = goals
            .into_iter()
            .find(arrives_in_contact)
            .expect("a target reached on a colliding step");
        for s in [thesis, spec(EndRule::Terminate)] {
            let out = run_path(&s, &[], &goal);
            assert!(!out.reached);
            assert_eq!(out.failure, Some(EndReason::Obstacle));
        }
    }
}
