//! `evaluate_with`: any policy scored on the prediction test's targets. The straight-line
//! controller against the step-count bounds that follow from the task's geometry, and an
//! error of the policy ending the evaluation.

use std::path::{Path, PathBuf};

use armgym_rl::run;
use armgym_rl::ReachVecEnv;
use armgym_rl::RlError;
use armgym_rl::{evaluate_with, EpisodeRow};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn spec(name: &str) -> std::sync::Arc<armgym_env::EnvSpec> {
    let file = root().join("experiments").join(name);
    let doc: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    run::env_spec(&run::resolve(doc, &file).unwrap()).unwrap()
}

/// The straight-line controller on `n` targets: the rows and, per copy, the largest
/// per-axis distance from start to target (m) seen in the first observation.
fn straight_line(name: &str, n: usize, seed: u64) -> (Vec<EpisodeRow>, Vec<f64>, f64, f64) {
    let spec = spec(name);
    let (step, radius) = (spec.config().step_size, spec.config().success_distance);
    let mut env = ReachVecEnv::new(spec.clone(), n, seed);
    let mut first: Option<Vec<f64>> = None;
    let rows = evaluate_with(&mut env, seed, &mut |flat, actions| {
        if first.is_none() {
            let f = flat.len() / n;
            first = Some(
                flat.chunks_exact(f)
                    .map(|row| {
                        // Flat row: observation (p, v), achieved goal p, desired goal.
                        let p = spec.decode_position(&row[6..9]);
                        let g = spec.decode_position(&row[9..12]);
                        (g - p).amax()
                    })
                    .collect(),
            );
        }
        armgym_env::policy::proportional_batch(&spec, flat, actions)
            .map_err(|e| RlError::Config(e.to_string()))
    })
    .unwrap();
    (rows, first.unwrap(), step, radius)
}

/// A step moves each axis by at most `step`, and success needs every axis within `radius`:
/// no policy succeeds in fewer than ⌈(‖Δ‖∞ − radius)/step⌉ steps. The straight line moves
/// `step` along every axis still farther than that and lands on the target otherwise, so it
/// is there after ⌈‖Δ‖∞/step⌉ steps at most (IK permitting).
fn check_bounds(rows: &[EpisodeRow], start: &[f64], step: f64, radius: f64) {
    for (i, (r, d)) in rows.iter().zip(start).enumerate() {
        if !r.success {
            continue;
        }
        let lower = ((d - radius) / step - 1e-9).ceil().max(1.0) as u32;
        let upper = (d / step - 1e-9).ceil().max(1.0) as u32;
        assert!(
            (lower..=upper).contains(&r.length),
            "copy {i}: ‖Δ‖∞ = {d}: {} steps, bounds {lower}..={upper}",
            r.length
        );
        assert!(r.distance < radius, "copy {i}: {}", r.distance);
    }
}

#[test]
fn straight_line_reaches_every_e1_target_within_the_step_bounds() {
    let (rows, start, step, radius) = straight_line("ur3_e1_td3.toml", 200, 7);
    assert!(rows.iter().all(|r| r.success), "E1: every target reached");
    check_bounds(&rows, &start, step, radius);
    // The same seed gives the same targets and episodes.
    let (again, _, _, _) = straight_line("ur3_e1_td3.toml", 200, 7);
    assert_eq!(rows, again);
}

#[test]
fn straight_line_in_e2_keeps_the_step_bounds() {
    let (rows, start, step, radius) = straight_line("ur3_e2_ddpg.toml", 200, 8);
    let ok = rows.iter().filter(|r| r.success).count();
    // Measured: 1000 of 1000 (`armgym rollout experiments/ur3_e2_ddpg.toml --policy
    // p-controller --episodes 1000 --seed 1`); the obstacle lies above the straight paths.
    assert!(ok >= 195, "{ok} of 200");
    check_bounds(&rows, &start, step, radius);
}

#[test]
fn an_error_of_the_policy_ends_the_evaluation() {
    let spec = spec("ur3_e1_td3.toml");
    let mut env = ReachVecEnv::new(spec, 4, 0);
    let mut calls = 0;
    let r = evaluate_with(&mut env, 0, &mut |_, _| {
        calls += 1;
        if calls == 2 {
            Err(RlError::Config("policy failed".into()))
        } else {
            Ok(())
        }
    });
    assert!(
        matches!(r, Err(RlError::Config(ref m)) if m == "policy failed"),
        "{r:?}"
    );
    assert_eq!(calls, 2);
}
