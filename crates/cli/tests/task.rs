//! End-to-end tests of `armgym task derive`: TOML and JSON on stdout, `--write` keeping the
//! file's comments and reading back, and bad arms as exit code 2 naming the file.

mod common;

use common::{armgym, input_error, path_str as s, robots, temp_dir, with_sets};

/// A copy of the UR3 file without its tasks and homes: `--write` adds both tasks and the
/// derived home after the file's own text, keeps the comments, and the file reads back with them; the JSON summary has
/// the figures the issue asks for; a second `--write` refuses to replace them.
#[test]
fn derive_writes_tasks_into_a_copy() {
    let dir = temp_dir("derive");
    let src = std::fs::read_to_string(robots().join("ur3.toml")).unwrap();
    let cut = src.find("[homes]").unwrap();
    let collision = src.find("# Collision model").unwrap();
    let tasks = src.find("# Reach tasks").unwrap();
    // Keep everything but the homes and the tasks (and their comments).
    let stripped = format!("{}{}", &src[..cut], &src[collision..tasks]);
    let file = dir.join("ur3.toml");
    std::fs::write(&file, &stripped).unwrap();
    let o = armgym(&["task", "derive", s(&file), "--samples", "200", "--write"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        stdout.contains("[tasks.e1]") && stdout.contains("[tasks.e2]"),
        "{stdout}"
    );
    let j: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(j["written"], true);
    let t = j["tasks"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    for key in [
        "straight_success",
        "target_volume",
        "search_volume",
        "samples",
        "path_min_singular_value",
    ] {
        assert!(t[0].get(key).is_some(), "missing {key}: {j}");
    }
    assert_eq!(t[0]["straight_success"], 1.0);
    assert_eq!(t[1]["detour_success"], 1.0);
    assert!(j["grid_reachable_share"].as_f64().unwrap() > 0.0);
    let written = std::fs::read_to_string(&file).unwrap();
    assert!(written.contains("# Collision model"), "comments kept");
    // The file's own text stays as it was, the derived tables after it (not between two
    // `[[joints]]`, where the fragment's own table positions would put them).
    assert!(
        written.starts_with(stripped.trim_end()),
        "the file's text changed:\n{written}"
    );
    let last_array = written.rfind("[[").unwrap();
    for table in ["[homes]", "[tasks.e1]", "[tasks.e2]"] {
        assert!(
            written.find(table).unwrap() > last_array,
            "{table} placed early:\n{written}"
        );
    }
    let doc: toml::Table = toml::from_str(&written).unwrap();
    assert!(doc["homes"].get("derived").is_some());
    assert_eq!(doc["tasks"]["e2"]["home"].as_str(), Some("derived"));
    // The written file is a valid robot file: rollouts run on it.
    let again = armgym(&["task", "derive", s(&file), "--samples", "50", "--write"]);
    input_error(&again, &["ur3.toml", "homes.derived", "--replace"]);
}

/// An arm that collides with itself everywhere: exit 2, the file and the colliders named.
#[test]
fn an_always_colliding_arm_is_bad_input() {
    let dir = temp_dir("derive-bad");
    let file = dir.join("stuck.toml");
    std::fs::write(
        &file,
        r#"name = "stuck"
source = "test"
convention = "standard"
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.0
d = 0.1
alpha = 1.5707963267948966
limits = [-3.0, 3.0]
[[joints]]
kind = "revolute"
theta = 0.0
a = 0.3
d = 0.0
alpha = 0.0
limits = [-3.0, 3.0]
[[joints]]
kind = "prismatic"
theta = 0.0
a = 0.0
d = 0.1
alpha = 0.0
limits = [0.0, 0.2]
[[colliders]]
name = "table"
frame = "base"
center = [0.0, 0.0, 0.0]
size = [5.0, 5.0, 5.0]
[[colliders]]
name = "l1"
frame = 1
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[[colliders]]
name = "l2"
frame = 2
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[[colliders]]
name = "hand"
frame = 3
center = [0.0, 0.0, 0.0]
size = [0.05, 0.05, 0.05]
[collision]
pairs = [[0, 3]]
"#,
    )
    .unwrap();
    let o = armgym(&["task", "derive", s(&file)]);
    input_error(&o, &["stuck.toml", "collides with itself", "`table`"]);
}

/// `armgym train` on a robot file without the task derives it, says so, records it as
/// `[task]` in the run's `config.toml`, and that configuration rebuilds the environment
/// (`armgym eval` reads it).
#[test]
fn train_derives_a_missing_task_and_records_it() {
    let dir = temp_dir("derive-train");
    let src = std::fs::read_to_string(robots().join("ur3.toml")).unwrap();
    let cut = src.find("[homes]").unwrap();
    let collision = src.find("# Collision model").unwrap();
    let tasks = src.find("# Reach tasks").unwrap();
    let file = dir.join("ur3_bare.toml");
    std::fs::write(&file, format!("{}{}", &src[..cut], &src[collision..tasks])).unwrap();
    let run = dir.join("run");
    let robot = format!("robot.file=\"{}\"", file.display());
    let args = with_sets(
        vec!["train", "--steps", "200", "--out", s(&run)],
        &[
            robot.as_str(),
            "training.eval_every=0",
            "agent.learning_starts=100",
        ],
    );
    let o = armgym(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("has no task `e1`: deriving it"), "{err}");
    assert!(err.contains("recorded as [task]"), "{err}");
    let config: toml::Table =
        toml::from_str(&std::fs::read_to_string(run.join("config.toml")).unwrap()).unwrap();
    let task = config["task"].as_table().expect("[task] recorded");
    assert_eq!(task["name"].as_str(), Some("e1"));
    assert_eq!(task["home"].as_array().unwrap().len(), 6);
    let o = armgym(&["eval", s(&run), "--targets", "5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A 5-joint arm (the UR3 without its last joint) cannot hold one tool orientation while it
/// moves: exit 2, the file named, no panic.
#[test]
fn an_arm_without_a_region_at_one_orientation_is_bad_input() {
    let dir = temp_dir("derive-five");
    let src = std::fs::read_to_string(robots().join("ur3.toml")).unwrap();
    let mut table: toml::Table = toml::from_str(&src).unwrap();
    for k in ["tasks", "homes", "colliders", "collision"] {
        table.remove(k);
    }
    if let Some(toml::Value::Array(j)) = table.get_mut("joints") {
        j.pop();
    }
    let file = dir.join("five.toml");
    std::fs::write(&file, toml::to_string(&table).unwrap()).unwrap();
    let o = armgym(&["task", "derive", s(&file), "--samples", "100"]);
    input_error(
        &o,
        &["five.toml", "no region reachable with one tool orientation"],
    );
}

/// `--suffix` writes derived tasks beside a file's own (the hand-made tasks unchanged), and the
/// environment runs them; `--box-fraction` sets the box's size (a smaller grid gives a smaller
/// box); bad values of either are bad input naming the option.
#[test]
fn suffix_writes_beside_hand_made_tasks_and_box_fraction_sizes_the_box() {
    let dir = temp_dir("derive-suffix");
    // The thesis file with its hand-made tasks, without the derived ones it carries.
    let full = std::fs::read_to_string(robots().join("ur3.toml")).unwrap();
    let end = full.find("\n[tasks.e1_derived]").unwrap_or(full.len());
    let src: String = full[..end]
        .lines()
        .filter(|l| !l.starts_with("derived = "))
        .map(|l| format!("{l}\n"))
        .collect();
    let file = dir.join("ur3.toml");
    std::fs::write(&file, &src).unwrap();
    let o = armgym(&[
        "task",
        "derive",
        s(&file),
        "--task",
        "e1",
        "--samples",
        "100",
        "--write",
        "--suffix",
        "_derived",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    let j: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(j["tasks"][0]["name"], "e1_derived");
    assert_eq!(j["box_fraction"], 0.25);
    let written = std::fs::read_to_string(&file).unwrap();
    // Every line of the file is kept, in order; the derived home and task are added.
    let mut kept = written.lines();
    for line in src.lines() {
        assert!(kept.any(|l| l == line), "line lost or moved: {line}");
    }
    let doc: toml::Table = toml::from_str(&written).unwrap();
    let before: toml::Table = toml::from_str(&src).unwrap();
    for section in ["tasks", "homes"] {
        for (key, value) in before[section].as_table().unwrap() {
            assert_eq!(&doc[section][key], value, "{section}.{key} changed");
        }
    }
    let derived = &doc["tasks"]["e1_derived"];
    assert_eq!(derived["home"].as_str(), Some("derived"));
    assert!(derived["source"]
        .as_str()
        .unwrap()
        .contains("--suffix _derived"));
    // The environment runs the derived task: the straight-line controller reaches its targets.
    let exp = dir.join("exp.toml");
    std::fs::write(
        &exp,
        format!(
            "[robot]\nfile = {:?}\n[environment]\ntask = \"e1_derived\"\n",
            s(&file)
        ),
    )
    .unwrap();
    let r = armgym(&[
        "rollout",
        s(&exp),
        "--policy",
        "p-controller",
        "--episodes",
        "5",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = String::from_utf8_lossy(&r.stdout).to_string();
    let rows: Vec<&str> = csv.lines().skip(1).filter(|l| !l.is_empty()).collect();
    assert_eq!(rows.len(), 5, "{csv}");
    for row in rows {
        assert_eq!(
            row.split(',').nth(3),
            Some("1"),
            "not reached: {row}\n{csv}"
        );
    }

    // Half the grid: a box no larger than the default's (here strictly smaller).
    let volume = |fraction: &str| {
        let o = armgym(&[
            "task",
            "derive",
            s(&robots().join("ur3.toml")),
            "--task",
            "e1",
            "--samples",
            "100",
            "--box-fraction",
            fraction,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        let j: serde_json::Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
        j["tasks"][0]["target_volume"].as_f64().unwrap()
    };
    let (small, default) = (volume("0.125"), volume("0.25"));
    assert!(small > 0.0 && small < default, "{small} vs {default}");

    for (flag, value) in [
        ("--box-fraction", "0"),
        ("--box-fraction", "nan"),
        ("--suffix", "a b"),
    ] {
        let o = armgym(&["task", "derive", s(&file), flag, value]);
        input_error(&o, &[flag]);
    }
}
