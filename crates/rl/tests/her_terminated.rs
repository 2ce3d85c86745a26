//! `terminated` of relabelled transitions (issue 19): with `her.relabel_terminated`, a
//! relabelled transition is terminal exactly when the environment's own rule says reaching its
//! new goal ends the episode; without it, SB3 2.2.1's `HerReplayBuffer` behaviour (the stored
//! flag) is kept.
//!
//! Truths used: a hand-worked buffer in which goals are integers one apart (so a relabelled goal
//! is reached only when it is the transition's own next achieved goal), and the reach
//! environment's own `step` (its `terminated` flag must equal `compute_terminated` on the goals
//! it returned).

use std::path::Path;
use std::sync::Arc;

use armgym_rl::{
    rng_from_seed, Batch, GoalEnvSpec, GoalObs, GoalSelection, GoalVecEnv, HerConfig, HerSampler,
    ReachVecEnv, ReplayBuffer, StepBuffers,
};

/// One environment, episodes of 4 steps; achieved goal of step t is `[10·k + t]` (k the
/// episode), the original desired goal `[10·k + 4]`, reached (terminated) at the last step.
fn buffer(episodes: usize) -> ReplayBuffer {
    let spec = GoalEnvSpec {
        num_envs: 1,
        obs_dim: 1,
        goal_dim: 1,
        act_dim: 1,
    };
    let mut buffer = ReplayBuffer::new(spec, 1000).expect("valid");
    let mut obs = GoalObs::for_spec(&spec);
    let mut step = StepBuffers::new(&spec);
    for k in 0..episodes {
        for t in 0..4 {
            let base = (10 * k) as f32;
            obs.observation[0] = base + t as f32;
            obs.achieved_goal[0] = base + t as f32;
            obs.desired_goal[0] = base + 4.0;
            let done = t == 3;
            let next = if done {
                &mut step.final_obs
            } else {
                &mut step.obs
            };
            next.observation[0] = base + t as f32 + 1.0;
            next.achieved_goal[0] = base + t as f32 + 1.0;
            next.desired_goal[0] = base + 4.0;
            step.rewards[0] = -1.0;
            step.terminated[0] = done;
            step.truncated[0] = false;
            buffer.add(&obs, &[0.0], &step).expect("sizes match");
        }
    }
    buffer
}

/// Reached when strictly closer than 0.5: only a goal equal to the achieved one.
fn reached(achieved: &[f32], desired: &[f32], out: &mut [bool]) -> bool {
    for ((a, d), t) in achieved.iter().zip(desired).zip(out.iter_mut()) {
        *t = (a - d).abs() < 0.5;
    }
    true
}

fn minus_distance(achieved: &[f32], desired: &[f32], out: &mut [f32]) {
    for ((a, d), r) in achieved.iter().zip(desired).zip(out.iter_mut()) {
        *r = -(a - d).abs();
    }
}

fn sampled(strategy: GoalSelection, seed: u64) -> (ReplayBuffer, HerSampler, Batch) {
    let buffer = buffer(20);
    let mut sampler = HerSampler::new(HerConfig {
        n_sampled_goal: 4,
        goal_selection_strategy: strategy,
        relabel_terminated: true,
    });
    let mut batch = Batch::default();
    sampler
        .sample(
            &buffer,
            256,
            &mut rng_from_seed(seed),
            minus_distance,
            &mut batch,
        )
        .expect("episodes have finished");
    (buffer, sampler, batch)
}

#[test]
fn sampling_alone_keeps_the_stored_flag_as_sb3() {
    let (buffer, _, batch) = sampled(GoalSelection::Future, 1);
    for b in 0..batch.len {
        let stored = buffer.terminated(batch.indices[b]);
        assert_eq!(batch.terminated[b], f32::from(u8::from(stored)), "slot {b}");
    }
}

