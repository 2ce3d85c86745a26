//! One environment's step: the reward formulas, every end reason from a constructed case,
//! the observation (FK of the new joints, final or mean velocity), the held orientation,
//! normalisation.

mod common;

use armgym_collision::Obstacle;
use armgym_env::policy::{proportional, random_actions};
use armgym_env::{
    EndReason, EndRule, Env, EnvConfig, EnvSpec, JointProfile, RewardKind, VelocityObservation,
    OBS_LEN,
};
use armgym_kinematics::fk;
use common::{custom, spec};
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::sync::Arc;

/// A UR3 configuration (found by a seeded search) from which a 4 cm step along +y, with the
/// orientation held, ends in self-collision.
const UR3_NEAR_SELF_COLLISION: [f64; 6] = [
    -2.101057647887275,
    0.20566031693975173,
    1.768228286331393,
    -1.035956908540863,
    -2.873537248801325,
    -1.1461618607601276,
];

/// A UR3 configuration from which a 4 cm step along −x ends collision-free, but the straight
/// joint-space motion there passes through a self-collision.
const UR3_SWEEPS_THROUGH_COLLISION: [f64; 6] = [
    -2.0235993597372683,
    3.055860203634735,
    2.0731299544870385,
    -0.5674592861686611,
    -2.752208903381581,
    0.7630147712783626,
];

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a)
}

