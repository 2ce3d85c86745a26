//! `armgym sweep` and `armgym report` end to end on the CI-sized smoke sweep
//! (sweeps/smoke.toml: 4 runs of 400 steps): a sweep killed with SIGKILL at several moments
//! and rerun completes every run exactly once with the results of an uninterrupted sweep;
//! damaged run directories are resumed or restarted and never reported; bad sweep files exit
//! with code 2 naming the file and the key.

mod common;

use common::{has_checkpoint, root, SUMMARY_KEYS};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime};

fn base(name: &str) -> PathBuf {
    let b = std::env::temp_dir().join(format!("armgym-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&b);
    std::fs::create_dir_all(&b).unwrap();
    b
}

/// sweeps/smoke.toml with its experiment path made absolute and its output in `out`, with
/// `edit` applied to the text; written into `dir`.
fn smoke_file(dir: &Path, out: &Path, edit: &dyn Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(root().join("sweeps/smoke.toml")).unwrap();
    let exp = root().join("experiments/smoke_ur3_e1_td3.toml");
    let text = text
        .replace(
            "\"../experiments/smoke_ur3_e1_td3.toml\"",
            &format!("{:?}", exp.display().to_string()),
        )
        .replace(
            "out = \"../results/sweeps/smoke\"",
            &format!("out = {:?}", out.display().to_string()),
        );
    assert!(
        text.contains(&out.display().to_string()),
        "smoke.toml's out line moved"
    );
    let file = dir.join(format!(
        "smoke-{}.toml",
        out.file_name().unwrap().to_string_lossy()
    ));
    std::fs::write(&file, edit(text)).unwrap();
    file
}

/// A condition on a run directory.
type Condition = dyn Fn(&Path) -> bool;
/// An edit of a sweep file's text.
type Edit = dyn Fn(String) -> String;

fn armgym() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_armgym"));
    c.current_dir(root());
    c
}

fn sweep(file: &Path, extra: &[&str]) -> Output {
    armgym()
        .arg("sweep")
        .arg(file)
        .args(extra)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Run directories (with a summary or not) under a sweep's output: `…/seed<S>`.
fn run_dirs(out: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for exp in std::fs::read_dir(out).into_iter().flatten().flatten() {
        for var in std::fs::read_dir(exp.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            for s in std::fs::read_dir(var.path())
                .into_iter()
                .flatten()
                .flatten()
            {
                if s.path().is_dir() && s.file_name().to_string_lossy().starts_with("seed") {
                    v.push(s.path());
                }
            }
        }
    }
    v.sort();
    v
}

/// progress.csv without its wall-clock columns (time/fps, time/time_elapsed).
fn progress(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("progress.csv"))
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 11, "a whole row: {l}");
            [&f[..2], &f[4..]].concat().join(",")
        })
        .collect()
}

/// A prediction file's JSON without its run_dir.
fn prediction(dir: &Path, file: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let mut v: serde_json::Value = serde_json::Deserializer::from_str(&text)
        .into_iter()
        .next()
        .unwrap()
        .unwrap();
    v.as_object_mut().unwrap().remove("run_dir");
    v
}

/// A file's modification time.
fn modified(p: &Path) -> SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The same results: logs (but for wall times), summaries' counts, both prediction tests.
fn assert_same_run(a: &Path, b: &Path) {
    assert_eq!(progress(a), progress(b), "progress.csv of {}", b.display());
    for f in ["eval_prediction.txt", "eval_prediction_target.txt"] {
        assert_eq!(prediction(a, f), prediction(b, f), "{f} of {}", b.display());
    }
    let (s, t) = (summary(a), summary(b));
    for key in SUMMARY_KEYS {
        assert_eq!(s[key], t[key], "summary {key} of {}", b.display());
    }
}

fn any(out: &Path, f: &dyn Fn(&Path) -> bool) -> bool {
    run_dirs(out).iter().any(|d| f(d))
}

