//! `armgym train` killed with SIGKILL, again and again, then resumed: the run that finishes is
//! the uninterrupted run — same logs (but for wall times), same evaluations, final actors that
//! act the same.

mod common;

use common::{has_checkpoint, root, SUMMARY_KEYS};

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A short TD3 run on UR3 E1: small networks, checkpoints every 500 steps.
fn train_args(out: &Path) -> Vec<String> {
    let mut args: Vec<String> = vec![
        "train".into(),
        root()
            .join("experiments/ur3_e1_td3.toml")
            .display()
            .to_string(),
    ];
    for s in [
        "training.total_timesteps=8000",
        "training.checkpoint_every=500",
        "training.eval_every=2000",
        "training.eval_episodes=10",
        "training.threads=1",
        "agent.batch_size=64",
        "agent.net_arch={ hidden = [64, 64], activation = \"relu\" }",
        "environment.ik.preset=\"fast\"",
        "logging.tensorboard=false",
    ] {
        args.push("--set".into());
        args.push(s.into());
    }
    args.push("--out".into());
    args.push(out.display().to_string());
    args
}

fn command(args: &[String]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_armgym"));
    c.args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

/// progress.csv without the wall-clock columns, and eval.csv.
fn logs(dir: &Path) -> (Vec<String>, String) {
    let progress = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let rows = progress
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 11, "a whole row: {l}");
            [&f[..2], &f[4..]].concat().join(",")
        })
        .collect();
    (rows, std::fs::read_to_string(dir.join("eval.csv")).unwrap())
}

#[test]
fn a_run_killed_at_any_moment_resumes_to_the_uninterrupted_run() {
    let base = std::env::temp_dir().join(format!("armgym-kill-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let whole = base.join("whole");
    let status = command(&train_args(&whole)).status().unwrap();
    assert!(status.success());

    let cut = base.join("cut");
    let resume: Vec<String> = vec!["train".into(), "--resume".into(), cut.display().to_string()];
    let mut kills = 0;
    // Kill points after the first checkpoint: soon, mid-run, late (the run takes a few
    // seconds here; wherever they land, the outcome must be the same).
    for (session, delay_ms) in [0u64, 90, 700, 1500].into_iter().enumerate() {
        let args = if session == 0 {
            train_args(&cut)
        } else {
            resume.clone()
        };
        let mut child = command(&args).spawn().unwrap();
        let start = Instant::now();
        while !has_checkpoint(&cut) && start.elapsed() < Duration::from_secs(120) {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(delay_ms));
        let finished = child.try_wait().unwrap().is_some();
        // SIGKILL: no handler runs, nothing is flushed.
        child.kill().ok();
        child.wait().unwrap();
        if !finished {
            kills += 1;
        }
    }
    eprintln!("{kills} sessions killed");
    let done = command(&resume).status().unwrap();
    assert!(done.success(), "the resumed run failed");
    assert!(kills >= 1, "no session was killed before it finished");

    let (rows_whole, eval_whole) = logs(&whole);
    let (rows_cut, eval_cut) = logs(&cut);
    assert!(rows_whole.len() > 20);
    assert_eq!(rows_cut, rows_whole, "progress.csv after {kills} kills");
    assert_eq!(eval_cut, eval_whole, "eval.csv after {kills} kills");
    // The final actors act the same: the prediction test's JSON (every figure at full
    // precision) is equal for both. (The .bpk files themselves carry per-save metadata.)
    for actor in ["online", "target"] {
        let eval = |d: &Path| -> serde_json::Value {
            let out = Command::new(env!("CARGO_BIN_EXE_armgym"))
                .args(["eval", &d.display().to_string(), "--targets", "50"])
                .args(["--actor", actor])
                .current_dir(root())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let text = String::from_utf8(out.stdout).unwrap();
            let mut v: serde_json::Value = serde_json::Deserializer::from_str(&text)
                .into_iter()
                .next()
                .unwrap()
                .unwrap();
            v.as_object_mut().unwrap().remove("run_dir");
            v
        };
        let (a, b) = (eval(&whole), eval(&cut));
        assert!(a["mean_reward_all"].as_f64().is_some(), "{a}");
        assert_eq!(a, b, "{actor} actor after {kills} kills");
    }
    let summary = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
    };
    let (s1, s2) = (summary(&whole), summary(&cut));
    for key in SUMMARY_KEYS {
        assert_eq!(s1[key], s2[key], "summary {key}");
    }
    let _ = std::fs::remove_dir_all(&base);
}