#[test]
fn rewards_equal_the_formulas() {
    // Constructed states: the home, with the target and obstacle at known offsets.
    let s1 = spec("ur3", EnvConfig::default());
    let mut env = Env::new(s1.clone(), 0, 0);
    let home = s1.task().home;
    let p = s1.home_position();
    let goal = p + Vector3::new(0.03, 0.04, 0.0);
    env.set_state(&home, goal.into(), 0)
        .unwrap_or_else(|e| panic!("{e}"));
    let step = env.step([0.0; 3]);
    assert!((step.reward as f64 + 0.05).abs() < 1e-7, "E1 = -d = -0.05");
    assert!((step.info.distance - 0.05).abs() < 1e-12);
    assert!(!step.terminated && !step.truncated);

    let s2 = spec("ur3", EnvConfig::for_task("e2"));
    let mut env = Env::new(s2.clone(), 0, 0);
    let p = s2.home_position();
    let po = v3([0.325, -0.10, 0.20]);
    let goal = p + Vector3::new(0.0, 0.0, -0.1);
    env.set_state(&s2.task().home, goal.into(), 0)
        .unwrap_or_else(|e| panic!("{e}"));
    let step = env.step([0.0; 3]);
    let want = -(0.1 + 0.01 / (1.0 + (p - po).norm()));
    assert!(
        (step.reward as f64 - want).abs() < 1e-7,
        "{} vs {want}",
        step.reward
    );
    assert_eq!(s2.reward(&p, &goal), want);

    // Random rollouts: every step's reward is the formula at the reached position, and the
    // batch compute_reward of the observation's goals gives the same value.
    for (s, kind) in [(s1, RewardKind::E1), (s2, RewardKind::E2)] {
        assert_eq!(s.reward_kind(), kind);
        let mut env = Env::new(s.clone(), 5, 0);
        let mut rng = StdRng::seed_from_u64(5);
        let mut a = [0.0f32; 3];
        let (mut ach, mut des, mut rew) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..300 {
            random_actions(&mut rng, &mut a);
            let st = env.step(a);
            let p = v3(env.position());
            let g = v3(env.goal());
            let d = (p - g).norm();
            let want = match kind {
                RewardKind::E1 => -d,
                RewardKind::E2 => -(d + 0.01 / (1.0 + (p - po).norm())),
            };
            assert!((f64::from(st.reward) - want).abs() < 1e-6);
            assert_eq!(st.info.is_success, d < 0.01);
            ach.extend_from_slice(&st.obs[6..9]);
            des.extend_from_slice(&st.obs[9..12]);
            rew.push(st.reward);
            if st.terminated || st.truncated {
                env.reset();
            }
        }
        let mut out = vec![0.0f32; rew.len()];
        s.compute_reward(&ach, &des, &mut out)
            .unwrap_or_else(|e| panic!("{e}"));
        for (a, b) in out.iter().zip(&rew) {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
        // Relabelled goals: the achieved goal as desired gives −0 (E1) or the bare penalty.
        s.compute_reward(&ach, &ach, &mut out)
            .unwrap_or_else(|e| panic!("{e}"));
        for (r, x) in out.iter().zip(ach.chunks_exact(3)) {
            let pen = match kind {
                RewardKind::E1 => 0.0,
                RewardKind::E2 => 0.01 / (1.0 + (s.decode_position(x) - po).norm()),
            };
            assert!((f64::from(*r) + pen).abs() < 1e-7);
        }
        assert!(s.compute_reward(&ach[..3], &des, &mut out).is_err());
    }
}

#[test]
fn leaving_the_search_box_truncates_without_moving() {
    let s = spec("ur3", EnvConfig::default());
    let mut env = Env::new(s.clone(), 0, 0);
    let q0 = env.joints().to_vec();
    let p0 = env.position();
    // The home is at z = 0.28, the box top at 0.32: a full step up leaves it.
    let st = env.step([0.0, 0.0, 1.0]);
    assert!(st.truncated && !st.terminated);
    assert_eq!(st.info.truncation, Some(EndReason::OutsideSearch));
    assert_eq!(st.info.ik_iterations, 0);
    assert_eq!(env.joints(), &q0[..]);
    assert_eq!(env.position(), p0);
    assert_eq!(&st.obs[3..6], &[0.0; 3], "no motion, no velocity");
    // Half a step stays inside (actions are clipped: 7 is 1).
    let mut env = Env::new(s.clone(), 0, 0);
    let st = env.step([0.0, 0.0, 0.5]);
    assert_eq!(st.info.truncation, None);
    assert!((env.position()[2] - (p0[2] + 0.02)).abs() < 1e-12);
    let st = env.step([0.0, 0.0, 7.0]);
    assert_eq!(st.info.truncation, Some(EndReason::OutsideSearch));
}

#[test]
fn success_terminates_and_can_be_switched_off() {
    for terminate in [true, false] {
        let cfg = EnvConfig {
            terminate_on_success: terminate,
            ..EnvConfig::default()
        };
        let s = spec("ur3", cfg);
        let mut env = Env::new(s.clone(), 0, 0);
        let p = s.home_position();
        let obs = env.reset_with_target((p + Vector3::new(0.02, -0.03, -0.035)).into());
        let st = env.step(proportional(&s, &obs));
        assert!(st.info.is_success, "{:?}", st.info);
        // The command is the target up to the f32 rounding of the observation and action.
        assert!(st.info.distance < 1e-6, "{}", st.info.distance);
        assert_eq!(st.terminated, terminate);
        assert!(!st.truncated);
        assert_eq!(
            st.info.end_reason(st.terminated),
            terminate.then_some(EndReason::Success)
        );
    }
}

#[test]
fn the_time_limit_truncates_at_max_steps() {
    let s = spec("ur3", EnvConfig::default());
    let mut env = Env::new(s.clone(), 0, 0);
    env.reset_with_target([0.3, 0.0, 0.1]);
    for k in 1..=100 {
        let st = env.step([0.0; 3]);
        assert_eq!(st.info.episode_length, k);
        assert!(!st.terminated);
        if k < 100 {
            assert!(!st.truncated, "step {k}");
        } else {
            assert_eq!(st.info.truncation, Some(EndReason::TimeLimit));
        }
    }
    // Configurable, and a constructed step count works too.
    let s = spec(
        "ur3",
        EnvConfig {
            max_steps: 7,
            ..EnvConfig::default()
        },
    );
    let mut env = Env::new(s.clone(), 0, 0);
    env.set_state(&s.task().home, [0.3, 0.0, 0.1], 6)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        env.step([0.0; 3]).info.truncation,
        Some(EndReason::TimeLimit)
    );
}

