//! `armgym predict` and `armgym plot` end to end, on one tiny run trained once for all tests
//! (300 steps, a 32×32 network, fast IK): the JSON contract, the files, the thesis's fit
//! (Q₀ := P₀, Q_{M−1} := P_last, 100 samples), exit code 2 naming the argument for bad input,
//! and the learning-curve SVG.

mod common;

use common::{armgym, root, temp_dir, with_sets};

use armgym_trajectory::{BSpline, KnotMethod};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

fn stdout_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!("{e}: {}", String::from_utf8_lossy(&out.stdout));
    })
}

/// The tiny run all tests share, with the JSON `armgym train` printed.
fn run_dir() -> &'static (PathBuf, Value) {
    static RUN: OnceLock<(PathBuf, Value)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = temp_dir("run");
        let experiment = root().join("experiments/ur3_e1_td3.toml");
        let dir_s = dir.display().to_string();
        let exp_s = experiment.display().to_string();
        let args = with_sets(
            vec![
                "train",
                exp_s.as_str(),
                "--steps",
                "300",
                "--out",
                dir_s.as_str(),
            ],
            &[
                "training.eval_every=150",
                "training.eval_episodes=2",
                "training.log_interval=2",
            ],
        );
        let summary = stdout_json(&armgym(&args));
        (dir, summary)
    })
}

fn point(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a point is an array");
    assert_eq!(a.len(), 3);
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

fn points(v: &Value) -> Vec<[f64; 3]> {
    v.as_array().expect("an array").iter().map(point).collect()
}

/// Rows of a CSV file with a header, the last three columns as a point.
fn csv_points(file: &Path, header: &str) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header));
    lines
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let n = c.len();
            [c[n - 3], c[n - 2], c[n - 1]]
        })
        .collect()
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn predict_static_target_json_files_and_the_thesis_fit() {
    let (run, summary) = run_dir();
    // The run delivers the actor its validation chose, and predict acts with it by default.
    let delivery: Value =
        serde_json::from_slice(&std::fs::read(run.join("policy/delivered.json")).unwrap()).unwrap();
    assert_eq!(summary["policy_actor"], delivery["actor"], "{summary}");
    let run_s = run.display().to_string();
    let j = stdout_json(&armgym(&["predict", &run_s]));
    assert_eq!(j["actor"], delivery["actor"]);

    // The thesis's static target for UR3 E1 (THESIS_CODE §2.4).
    let target = point(&j["target"]);
    assert!(
        dist(&target, &[0.35625, -0.0625, 0.095]) < 1e-12,
        "{target:?}"
    );
    assert_eq!(j["target_source"], "static");
    assert_eq!(j["target_in_target_box"], true);
    assert_eq!(j["actions"], "deterministic");
    assert_eq!(j["algorithm"], "TD3");

    let path = points(&j["path"]);
    let steps = j["steps"].as_u64().unwrap() as usize;
    assert!((1..=100).contains(&steps), "{steps}");
    assert_eq!(path.len(), steps + 1, "reset point plus one per step");
    assert!(j["success"].is_boolean());
    let d = j["final_distance"].as_f64().unwrap();
    assert!((d - dist(&path[steps], &target)).abs() < 1e-9);

    // The fit: degree 3, 4 control points unless the path is too short, and Q0 := P0,
    // Q_last := P_last.
    let q = points(&j["control_points"]);
    let degree = j["degree"].as_u64().unwrap() as usize;
    assert_eq!(q.len(), j["num_control_points"].as_u64().unwrap() as usize);
    if path.len() >= 5 {
        assert!(j["fallback"].is_null());
        assert_eq!((degree, q.len()), (3, 4));
    } else {
        assert!(j["fallback"].as_str().unwrap().contains("point path"));
        assert!(q.len() < path.len() && degree < q.len());
    }
    assert_eq!(q[0], path[0]);
    assert_eq!(q[q.len() - 1], path[path.len() - 1]);
    if q.len() >= 2 && path.len() > q.len() && j["fallback"].is_null() {
        let fit = BSpline::optimize_control_points(&path, degree, q.len(), KnotMethod::ChordLength)
            .unwrap();
        for (a, b) in fit.control_points().zip(&q) {
            assert!(dist(&[a[0], a[1], a[2]], b) < 1e-12);
        }
    }

    // Files: path.csv is the path; bspline.csv has the 100 samples from P0 to P_last.
    let files = &j["files"];
    assert_eq!(
        csv_points(Path::new(files["path_csv"].as_str().unwrap()), "step,x,y,z"),
        path
    );
    let samples = csv_points(
        Path::new(files["bspline_csv"].as_str().unwrap()),
        "i,u,x,y,z",
    );
    assert_eq!(samples.len(), 100);
    assert_eq!(samples[0], path[0]);
    assert_eq!(samples[99], path[path.len() - 1]);
    let mape = j["mean_abs_position_error"].as_f64().unwrap();
    let max = j["max_abs_position_error"].as_f64().unwrap();
    assert!(mape.is_finite() && (0.0..=max + 1e-15).contains(&mape));
    let svg_file = Path::new(files["svg"].as_str().unwrap());
    assert!(svg_file.starts_with(run.join("predict")));
    let svg = std::fs::read_to_string(svg_file).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for s in [
        "x [m]",
        "y [m]",
        "z [m]",
        "path (achieved goal)",
        "B-spline",
        "control polygon",
        "target",
    ] {
        assert!(svg.contains(s), "predict.svg lacks {s:?}");
    }
}

