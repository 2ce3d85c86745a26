//! The line protocol answers exactly what the environment does when stepped directly.

mod common;

use armgym_env::{stdio::serve, Env, EnvConfig};
use common::spec;

/// What the server answers to `input` on `env`, as text.
fn replies(mut env: Env, input: &str) -> String {
    let mut out = Vec::new();
    serve(&mut env, input.as_bytes(), &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

fn numbers(line: &str) -> Vec<f32> {
    line.split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect()
}

#[test]
fn replies_are_the_environment_stepped_directly() {
    let s = spec("ur3", EnvConfig::for_task("e2"));
    let actions = [
        [0.0f32, 0.0, -1.0],
        [0.5, 0.5, -1.0],
        [0.3, -0.2, 0.1],
        [1.0, 1.0, 1.0],
    ];
    let mut input = String::from("reset\n");
    for a in &actions {
        input.push_str(&format!("step {} {} {}\n", a[0], a[1], a[2]));
    }
    input.push_str("fly 1\n\nstep 1 2\nreset\nquit\nreset\n");
    let text = replies(Env::new(s.clone(), 4, 0), &input);
    let lines: Vec<&str> = text.lines().collect();
    // reset, four steps, three errors, reset; nothing after quit.
    assert_eq!(lines.len(), 9, "{text}");

    let mut env = Env::new(s, 4, 0);
    let first = env.reset();
    let r = numbers(lines[0]);
    assert_eq!(&r[..12], &first[..]);
    assert_eq!(r[12], 0.0);
    for (k, a) in actions.iter().enumerate() {
        let step = env.step(*a);
        let r = numbers(lines[1 + k]);
        assert_eq!(&r[..12], &step.obs[..], "step {k}");
        assert_eq!(r[12], step.reward, "step {k}");
        assert_eq!(r[13], f32::from(u8::from(step.terminated)), "step {k}");
        assert_eq!(r[14], f32::from(u8::from(step.truncated)), "step {k}");
        assert_eq!(r[15], f32::from(u8::from(step.info.is_success)), "step {k}");
    }
    assert_eq!(lines[5], "error: unknown request `fly`");
    assert_eq!(lines[6], "error: empty request");
    assert_eq!(lines[7], "error: step needs 3 numbers");
    let again = env.reset();
    assert_eq!(&numbers(lines[8])[..12], &again[..]);
}

/// `observe` answers the current state without a reset: on a fresh server of copy `i` that is
/// copy `i`'s first episode in a [`VecEnv`] of the same seed (the target `armgym eval` gives
/// row `i`), and after a step it is that step's observation.
#[test]
fn observe_is_the_current_state_and_a_fresh_copy_is_the_vec_envs_first_episode() {
    use armgym_env::{VecEnv, OBS_LEN};
    let s = spec("ur3", EnvConfig::for_task("e1"));
    let n = 3;
    let vec_env = VecEnv::new(s.clone(), n, 12345);
    let mut first = vec![0.0f32; n * OBS_LEN];
    vec_env.observe(&mut first).unwrap();
    for i in 0..n {
        let input = "observe\nstep 0.5 -0.5 0.25\nobserve\nreset\n";
        let text = replies(Env::new(s.clone(), 12345, i as u64), input);
        let lines: Vec<Vec<f32>> = text.lines().map(numbers).collect();
        assert_eq!(
            &lines[0][..OBS_LEN],
            &first[i * OBS_LEN..(i + 1) * OBS_LEN],
            "copy {i}"
        );
        assert_eq!(
            &lines[2][..OBS_LEN],
            &lines[1][..OBS_LEN],
            "copy {i}: after the step"
        );
        // A reset draws the stream's next target: another goal than the first.
        assert_ne!(&lines[3][9..12], &lines[0][9..12], "copy {i}");
    }
}

/// `reward` is hindsight relabelling's query: given back each step's own (achieved, desired)
/// pair it answers that step's reward (to f32 rounding: the step computes it from the f64
/// state), one reward per pair, several pairs per request; a goal moved onto the achieved
/// position leaves only E2's obstacle term.
#[test]
fn reward_relabels_with_the_steps_own_formula() {
    let s = spec("ur3", EnvConfig::for_task("e2"));
    let mut env = Env::new(s.clone(), 7, 0);
    env.reset();
    let steps: Vec<_> = [[0.2f32, -0.4, -1.0], [1.0, 0.3, -0.6], [-0.5, 0.5, 0.5]]
        .iter()
        .map(|a| env.step(*a))
        .collect();
    let mut input = String::from("reward");
    for st in &steps {
        for v in &st.obs[6..12] {
            input.push_str(&format!(" {v}"));
        }
    }
    // The first step's achieved position as its own goal.
    input.push_str("\nreward");
    for v in steps[0].obs[6..9].iter().chain(&steps[0].obs[6..9]) {
        input.push_str(&format!(" {v}"));
    }
    input.push_str("\nreward 1 2 3 4 5\nreward\n");
    let text = replies(Env::new(s.clone(), 7, 0), &input);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    let r = numbers(lines[0]);
    assert_eq!(r.len(), steps.len());
    for (k, (got, st)) in r.iter().zip(&steps).enumerate() {
        assert!(
            (got - st.reward).abs() <= 1e-5 * st.reward.abs().max(1.0),
            "step {k}: {got} vs {}",
            st.reward
        );
    }
    let at_goal = numbers(lines[1]);
    let p = steps[0].obs[6..9].to_vec();
    let obstacle_only = f64::from(steps[0].reward)
        + (s.decode_position(&p) - s.decode_position(&steps[0].obs[9..12])).norm();
    assert_eq!(at_goal.len(), 1);
    assert!(at_goal[0] < 0.0, "E2's obstacle term is a penalty");
    assert!(
        (f64::from(at_goal[0]) - obstacle_only).abs() < 1e-5,
        "{} vs {obstacle_only}",
        at_goal[0]
    );
    for line in &lines[2..] {
        assert!(
            line.starts_with("error: reward needs numbers in groups of six"),
            "{line}"
        );
    }
}
