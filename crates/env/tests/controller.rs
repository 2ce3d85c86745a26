//! Proof the tasks are solvable as configured: the scripted proportional controller
//! a = clip((p_d − p) / step) reaches at least 99 % of random E1 targets on every robot.
//! Run with `--nocapture` to see the measured rates.

mod common;

use armgym_env::policy::proportional;
use armgym_env::{EndReason, Env, EnvConfig};
use common::{spec, ROBOTS};

const TARGETS: usize = 200;

/// (success rate, mean steps of the successful episodes, end reasons).
fn run(robot: &str, task: &str) -> (f64, f64, Vec<(EndReason, usize)>) {
    let s = spec(robot, EnvConfig::for_task(task));
    let mut env = Env::new(s.clone(), 2024, 0);
    let (mut ok, mut steps) = (0usize, 0u64);
    let mut reasons = std::collections::BTreeMap::new();
    for _ in 0..TARGETS {
        let mut obs = env.reset();
        loop {
            let st = env.step(proportional(&s, &obs));
            obs = st.obs;
            if let Some(r) = st.info.end_reason(st.terminated) {
                *reasons.entry(r).or_insert(0) += 1;
                if r == EndReason::Success {
                    ok += 1;
                    steps += u64::from(st.info.episode_length);
                }
                break;
            }
        }
    }
    (
        ok as f64 / TARGETS as f64,
        steps as f64 / ok.max(1) as f64,
        reasons.into_iter().collect(),
    )
}

#[test]
fn the_proportional_controller_reaches_e1_targets_on_every_robot() {
    for robot in ROBOTS {
        let (rate, steps, reasons) = run(robot, "e1");
        eprintln!(
            "E1 {robot}: {:.1} % of {TARGETS} targets in {steps:.2} steps ({reasons:?})",
            100.0 * rate
        );
        assert!(rate >= 0.99, "{robot}: {rate}");
        if robot == "ur3" {
            // The numpy reimplementation: 100 % in 4.8 steps on average.
            assert!((4.0..6.0).contains(&steps), "{steps}");
        }
    }
}

#[test]
fn the_proportional_controller_on_e2() {
    // Straight at the target, ignoring the obstacle: E2's targets lie away from it, so this
    // still succeeds (reported, with a looser bound).
    for robot in ROBOTS {
        let (rate, steps, reasons) = run(robot, "e2");
        eprintln!(
            "E2 {robot}: {:.1} % of {TARGETS} targets in {steps:.2} steps ({reasons:?})",
            100.0 * rate
        );
        assert!(rate >= 0.9, "{robot}: {rate}");
    }
}
