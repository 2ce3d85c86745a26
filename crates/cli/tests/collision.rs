//! End-to-end tests of `armgym collision reduce`, `armgym check` and `armgym bench collision`.

mod common;

use common::{armgym, path_str as s, robots, temp_dir, THESIS_LABELS};

/// `--dry-run` leaves the file byte for byte; a real run on a copy writes the pairs (keeping
/// the file's comments), and the JSON lists them with the required keys.
#[test]
fn reduce_writes_pairs_into_a_copy_and_dry_run_leaves_it() {
    let dir = temp_dir("reduce");
    let src = std::fs::read_to_string(robots().join("ur3.toml")).unwrap();
    // Drop the stored list so the reduction has something to write.
    let stripped: String = src
        .lines()
        .filter(|l| !l.starts_with("pairs = "))
        .collect::<Vec<_>>()
        .join("\n");
    let file = dir.join("ur3.toml");
    std::fs::write(&file, &stripped).unwrap();

    let o = armgym(&[
        "collision",
        "reduce",
        s(&file),
        "--samples",
        "20000",
        "--seed",
        "3",
        "--dry-run",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), stripped);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["colliders", "all_pairs", "kept_pairs", "pairs"] {
        assert!(j.get(key).is_some(), "missing {key}: {j}");
    }
    assert_eq!(j["colliders"], 7);
    assert_eq!(j["all_pairs"], 21);
    assert_eq!(j["written"], false);
    // Without a stored list every candidate (j − i > 2) was in use.
    assert_eq!(j["previous_pairs"].as_array().unwrap().len(), 10);

    let o = armgym(&[
        "collision",
        "reduce",
        s(&file),
        "--samples",
        "20000",
        "--seed",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let pairs = j["pairs"].clone();
    assert_eq!(j["kept_pairs"], pairs.as_array().unwrap().len());
    let written = std::fs::read_to_string(&file).unwrap();
    assert!(written.contains("# Collision model"), "comments kept");
    let doc: toml::Table = toml::from_str(&written).unwrap();
    let stored: Vec<[i64; 2]> = doc["collision"]["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_integer().unwrap(), p[1].as_integer().unwrap()])
        .collect();
    let want: Vec<[i64; 2]> = serde_json::from_value(pairs).unwrap();
    assert_eq!(stored, want);
    // The thesis's UR3 list (THESIS_CODE.md §4.4) is found again.
    assert_eq!(
        want,
        vec![
            [0, 3],
            [0, 4],
            [0, 5],
            [0, 6],
            [1, 6],
            [2, 5],
            [2, 6],
            [3, 6]
        ]
    );
    // The rewritten file loads (the check command reads it).
    let q = dir.join("q.csv");
    std::fs::write(
        &q,
        "q1,q2,q3,q4,q5,q6\n0,-1.5707963267948966,0,-1.5707963267948966,0,0\n",
    )
    .unwrap();
    let o = armgym(&["check", s(&file), "--input", s(&q)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `check` flags: home free; elbow folded back self-colliding (and singular: q3 = π is the
/// elbow singularity); wrist straight singular; a
/// sphere at the end effector an obstacle hit.
#[test]
fn check_flags_per_configuration() {
    let dir = temp_dir("check");
    let q = dir.join("q.csv");
    let e1 = "-1.2432795330716289,-1.7153113341892792,-1.572623162922959,-1.4246229075452692,1.567835201185963,0.3321300480021389";
    let folded = "-1.2432795330716289,-1.7153113341892792,3.141592653589793,-1.4246229075452692,1.567835201185963,0.3321300480021389";
    let wrist = "-1.2432795330716289,-1.7153113341892792,-1.572623162922959,-1.4246229075452692,0,0.3321300480021389";
    std::fs::write(&q, format!("q1,q2,q3,q4,q5,q6\n{e1}\n{folded}\n{wrist}\n")).unwrap();
    let o = armgym(&["check", s(&robots().join("ur3.toml")), "--input", s(&q)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        "self_collision,obstacle,singular\n0,0,0\n1,0,1\n0,0,1\n"
    );
    // An obstacle at the e1 end effector (fk via the fk command).
    let fk = armgym(&["fk", s(&robots().join("ur3.toml")), "--input", s(&q)]);
    let text = String::from_utf8(fk.stdout).unwrap();
    let p: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .take(3)
        .map(|v| v.parse().unwrap())
        .collect();
    let obs = dir.join("obs.toml");
    std::fs::write(
        &obs,
        format!(
            "[[obstacles]]\nkind = \"sphere\"\ncenter = [{}, {}, {}]\nradius = 0.02\n",
            p[0], p[1], p[2]
        ),
    )
    .unwrap();
    let o = armgym(&[
        "check",
        s(&robots().join("ur3.toml")),
        "--input",
        s(&q),
        "--obstacles",
        s(&obs),
    ]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out.lines().nth(1), Some("0,1,0"), "{out}");
    // A bad obstacle file is exit 2 naming it.
    std::fs::write(&obs, "[[obstacles]]\nkind = \"cone\"\n").unwrap();
    let o = armgym(&[
        "check",
        s(&robots().join("ur3.toml")),
        "--input",
        s(&q),
        "--obstacles",
        s(&obs),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("obs.toml"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quick_collision_bench_writes_the_report() {
    let dir = temp_dir("bench-col");
    let out = dir.join("collision.md");
    let o = armgym(&["bench", "collision", "--quick", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("Table 5.2"));
    for label in THESIS_LABELS {
        assert!(text.contains(&format!("| {label} |")), "{label}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without `--out` a bench prints its report and writes no file (it used to overwrite the
/// committed report by default).
#[test]
fn a_bench_without_out_prints_and_writes_nothing() {
    let dir = temp_dir("bench-no-out");
    let o = common::command()
        .args([
            "bench",
            "collision",
            "--quick",
            "--robots-dir",
            s(&robots()),
        ])
        .current_dir(&dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run armgym: {e}"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Table 5.2"));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