#[test]
fn self_collision_truncates_after_moving() {
    let s = custom(
        "ur3",
        &UR3_NEAR_SELF_COLLISION,
        1.0,
        None,
        EnvConfig::default(),
    );
    let mut env = Env::new(s, 0, 0);
    let st = env.step([0.0, 1.0, 0.0]);
    assert_eq!(st.info.truncation, Some(EndReason::SelfCollision));
    assert!(st.truncated && !st.terminated);
    // The joints moved to the IK result although it was rejected (as the thesis does).
    assert_ne!(env.joints(), &UR3_NEAR_SELF_COLLISION[..]);
    assert!(st.info.ik_iterations > 0);
}

#[test]
fn swept_checks_catch_collisions_along_the_motion() {
    let q = UR3_SWEEPS_THROUGH_COLLISION;
    // The thesis checks the end only: this step is accepted.
    let s = custom("ur3", &q, 1.0, None, EnvConfig::default());
    let st = Env::new(s, 0, 0).step([-1.0, 0.0, 0.0]);
    assert_eq!(st.info.truncation, None);
    for profile in [JointProfile::Quintic, JointProfile::Trapezoidal] {
        let cfg = EnvConfig {
            swept_samples: 8,
            profile,
            ..EnvConfig::default()
        };
        let s = custom("ur3", &q, 1.0, None, cfg);
        let f = s.sweep_fractions();
        assert_eq!(f.len(), 8);
        assert!(f
            .windows(2)
            .all(|w| 0.0 < w[0] && w[0] < w[1] && w[1] < 1.0));
        // Both profiles are symmetric rest-to-rest motions: the middle sample is halfway.
        assert!((f[3] + f[4] - 1.0).abs() < 1e-12, "{f:?}");
        let mut env = Env::new(s, 0, 0);
        let st = env.step([-1.0, 0.0, 0.0]);
        assert_eq!(
            st.info.truncation,
            Some(EndReason::SelfCollision),
            "{profile:?}"
        );
        assert!(st.info.swept);
    }
}

#[test]
fn the_obstacle_truncates() {
    // E2 as shipped: drive straight down through the obstacle to a target below it.
    let s = spec("ur3", EnvConfig::for_task("e2"));
    let drive = |goal: [f64; 3]| {
        let mut env = Env::new(s.clone(), 0, 0);
        let mut obs = env.reset_with_target(goal);
        for _ in 0..10 {
            let st = env.step(proportional(&s, &obs));
            obs = st.obs;
            if st.truncated || st.terminated {
                return st;
            }
        }
        panic!("no end");
    };
    let st = drive([0.325, -0.10, 0.10]);
    assert_eq!(st.info.truncation, Some(EndReason::Obstacle));
    assert!(!st.terminated);
    // A target at the obstacle's centre is reached in the step that hits the obstacle: both
    // flags are set, as in the thesis's code (success counts: it ends as a success).
    let st = drive([0.325, -0.10, 0.20]);
    assert!(st.terminated && st.truncated && st.info.is_success);
    assert_eq!(st.info.truncation, Some(EndReason::Obstacle));
    assert_eq!(st.info.end_reason(st.terminated), Some(EndReason::Success));
    // A constructed obstacle one step ahead of the home, on an E1 geometry.
    let e1 = spec("ur3", EnvConfig::default());
    let p = e1.home_position();
    let o = Obstacle::Sphere {
        center: p + Vector3::new(-0.04, 0.0, 0.0),
        radius: 0.005,
    };
    let s = custom("ur3", &e1.task().home, 1.0, Some(o), EnvConfig::default());
    assert_eq!(s.reward_kind(), RewardKind::E2);
    let st = Env::new(s, 0, 0).step([-1.0, 0.0, 0.0]);
    assert_eq!(st.info.truncation, Some(EndReason::Obstacle));
}

