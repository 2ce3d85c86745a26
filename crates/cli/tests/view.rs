//! `armgym view` end to end: a committed run's episodes (targets and outcomes as
//! `armgym predict` gives them, every frame's joints consistent with its trail by armgym's FK),
//! a robot file's trajectory, `armgym train`'s end-of-training view (`logging.view`), and bad
//! input — exit code 2 with a message naming the file or option. The page in a browser is
//! crates/view/tests/browser.rs.

mod common;

use common::{armgym, input_error, ok_stdout, path_str, robot_file, root, temp_dir, with_sets};

use armgym_kinematics::{fk, load_robot};
use serde_json::Value;
use std::path::Path;

/// The data block of a page written by `armgym view`.
fn page_data(file: &Path) -> Value {
    let html = std::fs::read_to_string(file).unwrap();
    let open = "<script type=\"application/json\" id=\"armgym-data\">";
    let start = html.find(open).expect("data block") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

fn json(o: &std::process::Output) -> Value {
    serde_json::from_str(&ok_stdout(o)).unwrap()
}

fn v3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|k| v[k].as_f64().unwrap())
}

#[test]
fn a_runs_episodes_match_predict_and_fk() {
    let run = root().join("results/ur3-td3-e1");
    let dir = temp_dir("view-run");
    let out = dir.join("v.html");
    let j = json(&armgym(&[
        "view",
        path_str(&run),
        "--episodes",
        "3",
        "--seed",
        "7",
        "--out",
        path_str(&out),
    ]));
    assert_eq!(j["episodes"], 3);
    assert_eq!(j["actor"], "target");
    assert_eq!(
        j["bytes"].as_u64().unwrap(),
        std::fs::metadata(&out).unwrap().len()
    );
    // Episode 0 is `armgym predict --target random --seed 7`: same target, same outcome.
    let p = json(&armgym(&[
        "predict",
        path_str(&run),
        "--target",
        "random",
        "--seed",
        "7",
        "--out",
        path_str(&dir.join("predict")),
    ]));
    let row = &j["episode_rows"][0];
    assert_eq!(row["target"], p["target"]);
    assert_eq!(row["final_distance"], p["final_distance"]);
    assert_eq!(row["steps"], p["steps"]);
    assert_eq!(row["end_reason"], p["end_reason"]);
    // The page: every frame's joints give its trail point by armgym's FK; the smoothing is
    // predict's (its 100 samples); outcome fields as printed.
    let data = page_data(&out);
    let robot = load_robot(&robot_file("ur3")).unwrap();
    let eps = data["episodes"].as_array().unwrap();
    assert_eq!(eps.len(), 3);
    for (i, e) in eps.iter().enumerate() {
        let joints = e["joints"].as_array().unwrap();
        let path = e["path"].as_array().unwrap();
        assert_eq!(joints.len(), path.len());
        assert_eq!(
            joints.len() as u64,
            j["episode_rows"][i]["steps"].as_u64().unwrap() + 1
        );
        for (q, pt) in joints.iter().zip(path) {
            let q: Vec<f64> = q
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let want = fk(&robot, &q).unwrap().translation.vector;
            let got = v3(pt);
            let err = (0..3)
                .map(|k| (got[k] - want[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(err < 1e-12, "episode {i}: trail {got:?} vs FK {want:?}");
        }
        assert_eq!(e["target"], j["episode_rows"][i]["target"]);
        assert_eq!(e["end_reason"], j["episode_rows"][i]["end_reason"]);
    }
    let smoothed = eps[0]["smoothed"].as_array().unwrap();
    assert_eq!(smoothed.len(), 100);
    let spline = p["path"].as_array().unwrap();
    assert_eq!(eps[0]["path"].as_array().unwrap(), spline);
    assert_eq!(data["scene"]["task"]["name"], "e1");
    assert_eq!(
        data["scene"]["robot"]["joints"].as_array().unwrap().len(),
        6
    );
}

#[test]
fn a_robot_files_trajectory() {
    let dir = temp_dir("view-robot");
    let csv = dir.join("q.csv");
    std::fs::write(
        &csv,
        "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0.1,-0.2,0.3,-0.4,0.5,-0.6\n0.2,-0.4,0.6,-0.8,1.0,-1.2\n",
    )
    .unwrap();
    let out = dir.join("r.html");
    let j = json(&armgym(&[
        "view",
        path_str(&robot_file("ur3")),
        "--input",
        path_str(&csv),
        "--task",
        "e2",
        "--out",
        path_str(&out),
    ]));
    assert_eq!(j["frames"], 3);
    assert_eq!(j["task"], "e2");
    let robot = load_robot(&robot_file("ur3")).unwrap();
    let want = fk(&robot, &[0.2, -0.4, 0.6, -0.8, 1.0, -1.2])
        .unwrap()
        .translation
        .vector;
    let got = v3(&j["last_position"]);
    assert!(
        (0..3).all(|k| (got[k] - want[k]).abs() < 1e-15),
        "{got:?} {want:?}"
    );
    let data = page_data(&out);
    assert_eq!(data["scene"]["task"]["obstacle"]["kind"], "sphere");
    assert_eq!(data["episodes"][0]["joints"][1][2], 0.3);
}

#[test]
fn bad_input_exits_2_naming_what_is_wrong() {
    let dir = temp_dir("view-bad");
    // A run directory without a policy.
    let run = dir.join("run");
    std::fs::create_dir_all(&run).unwrap();
    let config = std::fs::read_to_string(root().join("results/ur3-td3-e1/config.toml")).unwrap();
    let config = config.replace(
        "\"robots/ur3.toml\"",
        &format!("{:?}", path_str(&robot_file("ur3"))),
    );
    std::fs::write(run.join("config.toml"), config).unwrap();
    input_error(
        &armgym(&["view", path_str(&run)]),
        &["no checkpoint", "policy"],
    );
    // A CSV with the wrong number of joints.
    let csv = dir.join("q.csv");
    std::fs::write(&csv, "q1,q2,q3\n0,0,0\n").unwrap();
    input_error(
        &armgym(&[
            "view",
            path_str(&robot_file("ur3")),
            "--input",
            path_str(&csv),
        ]),
        &["q.csv", "3 joint columns", "6 joints"],
    );
    // A robot file with errors.
    let text = std::fs::read_to_string(robot_file("ur3")).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, format!("{text}\nbogus_key = 1\n")).unwrap();
    input_error(
        &armgym(&["view", path_str(&bad)]),
        &["bad.toml", "bogus_key"],
    );
    // Options of the other form, no such path, no such task, no episodes.
    input_error(
        &armgym(&["view", path_str(&robot_file("ur3")), "--episodes", "3"]),
        &["--episodes", "run directory"],
    );
    input_error(
        &armgym(&[
            "view",
            path_str(&root().join("results/ur3-td3-e1")),
            "--input",
            "q.csv",
        ]),
        &["--input", "robot file"],
    );
    input_error(
        &armgym(&["view", path_str(&dir.join("missing"))]),
        &["missing", "no such file or directory"],
    );
    input_error(
        &armgym(&["view", path_str(&robot_file("ur3")), "--task", "e9"]),
        &["--task e9", "e1, e1_derived, e2, e2_derived"],
    );
    input_error(
        &armgym(&[
            "view",
            path_str(&root().join("results/ur3-td3-e1")),
            "--episodes",
            "0",
        ]),
        &["--episodes"],
    );
}

/// A tiny training run; `view` sets `logging.view`.
fn train(dir: &Path, view: bool) -> Value {
    let experiment = root().join("experiments/ur3_e1_td3.toml");
    let logging = format!("logging.view={view}");
    let args = with_sets(
        vec![
            "train",
            path_str(&experiment),
            "--steps",
            "200",
            "--out",
            path_str(dir),
        ],
        &[
            "training.eval_every=0",
            "training.eval_episodes=2",
            "agent.learning_starts=100",
            logging.as_str(),
        ],
    );
    json(&armgym(&args))
}

#[test]
fn train_writes_the_view_unless_logging_view_is_false() {
    let on = temp_dir("view-train-on");
    let j = train(&on, true);
    let file = on.join("view.html");
    assert_eq!(j["view"], file.display().to_string());
    let data = page_data(&file);
    assert_eq!(data["episodes"].as_array().unwrap().len(), 2);
    let off = temp_dir("view-train-off");
    let j = train(&off, false);
    assert!(j.get("view").is_none(), "{j}");
    assert!(!off.join("view.html").exists());
    assert!(off.join("policy").is_dir() || off.join("checkpoints").is_dir());
}
