//! End-to-end tests of the `armgym` binary: the CSV contract of `fk` and `ik`, exit code 2 with
//! file and line for malformed input, and the quick kinematics benchmark.

mod common;

use common::{armgym, ok_stdout as stdout, path_str, robot_file, robots, temp_dir, THESIS_LABELS};

use armgym_kinematics::{fk, jacobian, load_robot, quaternion_wxyz, singularity, Robot};
use std::path::{Path, PathBuf};
use std::process::Output;

fn robot(name: &str) -> Robot {
    match load_robot(&robot_file(name)) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    p
}

/// Parses CSV output: header fields and rows of floats.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_else(|| panic!("no header in {text:?}"))
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|f| {
                    f.parse()
                        .unwrap_or_else(|_| panic!("bad number {f:?} in {l:?}"))
                })
                .collect()
        })
        .collect();
    (header, rows)
}

fn joint_csv(qs: &[Vec<f64>]) -> String {
    let n = qs[0].len();
    let mut s = (1..=n)
        .map(|i| format!("q{i}"))
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for q in qs {
        s.push_str(
            &q.iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        s.push('\n');
    }
    s
}

/// Expects exit code 2 and a message naming `file` and `line N`.
fn assert_input_error(o: &Output, file: &Path, line: usize) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(path_str(file)), "no file name in: {err}");
    assert!(
        err.contains(&format!("line {line}")),
        "no line {line} in: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn fk_of_ur3_homes_matches_the_library() {
    let r = robot("ur3");
    let names = ["nominal", "e1", "e2"];
    let qs: Vec<Vec<f64>> = names
        .iter()
        .map(|n| match r.home(n) {
            Some(q) => q.to_vec(),
            None => panic!("no home {n}"),
        })
        .collect();
    let dir = temp_dir("fk-home");
    let input = write(&dir, "q.csv", &joint_csv(&qs));
    let out = stdout(&armgym(&[
        "fk",
        path_str(&robot_file("ur3")),
        "--input",
        path_str(&input),
    ]));
    let (header, rows) = parse_csv(&out);
    assert_eq!(header, ["x", "y", "z", "qw", "qx", "qy", "qz"]);
    assert_eq!(rows.len(), qs.len());
    for (q, row) in qs.iter().zip(&rows) {
        let pose = fk(&r, q).unwrap_or_else(|e| panic!("{e}"));
        let t = pose.translation.vector;
        let quat = quaternion_wxyz(&pose);
        // Full precision output: bit-identical to the library.
        assert_eq!(
            row,
            &vec![t.x, t.y, t.z, quat[0], quat[1], quat[2], quat[3]]
        );
        assert!(row[3] >= 0.0);
        let norm: f64 = row[3..].iter().map(|v| v * v).sum();
        assert!((norm - 1.0).abs() < 1e-15);
    }
}

#[test]
fn fk_output_has_header_and_one_row_per_input_row() {
    let r = robot("irb14000_left");
    let qs: Vec<Vec<f64>> = (0..25)
        .map(|k| {
            r.joints()
                .iter()
                .enumerate()
                .map(|(i, j)| {
                    let f = ((k * 7 + i * 3) % 11) as f64 / 10.0;
                    j.limits[0] + f * (j.limits[1] - j.limits[0])
                })
                .collect()
        })
        .collect();
    let dir = temp_dir("fk-rows");
    // Trailing blank lines and CRLF are accepted.
    let text = joint_csv(&qs).replace('\n', "\r\n") + "\n\n";
    let input = write(&dir, "q.csv", &text);
    let out = stdout(&armgym(&[
        "fk",
        path_str(&robot_file("irb14000_left")),
        "--input",
        path_str(&input),
    ]));
    assert!(out.starts_with("x,y,z,qw,qx,qy,qz\n"));
    let (_, rows) = parse_csv(&out);
    assert_eq!(rows.len(), 25);
    assert!(rows.iter().all(|r| r.len() == 7));
}