/// A task's `collision` and `collision_penalty` are what the environment's keys default to,
/// key by key, and an experiment's own values win; the thesis's tasks have none (truncate, 0).
/// Stepping under a task's rule is stepping under the same rule given as keys.
#[test]
fn a_task_s_collision_rule_applies_unless_the_experiment_sets_its_own() {
    use EndRule::{Terminate, Truncate};
    let thesis = spec("ur3", EnvConfig::for_task("e2"));
    assert_eq!(
        (thesis.collision(), thesis.collision_penalty()),
        (Truncate, 0.0)
    );
    let mut task = thesis.task().clone();
    task.collision = Some(Terminate);
    task.collision_penalty = Some(0.75);
    let with = |t: &armgym_env::Task, cfg: EnvConfig| {
        let s = EnvSpec::new(
            thesis.robot().clone(),
            thesis.model().clone(),
            t.clone(),
            cfg,
        );
        s.map(Arc::new)
    };
    let rule = |s: &EnvSpec| (s.collision(), s.collision_penalty());
    let e2 = || EnvConfig::for_task("e2");
    let by_task = with(&task, e2()).unwrap();
    assert_eq!(rule(&by_task), (Terminate, 0.75));
    let cases = [
        (Some(Truncate), None, (Truncate, 0.75)),
        (None, Some(0.0), (Terminate, 0.0)),
        (Some(Truncate), Some(0.0), (Truncate, 0.0)),
    ];
    for (collision, collision_penalty, want) in cases {
        let cfg = EnvConfig {
            collision,
            collision_penalty,
            ..e2()
        };
        assert_eq!(
            rule(&with(&task, cfg).unwrap()),
            want,
            "{collision:?} {collision_penalty:?}"
        );
    }
    // The same episode into the sphere as with the keys given.
    let by_keys = spec(
        "ur3",
        EnvConfig {
            collision: Some(Terminate),
            collision_penalty: Some(0.75),
            ..e2()
        },
    );
    let goal = [0.325, -0.10, 0.10];
    let episode = |s: &Arc<EnvSpec>| {
        let mut env = Env::new(s.clone(), 0, 0);
        let mut obs = env.reset_with_target(goal);
        let mut steps = Vec::new();
        while steps.len() < 10 {
            let st = env.step(proportional(s, &obs));
            obs = st.obs;
            let end = st.truncated || st.terminated;
            steps.push((
                st.obs,
                st.reward,
                st.terminated,
                st.truncated,
                st.info.truncation,
            ));
            if end {
                break;
            }
        }
        steps
    };
    let ours = episode(&by_task);
    assert_eq!(ours, episode(&by_keys));
    let last = ours.last().unwrap();
    assert_eq!(
        (last.2, last.3, last.4),
        (true, false, Some(EndReason::Obstacle))
    );
    // A task built in code with a bad penalty is refused, naming the task's key.
    task.collision_penalty = Some(f64::NAN);
    let e = with(&task, e2()).unwrap_err().to_string();
    assert!(
        e.contains("tasks.e2.collision_penalty") && e.contains(">= 0"),
        "{e}"
    );
}

