//! Lifecycle hooks see what the loop does — every step, every collection round, every
//! evaluation and checkpoint, with the counts and time steps the schedule implies and the
//! files the run writes — and change nothing: a run with hooks logs what one without logs.

use std::path::{Path, PathBuf};

use armgym_rl::run::{self, Resolved};
use armgym_rl::schema::apply_override;
use armgym_rl::{EvalEvent, RolloutEvent, StepEvent, TrainHooks};

fn load(sets: &[&str]) -> Resolved {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/ur3_e1_td3.toml");
    let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    for s in sets {
        apply_override(&mut doc, s).unwrap();
    }
    run::resolve(doc, &file).unwrap()
}

/// Everything the hooks were told.
#[derive(Default)]
struct Recorder {
    steps: Vec<u64>,
    done_flags: u64,
    rollouts: Vec<RolloutEvent>,
    evals: Vec<(u64, usize, f64)>,
    checkpoints: Vec<(PathBuf, u64)>,
}

impl TrainHooks for Recorder {
    fn on_step(&mut self, e: &StepEvent<'_>) {
        self.steps.push(e.num_timesteps);
        assert_eq!(e.actions.len(), 2 * armgym_env::ACTION_LEN);
        assert_eq!(e.obs.num_envs(), 2);
        self.done_flags += (0..2).filter(|&i| e.out.done(i)).count() as u64;
    }

    fn on_rollout_end(&mut self, e: &RolloutEvent) {
        self.rollouts.push(*e);
    }

    fn on_eval(&mut self, e: &EvalEvent<'_>) {
        self.evals
            .push((e.num_timesteps, e.rows.len(), e.scores.means().0));
    }

    fn on_checkpoint(&mut self, path: &Path, num_timesteps: u64) {
        assert!(
            path.join("trainer_state.json").is_file(),
            "{path:?} complete"
        );
        self.checkpoints.push((path.to_path_buf(), num_timesteps));
    }
}

/// `progress.csv` without its wall-time columns (`time/fps`, `time/time_elapsed`).
fn progress_without_times(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let strip = |line: &str| {
        let mut fields: Vec<&str> = line.split(',').collect();
        fields.drain(2..4);
        fields.join(",")
    };
    text.lines().map(strip).collect()
}

#[test]
fn hooks_see_every_step_round_evaluation_and_checkpoint() {
    // 400 time steps on 2 copies = 200 vectorised steps; rounds of 4 steps (8 time steps);
    // learning starts after 100; evaluations every 100; checkpoints every 150.
    let resolved = load(&[
        "training.total_timesteps=400",
        "training.n_envs=2",
        "training.seed=5",
        "training.eval_every=100",
        "training.eval_episodes=3",
        "training.checkpoint_every=150",
        "training.log_interval=2",
        "agent.train_freq=4",
        "agent.gradient_steps=1",
        "agent.learning_starts=100",
        "agent.batch_size=32",
        "agent.net_arch={ hidden = [32, 32], activation = \"relu\" }",
        "environment.ik.preset=\"fast\"",
        "logging.tensorboard=false",
    ]);
    let base = std::env::temp_dir().join(format!("armgym-hooks-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (hooked, plain) = (base.join("hooked"), base.join("plain"));
    let mut rec = Recorder::default();
    let summary = run::train_with_hooks(&resolved, &hooked, false, false, &mut rec).unwrap();

    // Every vectorised step, in order.
    assert_eq!(rec.steps, (1..=200).map(|k| 2 * k).collect::<Vec<u64>>());
    // Rounds of 4 steps; the first 12 (up to time step 96) are warm-up without updates.
    assert_eq!(rec.rollouts.len(), 50);
    for (k, r) in rec.rollouts.iter().enumerate() {
        assert_eq!(r.num_timesteps, 8 * (k as u64 + 1));
        assert_eq!(r.steps, 4);
        assert_eq!(r.trains, r.num_timesteps > 100, "{r:?}");
    }
    // One update per round after the warm-up.
    assert_eq!(summary.n_updates, 38);
    // The episodes the rounds report are the episode ends the steps showed.
    let episodes: u64 = rec.rollouts.iter().map(|r| r.episodes).sum();
    assert_eq!(episodes, rec.done_flags);
    assert!(episodes > 0);

    // Evaluations at 100, 200, 300, 400, three episodes each: the rows of eval.csv.
    let eval = std::fs::read_to_string(hooked.join("eval.csv")).unwrap();
    let logged: Vec<(u64, f64)> = eval
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().unwrap(), f[1].parse().unwrap())
        })
        .collect();
    let seen: Vec<(u64, f64)> = rec.evals.iter().map(|&(t, _, sr)| (t, sr)).collect();
    assert_eq!(seen, logged);
    assert_eq!(
        logged.iter().map(|e| e.0).collect::<Vec<_>>(),
        [100, 200, 300, 400]
    );
    assert!(rec.evals.iter().all(|&(_, n, _)| n == 3));

    // Checkpoints after the rounds ending at 152 and 304, and the final one at 400.
    let steps: Vec<u64> = rec.checkpoints.iter().map(|c| c.1).collect();
    assert_eq!(steps, [152, 304, 400]);
    assert_eq!(
        rec.checkpoints.last().unwrap().0,
        armgym_rl::latest_checkpoint(&hooked).unwrap()
    );
    for (path, step) in &rec.checkpoints {
        assert_eq!(
            path.file_name().unwrap().to_string_lossy(),
            format!("step_{step:09}")
        );
    }

    // Observing changes nothing.
    run::train(&resolved, &plain, false, false).unwrap();
    assert_eq!(
        progress_without_times(&hooked),
        progress_without_times(&plain)
    );
    assert_eq!(
        std::fs::read_to_string(plain.join("eval.csv")).unwrap(),
        eval
    );
    let _ = std::fs::remove_dir_all(&base);
}