/// fk → ik from a nearby start → fk again reproduces the target to 1e-12.
fn ik_round_trip(name: &str, extra: &[&str]) {
    let r = robot(name);
    // Deterministic goals spread over the joint ranges, keeping only well-conditioned ones:
    // near a singularity (e.g. the UR3's stretched elbow) LM converges linearly and 100
    // iterations may not reach machine precision, which is not what this test is about.
    let goals: Vec<Vec<f64>> = (0..40)
        .map(|k| {
            r.joints()
                .iter()
                .enumerate()
                .map(|(i, j)| {
                    let f = 0.2 + 0.6 * ((k * 5 + i * 7) % 13) as f64 / 12.0;
                    j.limits[0] + f * (j.limits[1] - j.limits[0])
                })
                .collect::<Vec<f64>>()
        })
        .filter(|q| jacobian(&r, q).is_ok_and(|j| singularity(&r, &j).min_singular_value > 0.02))
        .take(12)
        .collect();
    assert!(goals.len() >= 6, "{name}: too few well-conditioned goals");
    let starts: Vec<Vec<f64>> = goals
        .iter()
        .enumerate()
        .map(|(k, g)| {
            g.iter()
                .zip(r.joints())
                .enumerate()
                .map(|(i, (v, j))| {
                    let span = j.limits[1] - j.limits[0];
                    let sign = if (k + i) % 2 == 0 { 1.0 } else { -1.0 };
                    v + sign * 0.02 * span.min(2.0)
                })
                .collect()
        })
        .collect();
    let dir = temp_dir(&format!("ik-{name}"));
    let rf = robot_file(name);
    let goal_csv = write(&dir, "goal.csv", &joint_csv(&goals));
    let start_csv = write(&dir, "start.csv", &joint_csv(&starts));
    let poses = stdout(&armgym(&[
        "fk",
        path_str(&rf),
        "--input",
        path_str(&goal_csv),
    ]));
    let poses_csv = write(&dir, "poses.csv", &poses);
    let mut args = vec![
        "ik",
        path_str(&rf),
        "--input",
        path_str(&poses_csv),
        "--start",
        path_str(&start_csv),
    ];
    args.extend_from_slice(extra);
    let sol = stdout(&armgym(&args));
    let (header, rows) = parse_csv(&sol);
    let mut expected = vec!["ok".to_string(), "iterations".into(), "error".into()];
    expected.extend((1..=r.dof()).map(|i| format!("q{i}")));
    assert_eq!(header, expected);
    assert_eq!(rows.len(), goals.len());
    for row in &rows {
        assert_eq!(row[0], 1.0, "not converged: {row:?}");
        assert!(row[1] >= 1.0 && row[1] <= 100.0);
        assert!(row[2] < 1e-24, "E = {}", row[2]);
    }
    let solved: Vec<Vec<f64>> = rows.iter().map(|r| r[3..].to_vec()).collect();
    let solved_csv = write(&dir, "solved.csv", &joint_csv(&solved));
    let again = stdout(&armgym(&[
        "fk",
        path_str(&rf),
        "--input",
        path_str(&solved_csv),
    ]));
    let (_, want) = parse_csv(&poses);
    let (_, got) = parse_csv(&again);
    for (w, g) in want.iter().zip(&got) {
        for k in 0..7 {
            assert!((w[k] - g[k]).abs() < 1e-12, "{name}: {w:?} vs {g:?}");
        }
    }
}

#[test]
fn ik_round_trips_lm() {
    for name in ["ur3", "irb120_linear", "irb14000_right", "epson_ls3"] {
        ik_round_trip(name, &[]);
    }
}

#[test]
fn ik_round_trips_other_methods_and_flags() {
    ik_round_trip("irb120", &["--method", "nr", "--tolerance", "1e-28"]);
    ik_round_trip("irb120", &["--method", "gn", "--waypoints", "3"]);
}

#[test]
fn ik_single_start_row_chain_and_position_only() {
    let r = robot("ur3");
    let Some(home) = r.home("e1") else {
        panic!("no e1")
    };
    let pose = fk(&r, home).unwrap_or_else(|e| panic!("{e}"));
    let t = pose.translation.vector;
    let q = quaternion_wxyz(&pose);
    let dir = temp_dir("ik-single");
    let mut poses = String::from("x,y,z,qw,qx,qy,qz\n");
    for k in 0..5 {
        let dz = 0.005 * k as f64;
        // A non-unit quaternion (scaled by 2) is normalised, not rejected.
        poses.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            t.x,
            t.y,
            t.z + dz,
            2.0 * q[0],
            2.0 * q[1],
            2.0 * q[2],
            2.0 * q[3]
        ));
    }
    let poses = write(&dir, "poses.csv", &poses);
    let start = write(&dir, "start.csv", &joint_csv(&[home.to_vec()]));
    let rf = robot_file("ur3");
    let base = [
        "ik",
        path_str(&rf),
        "--input",
        path_str(&poses),
        "--start",
        path_str(&start),
    ];
    for extra in [
        &[][..],
        &["--chain"],
        &["--position-only", "--method", "jt"],
    ] {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        if extra.contains(&"jt") {
            // The Jacobian transpose converges linearly: give it room and a looser tolerance.
            args.extend_from_slice(&["--max-iterations", "5000", "--tolerance", "1e-20"]);
        }
        let (_, rows) = parse_csv(&stdout(&armgym(&args)));
        assert_eq!(rows.len(), 5, "{extra:?}");
        assert!(rows.iter().all(|r| r[0] == 1.0), "{extra:?}: {rows:?}");
        // The first pose is the start's own pose: nothing to do.
        assert_eq!(rows[0][1], 0.0);
    }
}