/// `collision = "terminate"` makes the same colliding steps terminal failures: the same
/// motion and observation, `terminated` and not `truncated`, the reason still named, and the
/// reward lower by exactly `collision_penalty`; the steps that do not collide are untouched.
#[test]
fn a_collision_can_terminate_with_a_penalty() {
    let penalised = |task: &str| EnvConfig {
        collision: Some(EndRule::Terminate),
        collision_penalty: Some(0.75),
        ..EnvConfig::for_task(task)
    };
    // The obstacle: E2 as shipped, driven straight down through its sphere.
    let goal = [0.325, -0.10, 0.10];
    let run = |cfg: EnvConfig| {
        let s = spec("ur3", cfg);
        let mut env = Env::new(s.clone(), 0, 0);
        let mut obs = env.reset_with_target(goal);
        let mut steps = Vec::new();
        for _ in 0..10 {
            let st = env.step(proportional(&s, &obs));
            obs = st.obs;
            let end = st.truncated || st.terminated;
            steps.push(st);
            if end {
                return steps;
            }
        }
        panic!("no end");
    };
    let (thesis, ours) = (run(EnvConfig::for_task("e2")), run(penalised("e2")));
    assert_eq!(thesis.len(), ours.len());
    assert!(ours.len() > 1, "the first steps are free of the obstacle");
    for (a, b) in thesis.iter().zip(&ours).take(ours.len() - 1) {
        assert_eq!(
            (a.obs, a.reward, a.terminated, a.truncated),
            (b.obs, b.reward, b.terminated, b.truncated)
        );
    }
    let (a, b) = (thesis.last().unwrap(), ours.last().unwrap());
    assert!(a.truncated && !a.terminated);
    assert!(b.terminated && !b.truncated && !b.info.is_success);
    assert_eq!(a.obs, b.obs);
    assert_eq!(b.reward, a.reward - 0.75);
    assert_eq!(b.info.truncation, Some(EndReason::Obstacle));
    assert_eq!(b.info.end_reason(b.terminated), Some(EndReason::Obstacle));

    // The robot itself.
    let step = |cfg: EnvConfig| {
        let s = custom("ur3", &UR3_NEAR_SELF_COLLISION, 1.0, None, cfg);
        Env::new(s, 0, 0).step([0.0, 1.0, 0.0])
    };
    let (a, b) = (step(EnvConfig::default()), step(penalised("e1")));
    assert!(a.truncated && !a.terminated);
    assert!(b.terminated && !b.truncated);
    assert_eq!(a.obs, b.obs);
    assert_eq!(b.reward, a.reward - 0.75);
    assert_eq!(
        b.info.end_reason(b.terminated),
        Some(EndReason::SelfCollision)
    );

    // Leaving the Search box is no collision: truncated, unpenalised.
    let s = spec("ur3", penalised("e1"));
    let mut env = Env::new(s, 0, 0);
    let st = (0..20)
        .map(|_| env.step([0.0, 0.0, 1.0]))
        .find(|st| st.truncated || st.terminated)
        .expect("the box is left within 20 steps");
    assert_eq!(st.info.truncation, Some(EndReason::OutsideSearch));
    assert!(st.truncated && !st.terminated);
    assert_eq!(st.reward, -(st.info.distance as f32));
}

