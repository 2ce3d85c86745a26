//! End-to-end tests of `armgym bench env` (JSON summary, Markdown report, bad input → exit 2)
//! and `armgym rollout` (CSV per episode, experiment-file errors → exit 2).

mod common;

use common::{armgym, input_error, ok_stdout, path_str as s, root, temp_dir};

const REASONS: [&str; 9] = [
    "success",
    "outside_search",
    "not_converged",
    "joint_limit",
    "numerical",
    "singular",
    "self_collision",
    "obstacle",
    "time_limit",
];

#[test]
fn bench_env_prints_json_and_writes_the_report() {
    let dir = temp_dir("bench");
    let out = dir.join("env.md");
    let o = armgym(&[
        "bench",
        "env",
        "--robot",
        "ur3",
        "--env",
        "e2",
        "--envs",
        "16",
        "--steps",
        "3000",
        "--threads",
        "2",
        "--preset",
        "fast",
        "--swept",
        "2",
        "--controller-episodes",
        "3",
        "--out",
        s(&out),
    ]);
    let text = ok_stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1, "{text}");
    let v: serde_json::Value =
        serde_json::from_str(lines[0]).unwrap_or_else(|e| panic!("{e}: {}", lines[0]));
    assert!(v["steps_per_second"].as_f64().is_some_and(|x| x > 0.0));
    assert_eq!(
        v["steps"].as_u64(),
        Some(3008),
        "rounded up to a multiple of 16"
    );
    assert_eq!(
        (v["preset"].as_str(), v["swept"].as_u64()),
        (Some("fast"), Some(2))
    );
    assert_eq!(v["threads"].as_u64(), Some(2));
    let episodes = v["episodes"].as_u64().unwrap_or(0);
    assert!(episodes > 100, "{v}");
    let rate = v["success_rate"].as_f64().unwrap_or(-1.0);
    assert!((0.0..=1.0).contains(&rate));
    let total: u64 = REASONS
        .iter()
        .map(|r| {
            v["end_reasons"][r]
                .as_u64()
                .unwrap_or_else(|| panic!("no count of {r} in {v}"))
        })
        .sum();
    assert_eq!(total, episodes);
    assert!(
        v["end_reasons"]["obstacle"].as_u64() > Some(0),
        "E2 random actions hit it"
    );
    let md = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{e}"));
    for needle in [
        "steps/s",
        "fast preset, swept 2",
        "numpy",
        "FetchReach",
        "Where a step's time goes",
        "proportional controller",
        "Epson LS3",
        "load average",
    ] {
        assert!(md.contains(needle), "report lacks {needle:?}");
    }
}

#[test]
fn bench_env_runs_the_standard_set_by_default() {
    let dir = temp_dir("suite");
    let out = dir.join("env.md");
    let o = armgym(&[
        "bench",
        "env",
        "--envs",
        "8",
        "--steps",
        "400",
        "--controller-episodes",
        "0",
        "--out",
        s(&out),
    ]);
    let text = ok_stdout(&o);
    let runs: Vec<(String, u64)> = text
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}"));
            (
                v["preset"].as_str().unwrap_or("").to_string(),
                v["swept"].as_u64().unwrap_or(99),
            )
        })
        .collect();
    let want: Vec<(String, u64)> = [("thesis", 0), ("fast", 0), ("thesis", 8), ("fast", 8)]
        .iter()
        .map(|(p, k)| (p.to_string(), *k))
        .collect();
    assert_eq!(runs, want);
    assert!(out.is_file());
}

#[test]
fn bench_env_rejects_bad_input_with_exit_2() {
    let dir = temp_dir("bad");
    let out = dir.join("env.md");
    let o = armgym(&[
        "bench",
        "env",
        "--robot",
        "ur4",
        "--steps",
        "10",
        "--out",
        s(&out),
    ]);
    input_error(&o, &["ur4.toml"]);
    let o = armgym(&[
        "bench",
        "env",
        "--env",
        "e7",
        "--steps",
        "10",
        "--out",
        s(&out),
    ]);
    input_error(&o, &["e7", "e1, e1_derived, e2, e2_derived"]);
    let o = armgym(&["bench", "env", "--envs", "0", "--out", s(&out)]);
    input_error(&o, &["--envs"]);
    assert!(!out.exists(), "no report for failed runs");
}

#[test]
fn rollout_prints_one_csv_row_per_episode() {
    let exp = root().join("experiments/e1_ur3_random.toml");
    let text = ok_stdout(&armgym(&[
        "rollout",
        s(&exp),
        "--policy",
        "p-controller",
        "--episodes",
        "6",
        "--seed",
        "3",
    ]));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("episode,return,length,success,end_reason")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k.to_string());
        let ret: f64 = r[1].parse().unwrap_or_else(|e| panic!("{e}"));
        let len: u32 = r[2].parse().unwrap_or_else(|e| panic!("{e}"));
        assert!(ret < 0.0 && (1..=100).contains(&len));
        assert_eq!((r[3], r[4]), ("1", "success"), "{r:?}");
    }
    let random = ok_stdout(&armgym(&["rollout", s(&exp), "--episodes", "4"]));
    let rows: Vec<&str> = random.lines().skip(1).collect();
    assert_eq!(rows.len(), 4);
    for r in rows {
        let reason = r.rsplit(',').next().unwrap_or("");
        assert!(REASONS.contains(&reason), "{r}");
    }
    // Seeded: the same command prints the same rows.
    assert_eq!(
        random,
        ok_stdout(&armgym(&["rollout", s(&exp), "--episodes", "4"]))
    );
}

#[test]
fn rollout_reads_only_its_sections_of_the_experiment() {
    let dir = temp_dir("rollout");
    let robot = root().join("robots/ur3.toml");
    let good = dir.join("good.toml");
    std::fs::write(
        &good,
        format!(
            "[robot]\nfile = {:?}\n[environment]\ntask = \"e2\"\n[agent]\nalgorithm = \"td3\"\n\
             [training]\nsteps = 1\n[logging]\nevery = 1\n",
            s(&robot)
        ),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let text = ok_stdout(&armgym(&["rollout", s(&good), "--episodes", "2"]));
    assert_eq!(text.lines().count(), 3);

    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        format!(
            "[robot]\nfile = {:?}\n[evaluation]\nepisodes = 3\n",
            s(&robot)
        ),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    input_error(
        &armgym(&["rollout", s(&bad)]),
        &[s(&bad), "evaluation", "line 3"],
    );

    let bad_env = dir.join("bad_env.toml");
    std::fs::write(
        &bad_env,
        format!(
            "[robot]\nfile = {:?}\n[environment]\nstep_size = -1\n",
            s(&robot)
        ),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    input_error(
        &armgym(&["rollout", s(&bad_env)]),
        &["environment.step_size"],
    );
    input_error(
        &armgym(&["rollout", s(&dir.join("missing.toml"))]),
        &["missing.toml"],
    );
}