#[test]
fn a_relabelled_transition_is_terminal_exactly_when_it_reaches_its_new_goal() {
    for strategy in [
        GoalSelection::Future,
        GoalSelection::Episode,
        GoalSelection::Final,
    ] {
        for seed in 0..4 {
            let (buffer, mut sampler, mut batch) = sampled(strategy, seed);
            let stored: Vec<f32> = batch.terminated.clone();
            let n = sampler.relabel_terminated(&buffer, &mut batch, reached);
            let (mut own, mut other) = (0, 0);
            for (b, &was) in stored.iter().enumerate() {
                let row = batch.indices[b];
                match batch.goal_source[b] {
                    // As stored: terminal only at the episode's last step.
                    None => assert_eq!(batch.terminated[b], was),
                    Some(source) => {
                        // Hand-worked: goals are one apart, so the new goal is reached only
                        // when it is the transition's own next achieved goal; the reward says
                        // the same (0 there, −1 or less elsewhere).
                        let expected = source == row;
                        assert_eq!(batch.terminated[b] == 1.0, expected, "slot {b}");
                        assert_eq!(batch.rewards[b] == 0.0, expected, "slot {b}");
                        if expected {
                            own += 1;
                        } else {
                            other += 1;
                        }
                    }
                }
            }
            assert_eq!(n, own);
            if strategy == GoalSelection::Final {
                continue;
            }
            // Both cases occur: the check is not vacuous.
            assert!(
                own > 0 && other > 0,
                "{strategy:?} seed {seed}: {own} / {other}"
            );
        }
    }
}

#[test]
fn an_environment_without_goal_termination_keeps_the_stored_flags() {
    let (buffer, mut sampler, mut batch) = sampled(GoalSelection::Future, 3);
    let before = batch.clone();
    let n = sampler.relabel_terminated(&buffer, &mut batch, |_, _, _| false);
    assert_eq!(n, 0);
    assert_eq!(batch, before);
}

fn ur3_e1(terminate_on_success: bool) -> ReachVecEnv {
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
    let mut config = armgym_env::EnvConfig::for_task("e1");
    config.terminate_on_success = terminate_on_success;
    let spec = armgym_env::EnvSpec::load(&robot, config).expect("UR3 loads");
    ReachVecEnv::new(Arc::new(spec), 4, 7)
}

/// The reach environment's `compute_terminated` is its step's rule: on every step, on the goals
/// the step returned (the final observation where an episode ended), it gives the step's own
/// `terminated` flag. A straight-line controller makes successes common.
#[test]
fn reach_compute_terminated_is_the_step_rule() {
    let mut env = ur3_e1(true);
    let s = env.spec();
    let mut obs = GoalObs::for_spec(&s);
    env.reset(Some(7), &mut obs);
    let mut out = StepBuffers::new(&s);
    let mut actions = vec![0.0f32; 4 * 3];
    let (mut terminal, mut steps) = (0, 0);
    let mut rng = rng_from_seed(11);
    for _ in 0..300 {
        for i in 0..4 {
            for j in 0..3 {
                let d = obs.desired_row(i)[j] - obs.achieved_row(i)[j];
                let noise: f32 = rand::Rng::random_range(&mut rng, -0.05..0.05);
                actions[3 * i + j] = (d / 0.04 + noise).clamp(-1.0, 1.0);
            }
        }
        env.step(&actions, &mut out);
        for i in 0..4 {
            let next = out.next_obs_of(i);
            let mut t = [false];
            assert!(env.compute_terminated(next.achieved_row(i), next.desired_row(i), &mut t));
            assert_eq!(t[0], out.terminated[i], "copy {i}");
            terminal += usize::from(t[0]);
            steps += 1;
        }
        obs.clone_from(&out.obs);
    }
    assert!(terminal > 20 && terminal < steps, "{terminal} of {steps}");

    // Success does not end the episode: no goal-dependent termination to recompute.
    let env = ur3_e1(false);
    let mut t = [false];
    assert!(!env.compute_terminated(&[0.3, 0.0, 0.1], &[0.3, 0.0, 0.1], &mut t));

    // A collision terminates too (`collision = "terminate"`), which the goals cannot tell: the
    // stored flags are kept.
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
    let config = armgym_env::EnvConfig {
        collision: Some(armgym_env::EndRule::Terminate),
        ..armgym_env::EnvConfig::for_task("e1")
    };
    let spec = armgym_env::EnvSpec::load(&robot, config).expect("UR3 loads");
    let env = ReachVecEnv::new(Arc::new(spec), 1, 7);
    assert!(!env.compute_terminated(&[0.3, 0.0, 0.1], &[0.3, 0.0, 0.1], &mut t));
    // So does a refused IK step or leaving the box with `failure = "terminate"`.
    let config = armgym_env::EnvConfig {
        failure: Some(armgym_env::EndRule::Terminate),
        ..armgym_env::EnvConfig::for_task("e1")
    };
    let spec = armgym_env::EnvSpec::load(&robot, config).expect("UR3 loads");
    let env = ReachVecEnv::new(Arc::new(spec), 1, 7);
    assert!(!env.compute_terminated(&[0.3, 0.0, 0.1], &[0.3, 0.0, 0.1], &mut t));
}