/// `failure = "terminate"` does to a refused IK step and to leaving the Search box what
/// `collision = "terminate"` does to a collision: the same observation, `terminated` and not
/// `truncated`, the reason still named, the reward lower by exactly `failure_penalty`; a
/// collision keeps its own rule.
#[test]
fn a_refused_step_or_leaving_the_box_can_terminate_with_a_penalty() {
    let failing = |task: &str| EnvConfig {
        failure: Some(EndRule::Terminate),
        failure_penalty: Some(0.5),
        ..EnvConfig::for_task(task)
    };
    // A constructed task's targets sit at its home; a far one keeps success out of the way.
    let scara = |home: [f64; 4], cfg: EnvConfig| {
        let mut env = Env::new(custom("epson_ls3", &home, 1.0, None, cfg), 0, 0);
        env.reset_with_target([0.0, 0.3, 0.0]);
        env
    };
    type Case = (EndReason, Box<dyn Fn(EnvConfig) -> armgym_env::Step>);
    let cases: Vec<Case> = vec![
        (
            EndReason::OutsideSearch,
            Box::new(|cfg| {
                let mut env = Env::new(spec("ur3", cfg), 0, 0);
                (0..20)
                    .map(|_| env.step([0.0, 0.0, 1.0]))
                    .find(|st| st.truncated || st.terminated)
                    .expect("the box is left within 20 steps")
            }),
        ),
        (
            EndReason::NotConverged,
            Box::new(move |cfg| scara([0.5, 0.0, 0.05, 0.3], cfg).step([1.0, 0.0, 0.0])),
        ),
        (
            EndReason::JointLimit,
            Box::new(move |cfg| scara([0.5, 1.0, 0.0, 0.3], cfg).step([0.0, 0.0, 1.0])),
        ),
        (
            EndReason::Singular,
            Box::new(move |cfg| scara([0.5, 0.0, 0.05, 0.3], cfg).step([0.0, 0.0, -1.0])),
        ),
        (
            EndReason::Numerical,
            Box::new(|cfg| Env::new(spec("ur3", cfg), 0, 0).step([f32::NAN, 0.0, 0.0])),
        ),
    ];
    for (reason, step) in &cases {
        let (a, b) = (step(EnvConfig::default()), step(failing("e1")));
        assert_eq!(a.info.truncation, Some(*reason));
        assert!(a.truncated && !a.terminated, "{reason:?}");
        assert!(
            b.terminated && !b.truncated && !b.info.is_success,
            "{reason:?}"
        );
        assert_eq!(b.info.truncation, Some(*reason));
        assert_eq!(b.info.end_reason(b.terminated), Some(*reason));
        assert_eq!(a.obs, b.obs, "{reason:?}");
        assert_eq!(b.reward, a.reward - 0.5, "{reason:?}");
    }
    // The obstacle keeps the collision rule (truncation, no penalty here).
    let goal = [0.325, -0.10, 0.10];
    let s = spec("ur3", failing("e2"));
    let mut env = Env::new(s.clone(), 0, 0);
    let mut obs = env.reset_with_target(goal);
    let last = (0..10)
        .map(|_| {
            let st = env.step(proportional(&s, &obs));
            obs = st.obs;
            st
        })
        .find(|st| st.truncated || st.terminated)
        .expect("the sphere is hit within 10 steps");
    assert_eq!(last.info.truncation, Some(EndReason::Obstacle));
    assert!(last.truncated && !last.terminated);
    // Defaults and resolution of the failure keys, as for the collision keys.
    assert_eq!(
        (s.failure(), s.failure_penalty()),
        (EndRule::Terminate, 0.5)
    );
    let thesis = spec("ur3", EnvConfig::for_task("e2"));
    assert_eq!(
        (thesis.failure(), thesis.failure_penalty()),
        (EndRule::Truncate, 0.0)
    );
    let mut task = thesis.task().clone();
    task.failure = Some(EndRule::Terminate);
    task.failure_penalty = Some(2.0);
    let by_task = EnvSpec::new(
        thesis.robot().clone(),
        thesis.model().clone(),
        task,
        EnvConfig {
            failure_penalty: Some(0.25),
            ..EnvConfig::for_task("e2")
        },
    )
    .unwrap();
    assert_eq!(
        (by_task.failure(), by_task.failure_penalty()),
        (EndRule::Terminate, 0.25)
    );
}

#[test]
fn a_singular_solution_truncates() {
    // Epson SCARA with the arm straight (q2 = 0): a pure z step moves only the quill, so the
    // solution stays exactly singular (σ_min ≈ 1e-17).
    let home = [0.5, 0.0, 0.05, 0.3];
    let s = custom("epson_ls3", &home, 1.0, None, EnvConfig::default());
    let mut env = Env::new(s, 0, 0);
    let st = env.step([0.0, 0.0, -1.0]);
    assert_eq!(st.info.truncation, Some(EndReason::Singular));
    assert!(
        (env.joints()[2] - 0.09).abs() < 1e-12,
        "the quill moved 4 cm"
    );
}

#[test]
fn solver_failures_truncate_with_their_reason() {
    // Straight arm pushed outwards: out of reach.
    let s = custom(
        "epson_ls3",
        &[0.5, 0.0, 0.05, 0.3],
        1.0,
        None,
        EnvConfig::default(),
    );
    let st = Env::new(s, 0, 0).step([1.0, 0.0, 0.0]);
    assert_eq!(st.info.truncation, Some(EndReason::NotConverged));
    assert_eq!(st.info.ik_iterations, 100);
    // Quill at its upper limit (q3 = 0) pushed up: the limit blocks the solver.
    let s = custom(
        "epson_ls3",
        &[0.5, 1.0, 0.0, 0.3],
        1.0,
        None,
        EnvConfig::default(),
    );
    let st = Env::new(s, 0, 0).step([0.0, 0.0, 1.0]);
    assert_eq!(st.info.truncation, Some(EndReason::JointLimit));
    // A NaN action: nothing to solve, no motion.
    let s = spec("ur3", EnvConfig::default());
    let mut env = Env::new(s, 0, 0);
    let q0 = env.joints().to_vec();
    let st = env.step([f32::NAN, 0.0, 0.0]);
    assert_eq!(st.info.truncation, Some(EndReason::Numerical));
    assert_eq!(env.joints(), &q0[..]);
}

