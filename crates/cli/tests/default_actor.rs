//! Which actor `armgym eval` and `armgym predict` act with when `--actor` is not given: the
//! actor the run delivers, resolved per algorithm — DDPG's/TD3's Polyak-averaged target actor
//! (on the committed TD3 run), SAC's Polyak-averaged actor (on a tiny SAC run trained here; its
//! only actor with `agent.actor_average_tau = 0`) —
//! bit for bit what the explicit `--actor` gives, and said in the JSON, on stderr and in
//! `armgym train`'s summary.

mod common;

use common::{armgym, root, temp_dir, with_sets};

use serde_json::Value;
use std::process::Output;

fn ok(o: &Output) -> (String, String) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `armgym eval DIR --targets 20 --seed 7` plus `extra`: its whole stdout (JSON and Markdown
/// rows) and stderr.
fn eval(dir: &str, extra: &[&str]) -> (String, String) {
    let mut args = vec!["eval", dir, "--targets", "20", "--seed", "7"];
    args.extend_from_slice(extra);
    ok(&armgym(&args))
}

/// The JSON part of `armgym eval`'s stdout (before the Markdown rows).
fn json(stdout: &str) -> Value {
    let text = stdout.split("\n|").next().unwrap_or_default();
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

#[test]
fn td3_default_is_the_target_actor() {
    let dir = root().join("results/ur3-td3-e1").display().to_string();
    let (default, note) = eval(&dir, &[]);
    let (target, _) = eval(&dir, &["--actor", "target"]);
    let (online, _) = eval(&dir, &["--actor", "online"]);
    // Bit-identical output, actor name and Markdown label included.
    assert_eq!(default, target);
    assert_eq!(json(&default)["actor"], "target", "{default}");
    assert!(default.contains("TD3 (target actor)"), "{default}");
    assert!(note.contains("target actor"), "{note}");
    // The two actors act differently, so the comparison above can fail.
    assert_eq!(json(&online)["actor"], "online");
    assert_ne!(
        json(&online)["mean_abs_position_error"],
        json(&default)["mean_abs_position_error"]
    );
    // `armgym predict`: the same episode as with `--actor target`.
    let out = temp_dir("td3-predict").display().to_string();
    let predict = |extra: &[&str]| {
        let mut args = vec!["predict", &dir, "--out", &out];
        args.extend_from_slice(extra);
        let (stdout, _) = ok(&armgym(&args));
        serde_json::from_str::<Value>(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
    };
    let (p, pt) = (predict(&[]), predict(&["--actor", "target"]));
    assert_eq!(p, pt);
    assert_eq!(p["actor"], "target");
}

/// A tiny SAC run trained here (300 steps) with `extra` settings: its directory, `armgym
/// train`'s summary and its stderr.
fn tiny_sac(name: &str, extra: &[&str]) -> (String, Value, String) {
    let dir = temp_dir(name);
    let (dir_s, exp) = (
        dir.display().to_string(),
        root()
            .join("experiments/ur3_e1_sac.toml")
            .display()
            .to_string(),
    );
    let mut sets = vec!["training.eval_every=0", "training.log_interval=2"];
    sets.extend_from_slice(extra);
    let args = with_sets(
        vec!["train", &exp, "--steps", "300", "--out", &dir_s],
        &sets,
    );
    let (summary, train_note) = ok(&armgym(&args));
    let summary: Value = serde_json::from_str(&summary).unwrap_or_else(|e| panic!("{e}"));
    let written: Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written["policy_actor"], summary["policy_actor"]);
    (dir_s, summary, train_note)
}

/// `armgym predict DIR --out OUT` plus `extra`: its JSON.
fn predict(dir: &str, out: &str, extra: &[&str]) -> Value {
    let mut args = vec!["predict", dir, "--out", out];
    args.extend_from_slice(extra);
    let (stdout, _) = ok(&armgym(&args));
    serde_json::from_str::<Value>(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

#[test]
fn sac_default_is_its_averaged_actor() {
    let (dir, summary, train_note) = tiny_sac("sac", &[]);
    assert_eq!(summary["policy_actor"], "target", "{summary}");
    assert!(train_note.contains("target actor"), "{train_note}");

    let (default, note) = eval(&dir, &[]);
    let (target, _) = eval(&dir, &["--actor", "target"]);
    let (online, _) = eval(&dir, &["--actor", "online"]);
    assert_eq!(default, target);
    assert_eq!(json(&default)["actor"], "target");
    assert_eq!(json(&default)["actions"], "deterministic");
    assert!(default.contains("SAC (averaged actor)"), "{default}");
    assert!(note.contains("Polyak-averaged actor"), "{note}");
    // The two actors act differently, so the comparison above can fail.
    assert_eq!(json(&online)["actor"], "online");
    assert_ne!(
        json(&online)["mean_reward_all"],
        json(&default)["mean_reward_all"]
    );
    let out = temp_dir("sac-predict").display().to_string();
    let (p, pt) = (
        predict(&dir, &out, &[]),
        predict(&dir, &out, &["--actor", "target"]),
    );
    assert_eq!(p, pt);
    assert_eq!(p["actor"], "target");
}

#[test]
fn sac_without_an_averaged_actor_acts_with_its_only_actor() {
    let (dir_s, summary, train_note) = tiny_sac("sac-no-average", &["agent.actor_average_tau=0"]);
    assert_eq!(summary["policy_actor"], "online", "{summary}");
    assert!(train_note.contains("online actor"), "{train_note}");

    let (default, note) = eval(&dir_s, &[]);
    let (online, _) = eval(&dir_s, &["--actor", "online"]);
    assert_eq!(default, online);
    assert_eq!(json(&default)["actor"], "online");
    assert_eq!(json(&default)["algorithm"], "SAC");
    assert!(note.contains("only actor"), "{note}");
    // The explicit target actor is a clear error.
    let o = armgym(&["eval", &dir_s, "--actor", "target"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("no target actor"), "{e}");
    // `armgym predict`: the same episode as with `--actor online`.
    let out = temp_dir("sac-no-average-predict").display().to_string();
    let (p, po) = (
        predict(&dir_s, &out, &[]),
        predict(&dir_s, &out, &["--actor", "online"]),
    );
    assert_eq!(p, po);
    assert_eq!(p["actor"], "online");
}
