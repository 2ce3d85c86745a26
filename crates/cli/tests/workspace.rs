//! End-to-end tests of `armgym workspace`: the JSON summary, the CSV of points against it, the
//! SVG, and the Epson LS3's z range against its closed form.

mod common;

use common::{armgym, path_str, robot_file, temp_dir};

use std::path::{Path, PathBuf};

/// Runs `armgym workspace` successfully and returns its parsed JSON summary.
fn workspace(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["workspace"];
    all.extend_from_slice(args);
    let out = armgym(&all);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{all:?}: {:?}: {stderr}", out.status);
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

fn f64_of(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

fn vec3(v: &serde_json::Value, key: &str) -> [f64; 3] {
    let a = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array in {v}"));
    assert_eq!(a.len(), 3, "{key}");
    std::array::from_fn(|i| {
        a[i].as_f64()
            .unwrap_or_else(|| panic!("`{key}`[{i}] is not a number"))
    })
}

fn read_points(path: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,z"));
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|f| f.parse().unwrap_or_else(|e| panic!("{l:?}: {e}")))
                .collect();
            assert_eq!(v.len(), 3, "{l:?}");
            [v[0], v[1], v[2]]
        })
        .collect()
}

#[test]
fn epson_summary_points_and_plot() {
    const N: usize = 3_000;
    let dir = temp_dir("epson");
    let robot = robot_file("epson_ls3");
    let n = N.to_string();
    let j = workspace(&[
        path_str(&robot),
        "--samples",
        &n,
        "--seed",
        "5",
        "--out",
        path_str(&dir),
    ]);
    assert_eq!(j["robot"], "Epson LS3-B401S (SCARA)");
    assert_eq!(j["samples"], N);
    assert_eq!(j["seed"], 5);
    let (lo, hi) = (vec3(&j, "bbox_min"), vec3(&j, "bbox_max"));
    let volume = f64_of(&j, "volume_m3");
    let edge = f64_of(&j, "voxel_edge_m");
    let bbox_volume: f64 = (0..3).map(|k| hi[k] - lo[k]).product();
    assert!(edge > 0.0 && volume > 0.0, "{j}");
    // Occupancy can exceed the bounding box by at most the voxels straddling its faces.
    assert!(volume < bbox_volume * 1.5, "{j}");

    let csv = PathBuf::from(j["points_csv"].as_str().unwrap_or_else(|| panic!("{j}")));
    assert_eq!(csv, dir.join("points.csv"));
    let points = read_points(&csv);
    assert_eq!(points.len(), N);
    for p in &points {
        for k in 0..3 {
            assert!(
                lo[k] <= p[k] && p[k] <= hi[k],
                "{p:?} outside {lo:?}..{hi:?}"
            );
        }
    }
    // The bounding box is attained: it is the points' own, not a padded one.
    for k in 0..3 {
        assert!(points.iter().any(|p| p[k] == lo[k]) && points.iter().any(|p| p[k] == hi[k]));
    }

    // z = 0.1445 − d3 with d3 uniform in [0, 0.150] (the base is a rotation about z): the
    // extremes of 3 000 uniform draws lie within ~0.15·(7/3000) of the ends (P > 1 − 1e-3).
    let (z_top, z_bottom) = (0.1445, 0.1445 - 0.150);
    let slack = 0.150 * 7.0 / N as f64;
    assert!(hi[2] <= z_top + 1e-12 && hi[2] > z_top - slack, "{hi:?}");
    assert!(
        lo[2] >= z_bottom - 1e-12 && lo[2] < z_bottom + slack,
        "{lo:?}"
    );
    // ... and the quill position is uniform: about half the points in the upper half.
    let upper = points
        .iter()
        .filter(|p| p[2] > 0.5 * (z_top + z_bottom))
        .count();
    assert!((upper as f64 / N as f64 - 0.5).abs() < 0.05, "{upper}");
    // The horizontal reach is at most a1 + a2 = 0.4 m.
    for p in &points {
        assert!(p[0].hypot(p[1]) <= 0.4 + 1e-12, "{p:?}");
    }

    let svg = PathBuf::from(j["svg"].as_str().unwrap_or_else(|| panic!("{j}")));
    assert_eq!(svg, dir.join("workspace.svg"));
    let text = std::fs::read_to_string(&svg).unwrap_or_else(|e| panic!("{}: {e}", svg.display()));
    assert!(
        text.starts_with("<svg") || text.starts_with("<?xml"),
        "{}",
        &text[..80]
    );
    assert!(text.trim_end().ends_with("</svg>"));
    for label in ["x [m]", "y [m]", "z [m]", "Epson LS3-B401S (SCARA)"] {
        assert!(text.contains(label), "SVG lacks {label:?}");
    }
    // No temporary files left behind.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{e}"))
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("{e}"));
    names.sort();
    assert_eq!(names, ["points.csv", "workspace.svg"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn same_seed_same_output_other_seed_differs() {
    let robot = robot_file("ur3");
    let run = |seed: &str, tag: &str| {
        let dir = temp_dir(tag);
        let j = workspace(&[
            path_str(&robot),
            "--samples",
            "500",
            "--seed",
            seed,
            "--out",
            path_str(&dir),
        ]);
        let csv = std::fs::read_to_string(dir.join("points.csv")).unwrap_or_else(|e| panic!("{e}"));
        let _ = std::fs::remove_dir_all(&dir);
        (j["bbox_min"].clone(), j["volume_m3"].clone(), csv)
    };
    let a = run("1", "a");
    assert_eq!(a, run("1", "b"));
    let c = run("2", "c");
    assert_ne!(a.0, c.0);
    assert_ne!(a.2, c.2);
}

#[test]
fn default_out_dir_is_named_after_the_robot_file() {
    // Run in a scratch working directory so that the default path lands there.
    let cwd = temp_dir("cwd");
    let out = common::command()
        .args([
            "workspace",
            path_str(&robot_file("epson_ls3")),
            "--samples",
            "10",
        ])
        .current_dir(&cwd)
        .output()
        .unwrap_or_else(|e| panic!("cannot run armgym: {e}"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}"));
    let expected = Path::new("results/workspace/epson_ls3");
    assert_eq!(j["points_csv"], path_str(&expected.join("points.csv")));
    assert_eq!(j["seed"], 0);
    assert_eq!(
        read_points(&cwd.join(expected).join("points.csv")).len(),
        10
    );
    assert!(cwd.join(expected).join("workspace.svg").is_file());
    let _ = std::fs::remove_dir_all(&cwd);
}

#[test]
fn bad_samples_and_robot_are_input_errors() {
    let dir = temp_dir("bad");
    let robot = robot_file("epson_ls3");
    for args in [
        vec!["workspace", path_str(&robot), "--samples", "0"],
        vec!["workspace", path_str(&robot), "--samples", "-3"],
        vec!["workspace", path_str(&robot), "--samples", "many"],
        vec!["workspace", path_str(&robot)],
        vec!["workspace", "no/such/robot.toml", "--samples", "10"],
    ] {
        let mut args = args;
        args.extend(["--out", path_str(&dir)]);
        let out = armgym(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    let out = armgym(&[
        "workspace",
        path_str(&robot),
        "--samples",
        "0",
        "--out",
        path_str(&dir),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--samples"));
    // Nothing was written.
    assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).ok(), Some(0));
    let _ = std::fs::remove_dir_all(&dir);
}