/// The robot's default environment with the `mean` velocity observation.
fn mean_velocity(robot: &str) -> Arc<EnvSpec> {
    spec(
        robot,
        EnvConfig {
            velocity: VelocityObservation::Mean,
            ..EnvConfig::default()
        },
    )
}

#[test]
fn observations_come_from_fk_of_the_new_joints() {
    let s = mean_velocity("irb120");
    let mut env = Env::new(s.clone(), 3, 0);
    let rot = *s.home_rotation();
    let mut rng = StdRng::seed_from_u64(9);
    let mut a = [0.0f32; 3];
    for _ in 0..200 {
        let p0 = v3(env.position());
        random_actions(&mut rng, &mut a);
        let st = env.step(a);
        let pose = fk(s.robot(), env.joints()).unwrap_or_else(|e| panic!("{e}"));
        let p = pose.translation.vector;
        assert_eq!(v3(env.position()), p);
        for i in 0..3 {
            assert_eq!(st.obs[i], p[i] as f32);
            assert_eq!(st.obs[6 + i], p[i] as f32, "achieved goal = position");
            assert_eq!(st.obs[9 + i], env.goal()[i] as f32);
            let v = (p[i] - p0[i]) / 0.1;
            assert!((f64::from(st.obs[3 + i]) - v).abs() < 1e-5, "mean velocity");
        }
        if st.info.truncation.is_none() {
            // Accepted steps reach the command and hold the home orientation.
            let cmd = p0 + v3(a.map(|x| f64::from(x.clamp(-1.0, 1.0)))) * 0.04;
            assert!((p - cmd).norm() < 1e-12, "{}", (p - cmd).norm());
            assert!((pose.rotation.matrix() - rot.matrix()).amax() < 1e-12);
        }
        if st.terminated || st.truncated {
            env.reset();
        }
    }
}

#[test]
fn final_velocity_is_zero_and_changes_nothing_else() {
    // The rest-to-rest motion ends at rest: `velocity = "final"` (the default) observes zero
    // velocity, and the episode (joints, rewards, infos, every other observation entry) is the
    // mean mode's.
    let mean = mean_velocity("ur3");
    let fin = spec("ur3", EnvConfig::default());
    let mut a_env = Env::new(mean, 5, 2);
    let mut b_env = Env::new(fin, 5, 2);
    let mut rng = StdRng::seed_from_u64(11);
    let mut a = [0.0f32; 3];
    let mut moving = 0;
    for _ in 0..300 {
        random_actions(&mut rng, &mut a);
        let x = a_env.step(a);
        let y = b_env.step(a);
        assert_eq!(x.reward, y.reward);
        assert_eq!(x.info, y.info);
        assert_eq!(a_env.joints(), b_env.joints());
        assert_eq!(x.obs[..3], y.obs[..3]);
        assert_eq!(x.obs[6..], y.obs[6..]);
        assert_eq!(y.obs[3..6], [0.0; 3]);
        if x.obs[3..6].iter().any(|v| v.abs() > 0.01) {
            moving += 1;
        }
        if x.terminated || x.truncated {
            a_env.reset();
            b_env.reset();
        }
    }
    assert!(
        moving > 100,
        "the mean mode saw motion in only {moving} steps"
    );
}

