//! Snapshots: a batch restored from a snapshot steps exactly as the saved one goes on to, and
//! the environment streams are the ones the committed runs were trained with.

mod common;

use armgym_env::policy::random_actions;
use armgym_env::{env_rng, EnvConfig, EnvError, StepBatch, VecEnv, ACTION_LEN, OBS_LEN};
use common::spec;
use rand::rngs::StdRng;
use rand::{Rng, RngCore, SeedableRng};

/// `steps` random steps of `env` (actions from `seed`), every batch and the final joints.
fn go_on(env: &mut VecEnv, seed: u64, steps: usize) -> (Vec<StepBatch>, Vec<Vec<f64>>) {
    let n = env.len();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut actions = vec![0.0f32; n * ACTION_LEN];
    let mut batch = StepBatch::new(n);
    let mut out = Vec::new();
    for _ in 0..steps {
        random_actions(&mut rng, &mut actions);
        env.step(&actions, &mut batch)
            .unwrap_or_else(|e| panic!("{e}"));
        out.push(batch.clone());
    }
    (out, (0..n).map(|i| env.joints(i).to_vec()).collect())
}

#[test]
fn a_restored_batch_continues_exactly() {
    for (robot, cfg) in [
        ("ur3", EnvConfig::default()),
        ("ur3", EnvConfig::for_task("e2")),
        ("irb120_linear", EnvConfig::default()),
    ] {
        let s = spec(robot, cfg);
        let n = 7;
        let mut env = VecEnv::new(s.clone(), n, 3);
        // Mid-episode for most copies, some already past an autoreset.
        go_on(&mut env, 1, 13);
        let snap = env.snapshot();
        assert_eq!(snap.len(), n);
        assert!(
            snap.iter().any(|x| x.steps > 0),
            "{robot}: episodes running"
        );
        let expected = go_on(&mut env.clone(), 2, 60);
        let mut obs_saved = vec![0.0f32; n * OBS_LEN];
        env.observe(&mut obs_saved).unwrap();

        // Another seed, other targets: restoring overwrites all of it.
        let mut other = VecEnv::new(s.clone(), n, 99);
        other.restore(&snap).unwrap();
        let mut obs = vec![0.0f32; n * OBS_LEN];
        other.observe(&mut obs).unwrap();
        assert_eq!(obs, obs_saved, "{robot}: observations");
        assert_eq!(other.snapshot(), snap, "{robot}: snapshot round trip");
        let got = go_on(&mut other, 2, 60);
        assert!(got == expected, "{robot}: the restored batch diverged");
        // 60 steps on 7 copies go through resets: the restored streams drew the same targets.
        assert!(got
            .0
            .iter()
            .any(|b| b.terminated.iter().chain(&b.truncated).any(|&d| d)));
    }
}

#[test]
fn restore_checks_and_changes_nothing_on_error() {
    let s = spec("ur3", EnvConfig::default());
    let mut env = VecEnv::new(s.clone(), 3, 5);
    let snap = env.snapshot();
    let before = env.snapshot();
    let err = env.restore(&snap[..2]).unwrap_err();
    assert!(
        matches!(
            err,
            EnvError::Buffer {
                name: "snapshots",
                got: 2,
                expected: 3
            }
        ),
        "{err}"
    );
    let mut bad = snap.clone();
    bad[2].q.pop();
    assert!(matches!(
        env.restore(&bad).unwrap_err(),
        EnvError::Buffer { .. }
    ));
    let mut nan = snap.clone();
    nan[1].goal[0] = f64::NAN;
    let err = env.restore(&nan).unwrap_err();
    assert!(err.to_string().contains("finite"), "{err}");
    // A failure in the last snapshot leaves the first ones unrestored too.
    let mut other = VecEnv::new(s, 3, 6);
    let mut mixed = other.snapshot();
    mixed[0] = snap[0].clone();
    mixed[2].q.pop();
    let kept = other.snapshot();
    assert!(other.restore(&mixed).is_err());
    assert_eq!(other.snapshot(), kept);
    assert_eq!(env.snapshot(), before);
}

#[test]
fn environment_streams_are_rand_09_std_rng() {
    // The committed runs were trained when each copy's stream was rand 0.9's `StdRng` keyed
    // the same way; `EnvRng` (ChaCha12 by name) must give the same numbers, or those runs
    // would no longer reproduce from their seeds.
    for (seed, index) in [(0u64, 0u64), (0, 7), (12345, 3), (u64::MAX, 255)] {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..16].copy_from_slice(&index.to_le_bytes());
        key[16..24].copy_from_slice(b"armgymE1");
        let mut std = StdRng::from_seed(key);
        let mut ours = env_rng(seed, index);
        for _ in 0..100 {
            assert_eq!(ours.next_u64(), std.next_u64());
            assert_eq!(
                ours.random_range(-0.3f64..=0.7),
                std.random_range(-0.3f64..=0.7)
            );
        }
    }
}
