//! The batch: results independent of the thread count, equal to stepping copies one by one,
//! autoreset with the true final observation kept apart, buffer checks.

mod common;

use armgym_env::policy::random_actions;
use armgym_env::rayon::ThreadPoolBuilder;
use armgym_env::{Env, EnvConfig, EnvError, StepBatch, StepOut, VecEnv, ACTION_LEN, OBS_LEN};
use common::spec;
use rand::rngs::StdRng;
use rand::SeedableRng;

/// Everything a run produces, for bitwise comparison.
#[derive(Debug, PartialEq)]
struct Trace {
    batches: Vec<StepBatch>,
    joints: Vec<Vec<f64>>,
}

fn run_batch(cfg: EnvConfig, robot: &str, n: usize, steps: usize, threads: usize) -> Trace {
    let s = spec(robot, cfg);
    let pool = ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    pool.install(|| {
        let mut env = VecEnv::new(s.clone(), n, 42);
        let mut rng = StdRng::seed_from_u64(42);
        let mut actions = vec![0.0f32; n * ACTION_LEN];
        let mut batches = Vec::new();
        let mut batch = StepBatch::new(n);
        for _ in 0..steps {
            random_actions(&mut rng, &mut actions);
            env.step(&actions, &mut batch)
                .unwrap_or_else(|e| panic!("{e}"));
            batches.push(batch.clone());
        }
        Trace {
            batches,
            joints: (0..n).map(|i| env.joints(i).to_vec()).collect(),
        }
    })
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    for (robot, cfg) in [
        ("ur3", EnvConfig::default()),
        (
            "irb14000_right",
            EnvConfig {
                swept_samples: 4,
                ..EnvConfig::for_task("e2")
            },
        ),
    ] {
        let one = run_batch(cfg.clone(), robot, 37, 120, 1);
        let two = run_batch(cfg.clone(), robot, 37, 120, 2);
        let three = run_batch(cfg, robot, 37, 120, 3);
        assert!(one == two, "{robot}: 1 and 2 threads differ");
        assert!(one == three, "{robot}: 1 and 3 threads differ");
        let ended: usize = one
            .batches
            .iter()
            .map(|b| {
                b.terminated
                    .iter()
                    .zip(&b.truncated)
                    .filter(|(a, b)| **a || **b)
                    .count()
            })
            .sum();
        assert!(ended > 100, "{robot}: only {ended} episodes ended");
    }
}

#[test]
fn batched_stepping_equals_copies_stepped_one_by_one() {
    for (robot, task) in [("ur3", "e2"), ("epson_ls3", "e1")] {
        let s = spec(robot, EnvConfig::for_task(task));
        let n = 19;
        let mut vec = VecEnv::new(s.clone(), n, 7);
        let mut singles: Vec<Env> = (0..n).map(|i| Env::new(s.clone(), 7, i as u64)).collect();
        let mut batch = StepBatch::new(n);
        vec.observe(&mut batch.obs)
            .unwrap_or_else(|e| panic!("{e}"));
        for (i, e) in singles.iter().enumerate() {
            assert_eq!(
                batch.obs_row(i),
                &e.observation()[..],
                "initial observation {i}"
            );
        }
        let mut rng = StdRng::seed_from_u64(3);
        let mut actions = vec![0.0f32; n * ACTION_LEN];
        let mut resets = 0;
        for _ in 0..150 {
            random_actions(&mut rng, &mut actions);
            vec.step(&actions, &mut batch)
                .unwrap_or_else(|e| panic!("{e}"));
            for (i, e) in singles.iter_mut().enumerate() {
                let mut a = [0.0f32; ACTION_LEN];
                a.copy_from_slice(&actions[i * ACTION_LEN..(i + 1) * ACTION_LEN]);
                let st = e.step(a);
                assert_eq!(batch.next_obs_row(i), &st.obs[..], "env {i}");
                assert_eq!(batch.reward[i], st.reward);
                assert_eq!(batch.terminated[i], st.terminated);
                assert_eq!(batch.truncated[i], st.truncated);
                assert_eq!(batch.info[i], st.info);
                if st.terminated || st.truncated {
                    // Autoreset: `obs` is the next episode's first, `next_obs` the true end.
                    let first = e.reset();
                    assert_eq!(batch.obs_row(i), &first[..]);
                    assert_ne!(batch.obs_row(i)[9..12], batch.next_obs_row(i)[9..12]);
                    resets += 1;
                } else {
                    assert_eq!(batch.obs_row(i), batch.next_obs_row(i));
                }
                assert_eq!(vec.joints(i), e.joints());
                assert_eq!(vec.goal(i), e.goal());
            }
        }
        assert!(resets > 50, "{robot}: {resets} resets");
    }
}

#[test]
fn episodes_restart_after_an_autoreset() {
    let s = spec("ur3", EnvConfig::default());
    let n = 8;
    let mut vec = VecEnv::new(s, n, 1);
    let mut batch = StepBatch::new(n);
    // Straight up leaves the Search box at once from the home (z 0.28, top 0.32).
    let up: Vec<f32> = (0..n).flat_map(|_| [0.0, 0.0, 1.0]).collect();
    vec.step(&up, &mut batch).unwrap_or_else(|e| panic!("{e}"));
    assert!(batch.truncated.iter().all(|t| *t));
    assert!(batch.terminated.iter().all(|t| !*t));
    assert!(batch.info.iter().all(|i| i.episode_length == 1));
    let zero = vec![0.0f32; n * ACTION_LEN];
    vec.step(&zero, &mut batch)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(batch.truncated.iter().all(|t| !*t));
    assert!(
        batch.info.iter().all(|i| i.episode_length == 1),
        "new episodes"
    );
    // A full reset draws new targets.
    let before: Vec<[f64; 3]> = (0..n).map(|i| vec.goal(i)).collect();
    let mut obs = vec![0.0f32; n * OBS_LEN];
    vec.reset(&mut obs).unwrap_or_else(|e| panic!("{e}"));
    assert!((0..n).all(|i| vec.goal(i) != before[i]));
}

#[test]
fn wrong_buffer_sizes_are_errors_not_panics() {
    let s = spec("ur3", EnvConfig::default());
    let mut vec = VecEnv::new(s, 4, 0);
    let mut batch = StepBatch::new(4);
    let bad = vec![0.0f32; 11];
    assert!(matches!(
        vec.step(&bad, &mut batch),
        Err(EnvError::Buffer {
            name: "actions",
            got: 11,
            expected: 12
        })
    ));
    let actions = vec![0.0f32; 12];
    let mut small = StepBatch::new(3);
    assert!(vec.step(&actions, &mut small).is_err());
    let mut b = StepBatch::new(4);
    let out = StepOut {
        obs: &mut b.obs,
        next_obs: &mut b.next_obs,
        reward: &mut b.reward[..3],
        terminated: &mut b.terminated,
        truncated: &mut b.truncated,
        info: &mut b.info,
    };
    assert!(matches!(
        vec.step_into(&actions, out),
        Err(EnvError::Buffer { name: "reward", .. })
    ));
    assert!(vec.observe(&mut [0.0; 5]).is_err());
}