#[test]
fn normalised_observations_decode_to_the_same_episode() {
    let raw = spec("ur3", EnvConfig::for_task("e2"));
    let norm = spec(
        "ur3",
        EnvConfig {
            normalize_observations: true,
            ..EnvConfig::for_task("e2")
        },
    );
    let mut a_env = Env::new(raw.clone(), 4, 1);
    let mut b_env = Env::new(Arc::clone(&norm), 4, 1);
    let mut rng = StdRng::seed_from_u64(4);
    let mut a = [0.0f32; 3];
    for _ in 0..300 {
        random_actions(&mut rng, &mut a);
        let x = a_env.step(a);
        let y = b_env.step(a);
        assert_eq!(x.reward, y.reward);
        assert_eq!(x.info, y.info);
        // Inside the Search box every position and goal lies in [−1, 1].
        assert!(
            y.obs[6..12].iter().all(|v| v.abs() <= 1.0 + 1e-6),
            "{:?}",
            y.obs
        );
        assert!(y.obs[3..6].iter().all(|v| v.abs() <= 1.0 + 1e-3));
        let p = norm.decode_position(&y.obs[6..9]);
        assert!((p - v3(a_env.position())).norm() < 1e-6);
        let mut r = [0.0f32];
        norm.compute_reward(&y.obs[6..9], &y.obs[9..12], &mut r)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!((r[0] - y.reward).abs() < 1e-6);
        let (pa, pb) = (proportional(&raw, &x.obs), proportional(&norm, &y.obs));
        assert!(pa.iter().zip(&pb).all(|(u, v)| (u - v).abs() < 1e-5));
        if x.terminated || x.truncated {
            a_env.reset();
            b_env.reset();
        }
    }
    assert_eq!(OBS_LEN, 12);
}

#[test]
fn a_task_without_obstacle_rejects_the_e2_reward_in_code_too() {
    let s = spec("ur3", EnvConfig::default());
    let r = EnvSpec::new(
        s.robot().clone(),
        s.model().clone(),
        s.task().clone(),
        EnvConfig {
            reward: Some(RewardKind::E2),
            ..EnvConfig::default()
        },
    );
    assert!(r.is_err());
}

/// A step that lands within the success distance while the arm touches the sphere: under the
/// thesis's truncation it is a success (its code's `is_success`, the distance alone); under
/// `collision = "terminate"` a failure, terminal and penalised, whatever the distance.
#[test]
fn a_terminal_collision_at_the_target_is_no_success() {
    let thesis = spec("ur3", EnvConfig::for_task("e2"));
    let ours = spec(
        "ur3",
        EnvConfig {
            collision: Some(EndRule::Terminate),
            collision_penalty: Some(0.75),
            ..EnvConfig::for_task("e2")
        },
    );
    let run = |s: &Arc<EnvSpec>, goal: [f64; 3]| {
        let mut env = Env::new(s.clone(), 0, 0);
        let mut obs = env.reset_with_target(goal);
        loop {
            let st = env.step(proportional(s, &obs));
            obs = st.obs;
            if st.truncated || st.terminated {
                return st;
            }
        }
    };
    // Targets on a grid around the sphere: the first whose straight episode ends by touching
    // the sphere on the step that arrives.
    let c = thesis.task().obstacle_center().expect("E2 has a sphere");
    let grid: Vec<f64> = (-6..=6).map(|i| f64::from(i) * 0.005).collect();
    let mut goals = Vec::new();
    for x in &grid {
        for y in &grid {
            for z in &grid {
                goals.push([c.x + x, c.y + y, c.z + z]);
            }
        }
    }
    let goal = goals
        .into_iter()
        .find(|&g| {
            let st = run(&thesis, g);
            st.info.is_success && st.info.truncation == Some(EndReason::Obstacle)
        })
        .expect("a target reached on a colliding step");
    let (a, b) = (run(&thesis, goal), run(&ours, goal));
    assert!(a.terminated && a.truncated && a.info.is_success);
    assert_eq!(a.info.end_reason(a.terminated), Some(EndReason::Success));
    assert!(b.terminated && !b.truncated && !b.info.is_success);
    assert_eq!(b.info.end_reason(b.terminated), Some(EndReason::Obstacle));
    assert_eq!((a.obs, a.info.distance), (b.obs, b.info.distance));
    assert!(b.info.distance < 0.01);
    assert_eq!(b.reward, a.reward - 0.75);
}