#[test]
fn malformed_csv_is_exit_2_with_file_and_line() {
    let dir = temp_dir("bad-csv");
    let rf = robot_file("ur3");
    let fk_with = |name: &str, text: &str| {
        let p = write(&dir, name, text);
        let o = armgym(&["fk", path_str(&rf), "--input", path_str(&p)]);
        (p, o)
    };
    let (p, o) = fk_with("header.csv", "a,b,c,d,e,f\n0,0,0,0,0,0\n");
    assert_input_error(&o, &p, 1);
    let (p, o) = fk_with(
        "number.csv",
        "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0,0,x1,0,0,0\n",
    );
    assert_input_error(&o, &p, 3);
    assert!(String::from_utf8_lossy(&o.stderr).contains("x1"));
    let (p, o) = fk_with(
        "columns.csv",
        "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0,0,0,0,0,0\n0,0,0,0,0\n",
    );
    assert_input_error(&o, &p, 4);
    let (p, o) = fk_with("comment.csv", "q1,q2,q3,q4,q5,q6\n# a comment\n");
    assert_input_error(&o, &p, 2);
    let (p, o) = fk_with("nan.csv", "q1,q2,q3,q4,q5,q6\n0,0,0,NaN,0,0\n");
    assert_input_error(&o, &p, 2);
    let (p, o) = fk_with("empty.csv", "");
    assert_input_error(&o, &p, 1);
    // A file written for a 7-joint robot.
    let (p, o) = fk_with("joints.csv", "q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,0\n");
    assert_input_error(&o, &p, 1);
    assert!(String::from_utf8_lossy(&o.stderr).contains("6 joints"));
    // Missing file.
    let missing = dir.join("missing.csv");
    let o = armgym(&["fk", path_str(&rf), "--input", path_str(&missing)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(path_str(&missing)));
}

#[test]
fn malformed_ik_input_is_exit_2_with_file_and_line() {
    let dir = temp_dir("bad-ik");
    let rf = robot_file("ur3");
    let start = write(&dir, "start.csv", "q1,q2,q3,q4,q5,q6\n0,-1,0,-1,0,0\n");
    let ik_with = |poses: &Path, start: &Path| {
        armgym(&[
            "ik",
            path_str(&rf),
            "--input",
            path_str(poses),
            "--start",
            path_str(start),
        ])
    };
    let zero = write(
        &dir,
        "zero.csv",
        "x,y,z,qw,qx,qy,qz\n0.3,0,0.3,1,0,0,0\n0.3,0,0.3,0,0,0,0\n",
    );
    assert_input_error(&ik_with(&zero, &start), &zero, 3);
    let header = write(&dir, "hdr.csv", "x,y,z,qx,qy,qz,qw\n0.3,0,0.3,0,0,0,1\n");
    assert_input_error(&ik_with(&header, &header_start(&dir)), &header, 1);
    let good = write(
        &dir,
        "good.csv",
        "x,y,z,qw,qx,qy,qz\n0.3,0,0.3,1,0,0,0\n0.3,0,0.3,1,0,0,0\n0.3,0,0.3,1,0,0,0\n",
    );
    let two = write(
        &dir,
        "two.csv",
        "q1,q2,q3,q4,q5,q6\n0,-1,0,-1,0,0\n0,-1,0,-1,0,0\n",
    );
    let o = ik_with(&good, &two);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(path_str(&two)));
    let outside = write(&dir, "outside.csv", "q1,q2,q3,q4,q5,q6\n0,-1,0,-1,0,4\n");
    assert_input_error(&ik_with(&good, &outside), &outside, 2);
    let o = armgym(&[
        "ik",
        path_str(&rf),
        "--input",
        path_str(&good),
        "--start",
        path_str(&start),
        "--method",
        "foo",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

fn header_start(dir: &Path) -> PathBuf {
    write(dir, "hstart.csv", "q1,q2,q3,q4,q5,q6\n0,-1,0,-1,0,0\n")
}

#[test]
fn bad_robot_file_is_exit_2_with_file_and_line() {
    let dir = temp_dir("bad-robot");
    let q = write(&dir, "q.csv", "q1\n0\n");
    let syntax = write(
        &dir,
        "syntax.toml",
        "name = \"x\"\nsource = \"y\"\nconvention = standard\n",
    );
    let o = armgym(&["fk", path_str(&syntax), "--input", path_str(&q)]);
    assert_input_error(&o, &syntax, 3);
    let unknown = write(
        &dir,
        "unknown.toml",
        "name = \"x\"\nsource = \"y\"\nconvention = \"standard\"\nwheels = 4\n[[joints]]\n\
         kind = \"revolute\"\ntheta = 0.0\na = 0.0\nd = 0.1\nalpha = 0.0\nlimits = [-1.0, 1.0]\n",
    );
    let o = armgym(&["fk", path_str(&unknown), "--input", path_str(&q)]);
    assert_input_error(&o, &unknown, 4);
    let missing = dir.join("missing.toml");
    let o = armgym(&["fk", path_str(&missing), "--input", path_str(&q)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(path_str(&missing)));
}

#[test]
fn quick_kinematics_bench_writes_the_report() {
    let dir = temp_dir("bench");
    let out = dir.join("sub").join("k.md");
    let o = armgym(&[
        "bench",
        "kinematics",
        "--quick",
        "--robots-dir",
        path_str(&robots()),
        "--out",
        path_str(&out),
    ]);
    let printed = stdout(&o);
    let md = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    assert_eq!(printed, md);
    for figure in [
        "13.32", "5.66", "17.78", "3.38", // Table 5.1
        "4.0e-16", "2.1e-5", "8.9e-32", "7.63", "10.70", // Table 5.3
    ] {
        assert!(md.contains(figure), "thesis figure {figure} missing");
    }
    for label in THESIS_LABELS {
        let rows = md
            .lines()
            .filter(|l| l.starts_with(&format!("| {label} |")))
            .count();
        // Table 5.1 (two tables), Table 5.3, and two environment-step settings.
        assert_eq!(rows, 5, "{label}");
    }
    assert!(md.contains("Single-threaded"));
    assert!(md.contains("Table 5.1") && md.contains("Table 5.3"));
    // No temporary file is left beside the report.
    let left: Vec<_> = std::fs::read_dir(out.parent().unwrap_or(&dir))
        .map(|d| d.filter_map(Result::ok).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn train_bench_accounts_for_the_run_time() {
    let dir = temp_dir("bench-train");
    let out = dir.join("train.md");
    let experiment = robots().join("../experiments/smoke_ur3_e1_td3.toml");
    let o = armgym(&[
        "bench",
        "train",
        path_str(&experiment),
        "--steps",
        "300",
        "--threads",
        "1",
        "--set",
        "agent.net_arch={ hidden = [16, 16], activation = \"relu\" }",
        "--set",
        "agent.learning_starts=100",
        "--out",
        path_str(&out),
    ]);
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON summary");
    // Training by episodes finishes the episode under way (SB3), so a little past 300.
    let steps = json["steps"].as_u64().expect("steps");
    assert!((300..400).contains(&steps), "{steps} steps");
    let updates = json["updates"].as_u64().expect("updates");
    assert!(updates > 0 && updates < steps, "{updates} updates");
    let s = &json["seconds"];
    let part = |k: &str| s[k].as_f64().unwrap_or_else(|| panic!("seconds.{k}"));
    let u = &s["update"];
    let update_parts: f64 = ["targets_s", "critic_s", "actor_s", "polyak_s"]
        .iter()
        .map(|k| u[*k].as_f64().expect("update part"))
        .sum();
    // The parts are laps of one clock inside the update: never more than the update's time.
    assert!(update_parts > 0.0 && update_parts <= part("update_s") * (1.0 + 1e-9));
    let loop_parts = part("act_s") + part("env_s") + part("replay_add_s") + part("sample_s");
    assert!(loop_parts + part("update_s") <= part("total_s") * (1.0 + 1e-9));
    let md = std::fs::read_to_string(&out).expect("report written");
    assert!(md.contains("| update: critics (forward, backward, Adam) |"));
    assert!(md.contains("updates/s"));
}
