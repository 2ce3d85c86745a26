//! The actor a run delivers, chosen on validation targets (`policy/delivered.json`,
//! `armgym_rl::delivery`): its figures are `armgym eval`'s on the same 200 targets, the rule
//! picks the trained actor where the averaged one fails significantly more often (the
//! campaign's Epson LS3 E2 seed 1, whose target actor leaves the Search box on its first
//! step) and keeps the averaged one otherwise, `eval` follows the
//! file, a stale file is ignored and a bad one named, and `armgym train` writes it.

mod common;

use common::{command, input_error, ok_stdout, path_str, root, temp_dir, with_sets};

use serde_json::Value;
use std::path::{Path, PathBuf};

/// `armgym ARGS` from the checkout's root, where the copied runs' `robots/…` paths resolve.
fn armgym(args: &[&str]) -> std::process::Output {
    command()
        .current_dir(root())
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run armgym: {e}"))
}

/// A copy of a committed run's directory (config, summary, policy) without its delivery.
fn copy_run(rel: &str, tag: &str) -> PathBuf {
    let src = root().join(rel);
    let dst = temp_dir(tag).join("run");
    std::fs::create_dir_all(dst.join("policy")).unwrap();
    for f in ["config.toml", "summary.json"] {
        std::fs::copy(src.join(f), dst.join(f)).unwrap();
    }
    for e in std::fs::read_dir(src.join("policy")).unwrap() {
        let e = e.unwrap();
        if e.file_name() != "delivered.json" {
            std::fs::copy(e.path(), dst.join("policy").join(e.file_name())).unwrap();
        }
    }
    dst
}

