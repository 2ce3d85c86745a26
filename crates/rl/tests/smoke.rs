//! CI smoke training (issue 5, item 9): `experiments/smoke_ur3_e1_td3.toml` — UR3, E1, TD3 with
//! small networks ([64, 64]), the fast IK preset, 20 000 steps on 2 threads — must learn: on 100
//! fresh targets its deterministic policy reaches at least `MIN_SUCCESS` of them, with the
//! trained actor and with the target actor, where uniformly random actions on the same targets
//! reach at most `MAX_RANDOM_SUCCESS`.
//!
//! Measured on this project's 2-core machine (`armgym train experiments/smoke_ur3_e1_td3.toml
//! --set training.seed=S --out RUN`, then `armgym eval RUN --targets 100 --seed 2024 [--actor
//! target]`), training seeds 0–5, with the environment's default `velocity = "final"`: the
//! trained actor reached 0.84, 1.00, 0.99, 1.00, 1.00, 1.00 of the targets, the target actor
//! 0.97, 1.00, 0.99, 1.00, 1.00, 1.00, in 17–20 s each; random actions 0.00. (With the earlier
//! `mean` velocity observation the trained actor reached 1.00, 1.00, 1.00, 1.00, 0.97, 1.00: a
//! different trajectory per seed, the same spread.) The experiment once stopped at 8 000 steps, where learning
//! on E1 is still taking off: there the same six seeds reached 0.18, 0.34, 0.02, 0.70, 0.22,
//! 0.35 (and 0.63, 0.68, 0.05, 0.00, 0.00, 0.69 with the previous arithmetic of the actor's
//! step) — a test on the edge of the take-off, which any change of rounding could fail. The
//! threshold leaves room for another CPU's matmul kernels (different rounding, a different
//! trajectory), and the random baseline must stay near zero.

use std::path::PathBuf;

use armgym_rl::fill_uniform;
use armgym_rl::run;
use armgym_rl::ReachVecEnv;
use armgym_rl::{evaluate, EvalActions};
use armgym_rl::{rng_from_seed, GoalObs, GoalVecEnv, StepBuffers};

/// Seed of the evaluation targets (not the training seed).
const EVAL_SEED: u64 = 2024;
const TARGETS: usize = 100;
/// Trained policy's success on the 100 targets must reach this, with either actor (measured
/// 0.84–1.00, six seeds).
const MIN_SUCCESS: f64 = 0.6;
/// Random actions' success on the same targets must stay at or below this (measured 0.00).
const MAX_RANDOM_SUCCESS: f64 = 0.05;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Success of uniformly random actions on the `TARGETS` targets `EVAL_SEED` draws.
fn random_success(spec: std::sync::Arc<armgym_env::EnvSpec>) -> f64 {
    let mut env = ReachVecEnv::new(spec, TARGETS, 0);
    let s = env.spec();
    let mut obs = GoalObs::for_spec(&s);
    let mut out = StepBuffers::new(&s);
    env.reset(Some(EVAL_SEED), &mut obs);
    let mut rng = rng_from_seed(99);
    let mut actions = vec![0.0; TARGETS * s.act_dim];
    let mut done = [None; TARGETS];
    while done.iter().any(Option::is_none) {
        fill_uniform(&mut rng, &mut actions);
        env.step(&actions, &mut out);
        for (i, d) in done.iter_mut().enumerate() {
            if d.is_none() && out.done(i) {
                *d = Some(out.is_success[i]);
            }
        }
    }
    done.iter().filter(|d| **d == Some(true)).count() as f64 / TARGETS as f64
}

#[test]
fn smoke_experiment_learns_to_reach() {
    let file = root().join("experiments/smoke_ur3_e1_td3.toml");
    let doc: toml::Table =
        toml::from_str(&std::fs::read_to_string(&file).expect("readable")).expect("valid TOML");
    let mut resolved = run::resolve(doc, &file).expect("resolves");
    resolved.run.logging.tensorboard = false;
    run::set_threads(resolved.run.training.threads);
    let dir = std::env::temp_dir().join(format!("armgym-smoke-{}", std::process::id()));
    let start = std::time::Instant::now();
    let summary = run::train(&resolved, &dir, false, false).expect("trains");
    let train_s = start.elapsed().as_secs_f64();

    let spec = run::env_spec(&resolved).expect("spec");
    let success = |actor| {
        let (_, mut agent) = run::load_run(&dir, actor).expect("the run loads");
        let mut env = ReachVecEnv::new(spec.clone(), TARGETS, 0);
        let rows = evaluate(
            agent.as_mut(),
            &mut env,
            EVAL_SEED,
            EvalActions::Deterministic,
        )
        .expect("evaluates");
        rows.iter().filter(|r| r.success).count() as f64 / TARGETS as f64
    };
    let trained = success(armgym_rl::ActorWeights::Online);
    let target = success(armgym_rl::ActorWeights::Target);
    let random = random_success(spec);
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "smoke: {} steps, {} updates in {train_s:.1} s; success on {TARGETS} targets: trained \
         {trained:.2}, target actor {target:.2}, random actions {random:.2}; rolling training \
         success {:?}",
        summary.total_timesteps, summary.n_updates, summary.final_success_rate
    );
    assert!(
        random <= MAX_RANDOM_SUCCESS,
        "random actions succeed {random}"
    );
    assert!(
        trained >= MIN_SUCCESS,
        "trained policy succeeds {trained} (random {random})"
    );
    assert!(
        target >= MIN_SUCCESS,
        "target actor succeeds {target} (random {random})"
    );
}