/// Processes whose command line names `dir` (children an interrupted sweep left behind).
#[cfg(target_os = "linux")]
fn processes_in(dir: &Path) -> usize {
    let needle = dir.display().to_string();
    std::fs::read_dir("/proc")
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| {
            std::fs::read(e.path().join("cmdline"))
                .map(|c| String::from_utf8_lossy(&c).contains(&needle))
                .unwrap_or(false)
        })
        .count()
}

#[test]
fn a_sweep_killed_at_several_moments_completes_each_run_once_as_the_uninterrupted_one() {
    let b = base("kill");
    let whole = b.join("whole");
    let file_whole = smoke_file(&b, &whole, &|t| t);
    let o = sweep(&file_whole, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("4 completed, 0 already done, 0 failed"),
        "{}",
        text(&o)
    );
    let whole_runs = run_dirs(&whole);
    assert_eq!(whole_runs.len(), 4);

    let cut = b.join("cut");
    let file_cut = smoke_file(&b, &cut, &|t| t);
    // Kill points: at once (children starting), after a first checkpoint, after a first run
    // has trained (between training and its prediction test), after a first run is done.
    let moments: [(&str, &Condition); 4] = [
        ("start", &|_| true),
        ("checkpoint", &|d| has_checkpoint(d)),
        ("trained", &|d| d.join("summary.json").is_file()),
        ("done", &|d| d.join("eval_prediction_target.txt").is_file()),
    ];
    let mut kills = 0;
    for (name, cond) in moments {
        let mut child = armgym()
            .arg("sweep")
            .arg(&file_cut)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while !any(&cut, cond) && t0.elapsed() < Duration::from_secs(120) {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        if name == "start" {
            std::thread::sleep(Duration::from_millis(300));
        }
        let finished = child.try_wait().unwrap().is_some();
        child.kill().ok(); // SIGKILL
        child.wait().unwrap();
        if !finished {
            kills += 1;
        }
        // The children die with the sweep (no orphan keeps writing a run directory).
        #[cfg(target_os = "linux")]
        {
            let t = Instant::now();
            while processes_in(&cut) > 0 && t.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(50));
            }
            assert_eq!(
                processes_in(&cut),
                0,
                "children left after the kill at {name}"
            );
        }
        eprintln!(
            "killed at {name} after {:.1} s (finished before: {finished})",
            t0.elapsed().as_secs_f64()
        );
    }
    assert!(
        kills >= 2,
        "only {kills} sweeps were killed before they finished"
    );
    let o = sweep(&file_cut, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let cut_runs = run_dirs(&cut);
    assert_eq!(cut_runs.len(), 4);
    for (a, c) in whole_runs.iter().zip(&cut_runs) {
        assert_eq!(
            a.strip_prefix(&whole).unwrap(),
            c.strip_prefix(&cut).unwrap()
        );
        assert_same_run(a, c);
    }
    // Exactly once: a rerun finds everything done and touches nothing.
    let stamp = |d: &Path| -> SystemTime {
        std::fs::metadata(d.join("summary.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before: Vec<SystemTime> = cut_runs.iter().map(|d| stamp(d)).collect();
    let o = sweep(&file_cut, &[]);
    assert!(
        text(&o).contains("0 completed, 4 already done, 0 failed"),
        "{}",
        text(&o)
    );
    assert!(
        !text(&o).contains("children"),
        "a rerun started children: {}",
        text(&o)
    );
    let after: Vec<SystemTime> = cut_runs.iter().map(|d| stamp(d)).collect();
    assert_eq!(before, after);
    let st = sweep(&file_cut, &["--status"]);
    assert!(text(&st).contains("4 runs: done 4"), "{}", text(&st));

    // The report: two groups (the two learning rates) of two seeds each; the IQM of two
    // values is their mean.
    let rep = b.join("report");
    let o = armgym()
        .args([
            "report",
            &cut.display().to_string(),
            "--out",
            &rep.display().to_string(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(rep.join("report.csv")).unwrap();
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    assert!(
        md.contains("## Table 5.4") && md.contains("## Table 5.8"),
        "{md}"
    );
    for (lr, runs) in [("0.0003", &cut_runs[..2]), ("0.001", &cut_runs[2..])] {
        let group = format!("smoke_ur3_e1_td3/learning_rate-{lr}");
        assert!(runs.iter().all(|r| r.to_string_lossy().contains(&group)));
        let row = csv
            .lines()
            .find(|l| {
                l.starts_with(&format!("{group},")) && l.contains(",5.4,fraction_at_criterion,")
            })
            .unwrap_or_else(|| panic!("no row for {group} in\n{csv}"));
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f[6], "2", "n of {group}");
        let mean: f64 = runs
            .iter()
            .map(|r| summary(r)["fraction_at_criterion"].as_f64().unwrap())
            .sum::<f64>()
            / 2.0;
        let iqm: f64 = f[9].parse().unwrap();
        assert!(
            (iqm - mean).abs() < 1e-12,
            "{group}: IQM {iqm} vs mean {mean}"
        );
        let thesis: f64 = f[13].parse().unwrap();
        assert!(
            (thesis - 0.9661).abs() < 1e-12,
            "thesis figure of Table 5.4 TD3: {thesis}"
        );
        assert!(rep
            .join(format!("curves/smoke_ur3_e1_td3__learning_rate-{lr}.svg"))
            .is_file());
    }
    assert!(rep.join("table_5_4.svg").is_file() && rep.join("table_5_8.svg").is_file());
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn damaged_run_directories_are_resumed_or_restarted_and_never_reported() {
    let b = base("damage");
    let one = |t: String| {
        t.replace("seeds = [0, 1]", "seeds = [0]")
            .replace("[0.001, 0.0003]", "[0.001]")
    };
    let reference = b.join("reference");
    let o = sweep(&smoke_file(&b, &reference, &one), &[]);
    assert!(o.status.success(), "{}", text(&o));
    let out = b.join("out");
    let file = smoke_file(&b, &out, &one);
    let o = sweep(&file, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let (r, d) = (run_dirs(&reference)[0].clone(), run_dirs(&out)[0].clone());
    assert_same_run(&r, &d);
    let report = |what: &str| {
        let o = armgym()
            .args(["report", &out.display().to_string()])
            .args(["--out", &b.join("rep").display().to_string()])
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(2),
            "{what}: a damaged run was reported: {}",
            text(&o)
        );
        assert!(text(&o).contains("no complete run"), "{}", text(&o));
    };
    let half = |p: &Path| {
        let t = std::fs::read(p).unwrap();
        std::fs::write(p, &t[..t.len() / 2]).unwrap();
    };

    // 1. summary.json cut in half: resumed from the final checkpoint, summary rewritten.
    half(&d.join("summary.json"));
    report("half summary");
    let o = sweep(&file, &[]);
    assert!(text(&o).contains("1 completed"), "{}", text(&o));
    assert!(text(&o).contains("resuming from"), "{}", text(&o));
    assert_same_run(&r, &d);

    // 2. A prediction file cut in half: only the prediction test runs again.
    let trained_at = modified(&d.join("summary.json"));
    half(&d.join("eval_prediction.txt"));
    report("half prediction");
    let o = sweep(&file, &[]);
    assert!(
        text(&o).contains("trained; running the prediction test"),
        "{}",
        text(&o)
    );
    assert_eq!(
        modified(&d.join("summary.json")),
        trained_at,
        "the run was trained again"
    );
    assert_same_run(&r, &d);

    // 3. No checkpoint and a half-written row in progress.csv: restarted from nothing.
    std::fs::remove_dir_all(d.join("checkpoints")).unwrap();
    std::fs::remove_file(d.join("summary.json")).unwrap();
    let mut p = std::fs::read_to_string(d.join("progress.csv")).unwrap();
    p.push_str("123,4,5");
    std::fs::write(d.join("progress.csv"), p).unwrap();
    let o = sweep(&file, &[]);
    assert!(text(&o).contains("restarting"), "{}", text(&o));
    assert_same_run(&r, &d);

    // 4. The newest checkpoint's agent files overwritten: resuming fails, the run restarts.
    std::fs::remove_file(d.join("summary.json")).unwrap();
    let mut ckpts: Vec<PathBuf> = std::fs::read_dir(d.join("checkpoints"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    ckpts.sort();
    for f in std::fs::read_dir(ckpts.last().unwrap().join("agent"))
        .unwrap()
        .flatten()
    {
        std::fs::write(f.path(), b"not a burnpack").unwrap();
    }
    let o = sweep(&file, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("restarting from nothing"), "{}", text(&o));
    assert_same_run(&r, &d);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn bad_sweep_files_exit_2_naming_the_file_and_the_key() {
    let b = base("bad");
    let out = b.join("out");
    let cases: [(&str, &Edit, &str); 6] = [
        ("unknown key", &|t| t.replace("seeds =", "seedz ="), "seedz"),
        (
            "unknown override",
            &|t| t.replace("eval_every = 0", "eval_evry = 0"),
            "eval_evry",
        ),
        (
            "bad override value",
            &|t| t.replace("log_interval = 2", "log_interval = \"often\""),
            "log_interval",
        ),
        (
            "missing experiment",
            &|t| t.replace("smoke_ur3_e1_td3.toml\"", "no_such_experiment.toml\""),
            "no_such_experiment.toml",
        ),
        (
            "grid not a list",
            &|t| t.replace("[0.001, 0.0003]", "0.001"),
            "agent.learning_rate",
        ),
        (
            "bad toml",
            &|t| t.replace("seeds = [0, 1]", "seeds = [0, 1"),
            "TOML parse error",
        ),
    ];
    for (what, edit, key) in cases {
        let file = smoke_file(&b, &out, edit);
        let o = sweep(&file, &["--dry-run"]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {t}");
        assert!(
            t.contains(&file.display().to_string()),
            "{what}: file not named: {t}"
        );
        assert!(t.contains(key), "{what}: key {key} not named: {t}");
        assert!(!t.contains("panicked"), "{what}: {t}");
        assert!(!out.exists(), "{what}: a run was started");
    }
    // A valid file's dry run lists the four runs and starts nothing.
    let file = smoke_file(&b, &out, &|t| t);
    let o = sweep(&file, &["--dry-run"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(text(&o).matches(" pending ").count(), 4, "{}", text(&o));
    let s = sweep(&file, &["--backend", "slurm", "--dry-run"]);
    assert!(s.status.success(), "{}", text(&s));
    let script = String::from_utf8_lossy(&s.stdout);
    assert!(script.contains("#SBATCH --array=0-3%2"), "{script}");
    assert!(script.contains("#SBATCH --cpus-per-task=1"), "{script}");
    assert!(
        script.contains("--run-index \"$SLURM_ARRAY_TASK_ID\""),
        "{script}"
    );
    assert!(!out.join("slurm").exists(), "--dry-run wrote the script");
    let _ = std::fs::remove_dir_all(&b);
}

/// Runs with `training.stop_at_criterion` end at their criterion (here 0: the first logged
/// row), short of the sweep's steps, and still count as done: predicted, reported, never run
/// again.
#[test]
fn runs_that_stop_at_their_criterion_are_done() {
    let b = base("stop");
    let out = b.join("out");
    let file = smoke_file(&b, &out, &|t: String| {
        t.replace(
            "log_interval = 2\n",
            "log_interval = 2\nstop_at_criterion = true\ncriterion = 0.0\n",
        )
    });
    let o = sweep(&file, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let dirs = run_dirs(&out);
    assert_eq!(dirs.len(), 4, "{dirs:?}");
    for d in &dirs {
        let s = summary(d);
        let steps = s["total_timesteps"].as_u64().unwrap();
        assert!(steps < 400, "{}: {steps} steps", d.display());
        assert_eq!(s["rows"], 1, "{}", d.display());
        assert!(d.join("eval_prediction.txt").exists(), "{}", d.display());
    }
    let again = sweep(&file, &[]);
    assert!(again.status.success(), "{}", text(&again));
    assert!(!text(&again).contains("starting"), "{}", text(&again));
    let status = sweep(&file, &["--status"]);
    // Four rows, each at the step its run stopped at.
    let st = text(&status);
    let rows: Vec<&str> = st
        .lines()
        .filter(|l| l.contains(" done ") && l.contains("/400"))
        .collect();
    assert_eq!(rows.len(), 4, "{st}");
    assert!(rows.iter().all(|l| !l.contains(" 400/400")), "{st}");
    let report = armgym()
        .args(["report"])
        .arg(&out)
        .arg("--out")
        .arg(b.join("report"))
        .output()
        .unwrap();
    assert!(report.status.success(), "{}", text(&report));
    let runs = std::fs::read_to_string(b.join("report/runs.csv")).unwrap();
    for d in &dirs {
        let d = d.display().to_string();
        assert!(
            runs.contains(&format!(",{d},")),
            "{d} not reported:\n{runs}"
        );
    }
    // Wall time to the criterion is reported, not censored: every run reached it.
    let first_times: Vec<&str> = runs
        .lines()
        .filter(|l| l.contains(",first_time,"))
        .collect();
    assert_eq!(first_times.len(), 4, "{runs}");
    assert!(first_times.iter().all(|l| l.ends_with(",false")), "{runs}");
    // A run directory written before a key existed (here: without `logging.csv`, at its
    // default) still holds this sweep's run.
    for d in &dirs {
        let c = d.join("config.toml");
        let text = std::fs::read_to_string(&c).unwrap();
        assert!(text.contains("\ncsv = true\n"), "{text}");
        std::fs::write(&c, text.replace("\ncsv = true\n", "\n")).unwrap();
    }
    let status = sweep(&file, &["--status"]);
    assert!(status.status.success(), "{}", text(&status));
    assert!(text(&status).contains("done 4"), "{}", text(&status));
}

/// A SAC run of a sweep ends with three prediction tests: the thesis's way (the trained actor
/// sampling, as SB3's `predict` default), the policy it delivers (its Polyak-averaged actor's
/// mean action), which is bit for bit what `armgym eval` gives without options, and the
/// trained actor's mean action; the report puts the first two in the prediction tables, and a
/// run without the delivered test is trained, not done. A run whose policy folder has no
/// averaged actor (trained before SAC kept one) delivers, and is reported with, its trained
/// actor's mean action.
#[test]
fn a_sac_run_is_tested_the_thesis_s_way_and_as_delivered() {
    let b = base("sac");
    let out = b.join("out");
    let exp = root().join("experiments/ur3_e1_sac.toml");
    let file = b.join("sac.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"sac\"\nexperiments = [{:?}]\nseeds = [4]\nsteps = 300\nthreads = 1\n\
             workers = 1\nout = {:?}\n\n[set.training]\neval_every = 0\ncheckpoint_every = 0\n\
             log_interval = 2\n\n[set.agent]\nbatch_size = 32\n\
             net_arch = {{ hidden = [32, 32], activation = \"relu\" }}\n\n\
             [set.environment.ik]\npreset = \"fast\"\n\n[set.logging]\ntensorboard = false\n",
            exp.display().to_string(),
            out.display().to_string()
        ),
    )
    .unwrap();
    let o = sweep(&file, &[]);
    assert!(o.status.success(), "{}", text(&o));
    let d = run_dirs(&out).pop().expect("a run directory");
    let thesis = prediction(&d, "eval_prediction.txt");
    let averaged = prediction(&d, "eval_prediction_target.txt");
    let mean = prediction(&d, "eval_prediction_deterministic.txt");
    assert_eq!(thesis["algorithm"], "SAC");
    assert_eq!(
        (&thesis["actor"], &thesis["actions"]),
        (&"online".into(), &"predict".into())
    );
    assert_eq!(
        (&averaged["actor"], &averaged["actions"]),
        (&"target".into(), &"deterministic".into())
    );
    assert_eq!(
        (&mean["actor"], &mean["actions"]),
        (&"online".into(), &"deterministic".into())
    );
    // Three policies that act differently, so the comparisons below can fail.
    for (a, b) in [(&thesis, &mean), (&averaged, &mean)] {
        assert_ne!(a["mean_reward_all"], b["mean_reward_all"], "{a}\n{b}");
    }
    // The delivered test is `armgym eval`'s default.
    let dir_s = d.display().to_string();
    let eval_default = || {
        let e = armgym()
            .args(["eval", &dir_s, "--targets", "100", "--seed", "12345"])
            .output()
            .unwrap();
        assert!(e.status.success(), "{}", text(&e));
        let mut v: serde_json::Value = serde_json::Deserializer::from_slice(&e.stdout)
            .into_iter()
            .next()
            .unwrap()
            .unwrap();
        v.as_object_mut().unwrap().remove("run_dir");
        v
    };
    assert_eq!(eval_default(), averaged);

    // The report: both policies, the delivered one named.
    let report = |delivered: &serde_json::Value, label: &str| {
        let rep = b.join("report");
        let o = armgym()
            .args(["report", &out.display().to_string()])
            .args(["--out", &rep.display().to_string()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        let runs = std::fs::read_to_string(rep.join("runs.csv")).unwrap();
        for (key, json) in [
            ("predict.position_error", &thesis),
            ("predict_delivered.position_error", delivered),
        ] {
            let row = runs
                .lines()
                .find(|l| l.contains(&format!(",{key},")))
                .unwrap_or_else(|| panic!("no {key} in\n{runs}"));
            let v: f64 = row.split(',').nth_back(1).unwrap().parse().unwrap();
            let want = json["mean_abs_position_error"].as_f64().unwrap();
            assert!((v - want).abs() < 1e-12, "{key}: {v} against {want}");
        }
        let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
        let label = format!("delivered: {label} (`predict_delivered`)");
        assert!(md.contains(&label), "no `{label}` in\n{md}");
    };
    report(&averaged, "averaged actor");

    // Without the delivered test the run is trained, not done: the next sweep runs that test
    // alone and writes the same file.
    let trained_at = modified(&d.join("summary.json"));
    std::fs::remove_file(d.join("eval_prediction_target.txt")).unwrap();
    let st = sweep(&file, &["--status"]);
    assert!(!text(&st).contains("done 1"), "{}", text(&st));
    let o = sweep(&file, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(prediction(&d, "eval_prediction_target.txt"), averaged);
    assert_eq!(
        modified(&d.join("summary.json")),
        trained_at,
        "the run was trained again"
    );
    let st = sweep(&file, &["--status"]);
    assert!(text(&st).contains("1 runs: done 1"), "{}", text(&st));

    // A run trained before SAC kept an averaged actor (no `actor_target.bpk` in its policy
    // folder or checkpoint, and so no validated delivery either): done with the mean action as
    // delivered, which `armgym eval` acts with by default and the report shows.
    std::fs::remove_file(d.join("policy/actor_target.bpk")).unwrap();
    std::fs::remove_file(d.join("policy/delivered.json")).unwrap();
    for c in std::fs::read_dir(d.join("checkpoints"))
        .into_iter()
        .flatten()
    {
        let _ = std::fs::remove_file(c.unwrap().path().join("agent/actor_target.bpk"));
    }
    std::fs::remove_file(d.join("eval_prediction_target.txt")).unwrap();
    let st = sweep(&file, &["--status"]);
    assert!(text(&st).contains("1 runs: done 1"), "{}", text(&st));
    assert_eq!(eval_default(), mean);
    report(&mean, "mean action");
    let _ = std::fs::remove_dir_all(&b);
}