fn json_of(stdout: &str) -> Value {
    let text = stdout.split("\n|").next().unwrap_or_default();
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

/// `armgym eval DIR` with `extra`: its JSON.
fn eval(dir: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["eval", path_str(dir)];
    args.extend_from_slice(extra);
    json_of(&ok_stdout(&armgym(&args)))
}

fn deliver(dir: &Path) -> Value {
    let stdout = ok_stdout(&armgym(&["deliver", path_str(dir)]));
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

/// The sign test's p-value computed another way than the library: each binomial term from
/// log-factorials.
fn binomial_tail(b: u64, c: u64) -> f64 {
    let n = b + c;
    let ln_fact = |m: u64| (1..=m).map(|i| (i as f64).ln()).sum::<f64>();
    (b..=n)
        .map(|k| (ln_fact(n) - ln_fact(k) - ln_fact(n - k) - n as f64 * 2f64.ln()).exp())
        .sum::<f64>()
        .min(1.0)
}

/// Checks a delivery against `armgym eval` on the validation targets, actor by actor, and the
/// rule on those figures; returns the chosen actor.
fn check_against_eval(dir: &Path, delivery: &Value) -> String {
    assert_eq!(delivery["seed"], 271_828);
    assert_eq!(delivery["targets"], 200);
    let mut successes = Vec::new();
    for actor in ["online", "target"] {
        let e = eval(
            dir,
            &["--actor", actor, "--seed", "271828", "--targets", "200"],
        );
        let d = &delivery[actor];
        assert_eq!(d["successes"], e["successes"], "{actor}: {d} vs {e}");
        assert_eq!(d["success_rate"], e["success_rate"], "{actor}");
        assert_eq!(
            d["mean_abs_position_error_per_success"], e["mean_abs_position_error_per_success"],
            "{actor}"
        );
        assert_eq!(
            d["mean_episode_length_per_success"],
            e["mean_episode_length_per_success"]
        );
        successes.push(e["successes"].as_u64().unwrap());
    }
    // The targets one actor alone reaches: their difference is the difference of the
    // successes, and neither exceeds its actor's successes.
    let (b, c) = (
        delivery["online_only"].as_u64().unwrap(),
        delivery["target_only"].as_u64().unwrap(),
    );
    assert_eq!(
        b as i64 - c as i64,
        successes[0] as i64 - successes[1] as i64
    );
    assert!(
        b <= successes[0] && c <= successes[1] && b + c <= 200,
        "{delivery}"
    );
    let p = binomial_tail(b, c);
    let got = delivery["p_value"].as_f64().unwrap();
    assert!((got - p).abs() <= 1e-9 * p.max(1e-300), "{got} against {p}");
    let expected = if p < 0.05 { "online" } else { "target" };
    assert_eq!(delivery["actor"], expected, "{delivery}");
    expected.to_string()
}

#[test]
fn the_epson_run_whose_target_actor_leaves_the_box_delivers_its_trained_actor() {
    let rel = "results/sweeps/thesis_robots/epson_ls3_e2_ddpg/default/seed1";
    let dir = copy_run(rel, "epson");
    let delivery = deliver(&dir);
    assert_eq!(check_against_eval(&dir, &delivery), "online");
    // The averaged actor fails a share of the validation targets, as it fails the test's.
    assert!(
        delivery["target"]["successes"].as_u64().unwrap() < 190,
        "{delivery}"
    );
    // Written to the policy folder, and what `eval` acts with by default, bit for bit.
    let file: Value =
        serde_json::from_slice(&std::fs::read(dir.join("policy/delivered.json")).unwrap()).unwrap();
    assert_eq!(file, delivery);
    let default = eval(&dir, &[]);
    assert_eq!(default["actor"], "online");
    let mut online = eval(&dir, &["--actor", "online"]);
    assert_eq!(online, default);
    // The committed run holds the same delivery (its figures are this checkout's arithmetic).
    let committed = root().join(rel).join("policy/delivered.json");
    if committed.is_file() {
        let c: Value = serde_json::from_slice(&std::fs::read(committed).unwrap()).unwrap();
        assert_eq!(c, delivery);
    }
    // The file decides: pointing it at the target actor makes that the default.
    let mut edited = delivery.clone();
    edited["actor"] = "target".into();
    std::fs::write(dir.join("policy/delivered.json"), edited.to_string()).unwrap();
    assert_eq!(eval(&dir, &[]), eval(&dir, &["--actor", "target"]));
    online["actor"] = "target".into();
    assert_ne!(eval(&dir, &[]), online, "the two actors act differently");
}

#[test]
fn a_precise_averaged_actor_stays_delivered() {
    let dir = copy_run("results/ur3-td3-e1", "ur3-td3");
    let delivery = deliver(&dir);
    assert_eq!(check_against_eval(&dir, &delivery), "target");
    assert_eq!(eval(&dir, &[])["actor"], "target");
}

#[test]
fn a_bad_delivery_is_named() {
    let dir = copy_run("results/ur3-td3-e1", "bad-delivery");
    let delivery = deliver(&dir);
    let file = dir.join("policy/delivered.json");
    let mut bad = delivery.clone();
    bad["actor"] = "best".into();
    std::fs::write(&file, bad.to_string()).unwrap();
    input_error(
        &armgym(&["eval", path_str(&dir)]),
        &["delivered.json", "'actor'", "\"best\""],
    );
    let mut extra = delivery.clone();
    extra["chosen_by"] = "hand".into();
    std::fs::write(&file, extra.to_string()).unwrap();
    input_error(
        &armgym(&["eval", path_str(&dir)]),
        &["delivered.json", "chosen_by"],
    );
    // A run without a final policy has nothing to deliver.
    let unfinished = temp_dir("unfinished");
    std::fs::copy(dir.join("config.toml"), unfinished.join("config.toml")).unwrap();
    input_error(
        &armgym(&["deliver", path_str(&unfinished)]),
        &["no final policy"],
    );
}

#[test]
fn train_ends_by_delivering() {
    let dir = temp_dir("train-delivers");
    let dir_s = dir.display().to_string();
    let exp = root().join("experiments/ur3_e1_td3.toml");
    let exp_s = exp.display().to_string();
    let args = with_sets(
        vec!["train", &exp_s, "--steps", "400", "--out", &dir_s],
        &[
            "training.eval_every=0",
            "training.log_interval=2",
            "training.checkpoint_every=200",
            "agent.learning_starts=100",
            "logging.view=false",
        ],
    );
    let summary: Value = serde_json::from_str(&ok_stdout(&armgym(&args))).unwrap();
    let file = dir.join("policy/delivered.json");
    let delivery: Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    assert_eq!(summary["policy_actor"], delivery["actor"]);
    assert_eq!(delivery["num_timesteps"], summary["total_timesteps"]);
    let written: Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written["policy_actor"], delivery["actor"]);
    let actor = check_against_eval(&dir, &delivery);
    assert_eq!(eval(&dir, &[])["actor"], actor.as_str());
    // `armgym deliver` on the finished run writes the same file again.
    std::fs::remove_file(&file).unwrap();
    assert_eq!(deliver(&dir), delivery);
    // A delivery of another step than the newest checkpoint's (a run resumed past its end)
    // no longer speaks for the weights: the averaged actor acts, whatever the file says.
    let mut stale = delivery.clone();
    stale["actor"] = "online".into();
    stale["num_timesteps"] = 1.into();
    std::fs::write(&file, stale.to_string()).unwrap();
    assert_eq!(eval(&dir, &[])["actor"], "target");
    stale["num_timesteps"] = delivery["num_timesteps"].clone();
    std::fs::write(&file, stale.to_string()).unwrap();
    assert_eq!(eval(&dir, &[])["actor"], "online");
}