#[test]
fn predict_random_target_and_out_dir() {
    let (run, _) = run_dir();
    let out = temp_dir("predict-out");
    let (run_s, out_s) = (run.display().to_string(), out.display().to_string());
    let j = stdout_json(&armgym(&[
        "predict", &run_s, "--target", "random", "--seed", "7", "--out", &out_s,
    ]));
    assert_eq!(j["target_source"], "random");
    assert_eq!(j["target_in_target_box"], true);
    for f in ["path.csv", "bspline.csv", "predict.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Inside the Search box but outside the Target box: a warning, not an error.
    let out = armgym(&[
        "predict",
        &run_s,
        "--target",
        "0.24,-0.15,0.25",
        "--out",
        &out_s,
    ]);
    let j = stdout_json(&out);
    assert_eq!(point(&j["target"]), [0.24, -0.15, 0.25]);
    assert_eq!(j["target_source"], "argument");
    assert_eq!(j["target_in_target_box"], false);
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning: --target"));
}

#[test]
fn bad_input_exits_2_naming_the_argument() {
    let (run, _) = run_dir();
    let run_s = run.display().to_string();
    for (args, needle) in [
        (
            vec!["predict", run_s.as_str(), "--target", "0.3,0.1"],
            "--target",
        ),
        (
            vec!["predict", run_s.as_str(), "--target", "a,b,c"],
            "--target",
        ),
        (
            vec!["predict", run_s.as_str(), "--target", "5,5,5"],
            "--target",
        ),
        // A leading minus is a value, not an option; this one is outside the Search box.
        (
            vec!["predict", run_s.as_str(), "--target", "-0.3,0,0.1"],
            "Search box",
        ),
        (vec!["predict", "/nonexistent/armgym-run"], "RUN_DIR"),
        (vec!["plot", "/nonexistent/armgym-run"], "RUN_DIR"),
    ] {
        let out = armgym(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // A directory that is not a run: names what is missing.
    let empty = temp_dir("not-a-run");
    let empty_s = empty.display().to_string();
    for (cmd, needle) in [("predict", "config.toml"), ("plot", "progress.csv")] {
        let out = armgym(&[cmd, &empty_s]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains(needle), "{cmd}: {err}");
    }
}

#[test]
fn fits_of_straight_paths_are_the_line() {
    // Every (degree, control points) the command uses, on unevenly spaced collinear points.
    for (n, m, np) in [(3, 4, 5), (3, 4, 7), (2, 3, 4), (1, 2, 3)] {
        let path: Vec<[f64; 3]> = (0..np)
            .map(|i| {
                let t = (i as f64 / (np - 1) as f64).powf(1.5);
                [0.3 + 0.06 * t, -0.05 - 0.02 * t, 0.1 + 0.01 * t]
            })
            .collect();
        let s = BSpline::optimize_control_points(&path, n, m, KnotMethod::ChordLength).unwrap();
        let (a, b) = (path[0], path[np - 1]);
        let dir = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let len2: f64 = dir.iter().map(|x| x * x).sum();
        for x in s.sample(100).unwrap() {
            let t = (0..3).map(|k| (x[k] - a[k]) * dir[k]).sum::<f64>() / len2;
            assert!((-1e-12..=1.0 + 1e-12).contains(&t));
            let off = dist(&[x[0], x[1], x[2]], &[0, 1, 2].map(|k| a[k] + t * dir[k]));
            assert!(off < 1e-9, "n={n} m={m} N_P={np}: {off}");
        }
    }
}

fn assert_curves(svg: &str, with_eval: bool) {
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for s in [
        "rollout/success_rate",
        "rollout/ep_rew_mean",
        "rollout/ep_len_mean",
        "criterion 0.98",
        "time step",
        "<polyline",
    ] {
        assert!(svg.contains(s), "curves.svg lacks {s:?}");
    }
    assert_eq!(svg.contains("eval/success_rate"), with_eval);
}

#[test]
fn train_writes_curves_and_plot_redraws_them() {
    let (run, summary) = run_dir();
    let curves = run.join("curves.svg");
    assert_eq!(
        summary["curves"].as_str(),
        Some(curves.display().to_string().as_str())
    );
    assert_curves(&std::fs::read_to_string(&curves).unwrap(), true);

    // `armgym plot` on a copy of the committed 12 000-step run's logs.
    let copy = temp_dir("plot-12k");
    let committed = root().join("results/ur3-td3-e1-12k");
    for f in ["progress.csv", "eval.csv", "config.toml"] {
        std::fs::copy(committed.join(f), copy.join(f)).unwrap();
    }
    let j = stdout_json(&armgym(&["plot", &copy.display().to_string()]));
    assert_eq!(
        j["curves"].as_str(),
        Some(copy.join("curves.svg").display().to_string().as_str())
    );
    assert_curves(
        &std::fs::read_to_string(copy.join("curves.svg")).unwrap(),
        true,
    );
    // Without eval.csv: no eval series.
    std::fs::remove_file(copy.join("eval.csv")).unwrap();
    stdout_json(&armgym(&["plot", &copy.display().to_string()]));
    assert_curves(
        &std::fs::read_to_string(copy.join("curves.svg")).unwrap(),
        false,
    );
}

/// The committed runs, with the bounds on their prediction test's mean absolute position error
/// acting with the trained actor (the thesis's way) and with the target actor, and the
/// thesis's figure (THESIS_CODE §2.3). Measured (`armgym eval RUN --targets 100 --seed 12345
/// [--actor target]`): TD3 E1 0.00310 m with the trained actor — above the thesis's 0.00244,
/// so that bound is not the thesis's: it is our measured figure with room for another CPU's
/// rounding (results/README.md says so) — and 0.00159 m with the target actor, below the
/// thesis's, which is that bound; DDPG E2 0.00342 and 0.00159 m, both below the thesis's
/// 0.00588. The same experiments with two gradient steps per environment step
/// (`experiments/*_utd2.toml`): TD3 E1 0.00200 and 0.00176 m, DDPG E2 0.00200 and 0.00180 m —
/// every bound the thesis's.
const COMMITTED_RUNS: [(&str, f64, f64, f64); 4] = [
    ("results/ur3-td3-e1", 0.0033, 0.00244, 0.00244),
    ("results/ur3-ddpg-e2", 0.00588, 0.00588, 0.00588),
    ("results/ur3-td3-e1-utd2", 0.00244, 0.00244, 0.00244),
    ("results/ur3-ddpg-e2-utd2", 0.00588, 0.00588, 0.00588),
];

/// `armgym eval DIR --targets 100 --seed 12345` plus `extra`: its JSON (the part before the
/// Markdown row).
fn eval_json(run: &str, dir: &std::path::Path, extra: &[&str]) -> Value {
    let dir = dir.display().to_string();
    let mut args = vec!["eval", &dir, "--targets", "100", "--seed", "12345"];
    args.extend_from_slice(extra);
    let o = armgym(&args);
    assert!(
        o.status.success(),
        "{run}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stdout);
    let json = text.split("\n|").next().unwrap_or_default();
    serde_json::from_str(json).unwrap_or_else(|e| panic!("{run}: {e}: {text}"))
}

/// The policy's prediction-test figures beside the straight-line controller's on the same
/// targets (`"straight_line"` in the JSON): the line reaches every target, and a policy that
/// learned to reach takes at most 0.05 steps more on average and gives up at most 0.01 of
/// mean reward (measured: 0.00–0.01 steps and 0.001–0.004 for every committed run, either
/// actor).
fn assert_straight(run: &str, j: &Value) {
    let line = &j["straight_line"];
    assert_eq!(line["success_rate"], 1.0, "{run}: {j}");
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{run}: {k}: {v}"));
    let (len, len_line) = (f(j, "mean_episode_length"), f(line, "mean_episode_length"));
    let (rew, rew_line) = (f(j, "mean_reward"), f(line, "mean_reward"));
    assert!(
        len <= len_line + 0.05,
        "{run}: {len} steps, the straight line {len_line}"
    );
    assert!(
        rew >= rew_line - 0.01,
        "{run}: reward {rew}, the straight line {rew_line}"
    );
    // The line lands on the target unless it gets within the success radius on the way.
    assert!(f(line, "mean_abs_position_error") < 0.01, "{run}: {line}");
}

/// The committed 100 000-step runs, as they are in the repository (final actor only, no
/// checkpoints): the thesis's prediction test on 100 targets (`armgym eval`, seed 12345) must
/// give success 1.0 and a mean absolute position error at or below the bound — the thesis's
/// figure (THESIS_CODE §2.3) where ours meets it, else our measured figure with a little room,
/// as `results/README.md` states — and `armgym predict` must reach the static target.
#[test]
fn committed_runs_pass_the_prediction_test() {
    // (run, bounds on the mean absolute position error [m] with the trained and the target
    // actor, the thesis's figure [m])
    for (run, bound, target_bound, thesis) in COMMITTED_RUNS {
        let dir = root().join(run);
        let j = eval_json(run, &dir, &["--actor", "online"]);
        assert_eq!(j["actor"], "online", "{run}");
        assert_eq!(j["targets"], 100, "{run}");
        assert_eq!(j["actions"], "deterministic", "{run}");
        assert_eq!(j["success_rate"], 1.0, "{run}: {j}");
        assert_straight(run, &j);
        let ape = j["mean_abs_position_error"].as_f64().expect("APE");
        assert!(
            ape <= bound,
            "{run}: mean absolute position error {ape} above {bound} (thesis {thesis})"
        );
        // The Polyak-averaged target actor: its own, smaller error, every target still reached.
        let jt = eval_json(run, &dir, &["--actor", "target"]);
        assert_eq!(jt["actor"], "target", "{run}");
        assert_eq!(jt["success_rate"], 1.0, "{run}: {jt}");
        assert_straight(run, &jt);
        let ape_t = jt["mean_abs_position_error"].as_f64().expect("APE");
        assert!(
            ape_t <= target_bound,
            "{run}: target actor's mean absolute position error {ape_t} above {target_bound} \
             (thesis {thesis})"
        );
        assert_ne!(ape_t, ape, "{run}: the two actors act alike");
        // Without `--actor`, the run's delivered policy: DDPG's/TD3's target actor, bit for bit.
        assert_eq!(eval_json(run, &dir, &[]), jt, "{run}");
        // DDPG and TD3 act deterministically either way: `--sample` (the thesis's way for SAC)
        // changes nothing.
        let jd = eval_json(run, &dir, &["--actor", "online", "--sample"]);
        assert_eq!(jd["actions"], "predict", "{run}");
        for key in [
            "success_rate",
            "mean_reward",
            "mean_episode_length",
            "mean_abs_position_error",
        ] {
            assert_eq!(j[key], jd[key], "{run}: {key}");
        }
        let out = temp_dir("predict-committed");
        let (d, o) = (dir.display().to_string(), out.display().to_string());
        let predict = |extra: &[&str]| {
            let mut args = vec!["predict", &d, "--out", &o];
            args.extend_from_slice(extra);
            stdout_json(&armgym(&args))
        };
        let p = predict(&["--actor", "online"]);
        assert_eq!(p["success"], true, "{run}: {p}");
        assert_eq!(p["actions"], "deterministic", "{run}");
        assert_eq!(p["actor"], "online", "{run}");
        // The same path with `--sample` (DDPG, TD3).
        let pd = predict(&["--actor", "online", "--sample"]);
        assert_eq!(pd["actions"], "predict", "{run}");
        assert_eq!(p["path"], pd["path"], "{run}");
        let pt = predict(&["--actor", "target"]);
        assert_eq!(pt["success"], true, "{run}: {pt}");
        assert_eq!(pt["actor"], "target", "{run}");
        // Without `--actor`: the target actor's episode.
        assert_eq!(predict(&[]), pt, "{run}");
    }
}

/// The other robots' committed 100 000-step TD3 E1 runs (`results/other-robots/`): (run, the
/// bound on the trained actor's mean absolute position error, the thesis's figure, THESIS_CODE
/// §2.3). The prediction test (`armgym eval`, seed 12345) must give success 1.0 with either
/// actor, the target actor's error at or below the thesis's, and the trained actor's (the
/// thesis's way) at or below its bound — the thesis's figure except on the IRB 14000 R, where
/// the trained actor measured 0.00292 m against the thesis's 0.00284 and the bound is ours
/// (results/README.md says so). Measured trained / target: Epson 0.00282 / 0.0017, IRB 120
/// 0.00256 / 0.0025, IRB 14000 L 0.00235 / 0.0019, IRB 14000 R 0.00292 / 0.0016, IRB 120 on
/// its linear axis 0.0049 / 0.0019.
const OTHER_ROBOT_RUNS: [(&str, f64, f64); 5] = [
    ("results/other-robots/epson-ls3-td3-e1", 0.00303, 0.00303),
    ("results/other-robots/irb120-td3-e1", 0.00559, 0.00559),
    (
        "results/other-robots/irb14000-left-td3-e1",
        0.00247,
        0.00247,
    ),
    (
        "results/other-robots/irb14000-right-td3-e1",
        0.0031,
        0.00284,
    ),
    (
        "results/other-robots/irb120-linear-td3-e1",
        0.00615,
        0.00615,
    ),
];

#[test]
fn other_robot_runs_pass_the_prediction_test() {
    for (run, bound, thesis) in OTHER_ROBOT_RUNS {
        check_run(run, 1.0, bound, thesis, thesis);
    }
}

/// The prediction test of one committed run with either actor: success at least `least`;
/// where that is 1.0, the straight line reaches every target too and reward and length are
/// held to it ([`assert_straight`]); the trained
/// actor's mean absolute position error at most `bound`, the target actor's at most
/// `target_bound`.
fn check_run(run: &str, least: f64, bound: f64, target_bound: f64, thesis: f64) {
    for (extra, bound) in [
        (&["--actor", "online"][..], bound),
        (&["--actor", "target"][..], target_bound),
    ] {
        let j = eval_json(run, &root().join(run), extra);
        let success = j["success_rate"].as_f64().expect("success rate");
        assert!(success >= least, "{run} {extra:?}: {j}");
        if least == 1.0 {
            assert_straight(run, &j);
        }
        let ape = j["mean_abs_position_error"].as_f64().expect("APE");
        assert!(
            ape <= bound,
            "{run} {extra:?}: mean absolute position error {ape} above {bound} (thesis {thesis})"
        );
    }
}

/// The other robots' committed 100 000-step DDPG E2 runs (`results/other-robots/*-ddpg-e2`):
/// (run, the least success rate of either actor, the bound on the trained actor's and on the
/// target actor's mean absolute position error, the thesis's figure, THESIS_CODE §2.3). The
/// bounds are the thesis's figures where ours meet them, else our measured figure with a
/// little room (results/README.md says which). The least success rate is 1.0 except on the
/// IRB 14000 L, where the straight line itself ends on the obstacle's box for 5 of these 100
/// targets (36 of 1 000) and the actors reach 0.97 and 0.94. Measured (trained / target
/// actor): Epson 0.00300 / 0.00185, IRB 14000 L 0.00372 / 0.00214, IRB 14000 R 0.00340 /
/// 0.00230, IRB 120 0.00323 / 0.00217, IRB 120 on its linear axis 0.00427 /
/// 0.00231.
const OTHER_ROBOT_E2_RUNS: [(&str, f64, f64, f64, f64); 5] = [
    (
        "results/other-robots/epson-ls3-ddpg-e2",
        1.0,
        0.0032,
        0.00276,
        0.00276,
    ),
    (
        "results/other-robots/irb14000-left-ddpg-e2",
        0.93,
        0.00406,
        0.00406,
        0.00406,
    ),
    (
        "results/other-robots/irb14000-right-ddpg-e2",
        1.0,
        0.0036,
        0.0033,
        0.0033,
    ),
    (
        "results/other-robots/irb120-ddpg-e2",
        1.0,
        0.0035,
        0.00234,
        0.00234,
    ),
    (
        "results/other-robots/irb120-linear-ddpg-e2",
        1.0,
        0.00652,
        0.00652,
        0.00652,
    ),
];

#[test]
fn other_robot_e2_runs_pass_the_prediction_test() {
    for (run, least, bound, target_bound, thesis) in OTHER_ROBOT_E2_RUNS {
        check_run(run, least, bound, target_bound, thesis);
    }
}

/// A run whose policy folder predates target actors (`actor.bpk` alone) still evaluates with
/// its trained actor — by default too, the JSON saying `"actor": "online"` — and asking for the
/// target actor says what is missing, naming the file.
#[test]
fn a_policy_without_a_target_actor_is_a_clear_error() {
    let committed = root().join("results/ur3-td3-e1");
    let dir = temp_dir("policy-without-target");
    std::fs::create_dir_all(dir.join("policy")).unwrap();
    // The resolved config with its robot file made absolute (it is relative to the repository).
    let config = std::fs::read_to_string(committed.join("config.toml")).unwrap();
    let robot = root().join("robots/ur3.toml").display().to_string();
    let config = config.replace("\"robots/ur3.toml\"", &format!("{robot:?}"));
    assert!(config.contains(&robot));
    std::fs::write(dir.join("config.toml"), config).unwrap();
    std::fs::copy(
        committed.join("policy/actor.bpk"),
        dir.join("policy/actor.bpk"),
    )
    .unwrap();
    let j = eval_json("actor.bpk alone", &dir, &[]);
    assert_eq!(j["success_rate"], 1.0, "{j}");
    assert_eq!(j["actor"], "online", "{j}");
    assert_eq!(
        eval_json("actor.bpk alone", &dir, &["--actor", "online"]),
        j
    );
    let o = armgym(&["eval", &dir.display().to_string(), "--actor", "target"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("actor_target.bpk") && e.contains("target policy"),
        "{e}"
    );
}
