//! The viewer in a real browser: Debian's `chromium`, headless, WebGL through SwiftShader.
//!
//! Checks (issue 18): (a) a screenshot is not blank and the arm is where armgym's FK puts it
//! (the pixels that change when the arm is hidden lie in the box spanned by armgym's link
//! frames, projected with the page's camera by this test's own pinhole model); (b) no
//! JavaScript error (collected by the page into `<pre id="armgym-errors">`, read with
//! `--dump-dom`; a page with an injected error shows it, so the check can fail); (c) the
//! page's own FK of the last frame of every episode equals armgym's FK to 1e-9 m, on every
//! robot file, and so do all its link frames (which the collision boxes ride on); (d) the time slider and the episode picker change what is shown (the page drives
//! its real controls and reports the shown frame, its FK and a pixel checksum; screenshots of
//! two hash states differ).
//!
//! Without chromium on the PATH (or `ARMGYM_CHROMIUM`) the tests are skipped with a note —
//! except under CI (`CI` set), where a missing browser fails them (`.ci/run` installs it).

use armgym_env::load_robot_with_tasks;
use armgym_kinematics::{fk, link_frames, Robot};
use armgym_view::{page, PageOptions, Scene, ViewEpisode};
use nalgebra::Vector3;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 700;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("ARMGYM_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or `None` (test skipped) outside CI; under CI a missing browser fails.
fn chromium() -> Option<PathBuf> {
    let found = find_chromium();
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium not found (PATH or ARMGYM_CHROMIUM): the browser tests must run in CI \
             (.ci/run installs it with apt-get install -y chromium)"
        );
        eprintln!("browser test skipped: no chromium on PATH (apt-get install -y chromium)");
    }
    found
}

fn work_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("armgym-view-browser");
    std::fs::create_dir_all(&d).unwrap();
    d
}

static RUNS: AtomicUsize = AtomicUsize::new(0);

/// Runs headless chromium on `url` with `extra` flags; returns stdout.
fn browser(chrome: &Path, extra: &[&str], url: &str) -> String {
    let n = RUNS.fetch_add(1, Ordering::SeqCst);
    let profile = work_dir().join(format!("profile-{}-{n}", std::process::id()));
    let out = Command::new("timeout")
        .arg("180")
        .arg(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--hide-scrollbars",
            "--no-first-run",
            "--virtual-time-budget=10000",
        ])
        .arg(format!("--window-size={WIDTH},{HEIGHT}"))
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium runs");
    let _ = std::fs::remove_dir_all(&profile);
    assert!(
        out.status.success(),
        "chromium failed on {url}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 DOM")
}

fn url(file: &Path, hash: &str) -> String {
    format!("file://{}#{hash}", file.canonicalize().unwrap().display())
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// The text of `<pre id="ID" …>` in a DOM dump.
fn pre_text(dom: &str, id: &str) -> String {
    let open = format!("<pre id=\"{id}\"");
    let start = dom
        .find(&open)
        .unwrap_or_else(|| panic!("no #{id} in the DOM"));
    let body = &dom[start..];
    let gt = body.find('>').unwrap() + 1;
    let end = body.find("</pre>").unwrap();
    unescape(&body[gt..end])
}

/// The page's errors (must be empty) and report.
fn dump(chrome: &Path, file: &Path, hash: &str) -> (String, Value) {
    let dom = browser(chrome, &["--dump-dom"], &url(file, hash));
    let errors = pre_text(&dom, "armgym-errors");
    let report = pre_text(&dom, "armgym-report");
    let report: Value = if report.is_empty() {
        Value::Null
    } else {
        serde_json::from_str(&report).unwrap_or_else(|e| panic!("report {report}: {e}"))
    };
    (errors, report)
}

/// Two trajectories of `robot` from `start`, within the joint limits.
fn trajectories(robot: &Robot, start: &[f64]) -> Vec<ViewEpisode> {
    let n = robot.dof();
    let clamp =
        |k: usize, v: f64| v.clamp(robot.joints()[k].limits[0], robot.joints()[k].limits[1]);
    [(30usize, 0.35), (20usize, -0.25)]
        .iter()
        .enumerate()
        .map(|(e, &(frames, scale))| {
            let joints = (0..=frames)
                .map(|f| {
                    let s = f as f64 / frames as f64;
                    (0..n)
                        .map(|k| {
                            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                            clamp(k, start[k] + s * scale * sign * (1.0 + 0.2 * k as f64))
                        })
                        .collect()
                })
                .collect();
            let mut ep = ViewEpisode::trajectory(robot, &format!("motion {e}"), joints).unwrap();
            ep.target = ep.path.last().copied();
            ep
        })
        .collect()
}

/// A page of `robot_file` with the two trajectories from its first task's home.
fn robot_page(robot_file: &Path, out: &Path) -> (Robot, Vec<ViewEpisode>, String) {
    let (robot, model, tasks) = load_robot_with_tasks(robot_file).unwrap();
    let task = tasks.first();
    let start: Vec<f64> = task.map_or_else(|| vec![0.0; robot.dof()], |t| t.home.to_vec());
    let episodes = trajectories(&robot, &start);
    let html = page(
        &robot,
        &Scene::new(&robot, &model, task),
        &episodes,
        &PageOptions::titled(&format!("{} browser test", robot.name())),
    )
    .unwrap();
    std::fs::write(out, &html).unwrap();
    (robot, episodes, html)
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("3 numbers");
    [0, 1, 2].map(|k| a[k].as_f64().unwrap())
}

fn assert_fk(robot: &Robot, q: &[f64], page_ee: &Value, what: &str) {
    let want = fk(robot, q).unwrap().translation.vector;
    let got = Vector3::from(vec3(page_ee));
    let err = (got - want).norm();
    eprintln!("{}: {what}: |page − armgym| = {err:.1e} m", robot.name());
    assert!(
        err <= 1e-9,
        "{}: {what}: page {got:?}, armgym {want:?}, |Δ| = {err:e} m",
        robot.name()
    );
}

#[test]
fn page_fk_controls_and_errors_on_every_robot() {
    let Some(chrome) = chromium() else { return };
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("robots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{files:?}");
    let mut saw_seven = false;
    for file in files {
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let out = work_dir().join(format!("{stem}.html"));
        let (robot, episodes, _) = robot_page(&file, &out);
        saw_seven |= robot.dof() == 7;
        let (errors, report) = dump(&chrome, &out, "ep=0&t=last&selftest=1");
        assert!(errors.is_empty(), "{stem}: JavaScript errors: {errors}");
        assert_eq!(report["ready"], true, "{stem}: {report}");
        // (c) the last frame of every episode.
        let last = report["last_ee"].as_array().unwrap();
        assert_eq!(last.len(), episodes.len());
        for (i, e) in episodes.iter().enumerate() {
            assert_fk(
                &robot,
                e.joints.last().unwrap(),
                &last[i],
                &format!("episode {i} last frame"),
            );
        }
        // The link frames the collision boxes ride on, episode 0's last frame.
        let frames = link_frames(&robot, episodes[0].joints.last().unwrap()).unwrap();
        let page_frames = report["last_frames"].as_array().unwrap();
        assert_eq!(page_frames.len(), robot.dof());
        for (k, (f, m)) in frames.links().iter().zip(page_frames).enumerate() {
            let h = f.to_homogeneous();
            let err = (0..16)
                .map(|i| (m[i].as_f64().unwrap() - h[(i / 4, i % 4)]).abs())
                .fold(0.0, f64::max);
            assert!(
                err <= 1e-9,
                "{stem}: link frame {k}: |page − armgym| = {err:e}"
            );
        }
        // (d) the controls: initial state from the hash, the slider to 0, the picker to episode 1.
        let init = &report["initial"];
        let slider = &report["after_slider"];
        let picker = &report["after_picker"];
        assert_eq!(
            (init["ep"].as_u64(), init["t"].as_u64()),
            (Some(0), Some(30))
        );
        assert_fk(&robot, &episodes[0].joints[30], &init["ee"], "initial");
        assert_eq!(
            (slider["ep"].as_u64(), slider["t"].as_u64()),
            (Some(0), Some(0))
        );
        assert_fk(
            &robot,
            &episodes[0].joints[0],
            &slider["ee"],
            "after the slider",
        );
        assert_eq!(
            (picker["ep"].as_u64(), picker["t"].as_u64()),
            (Some(1), Some(0))
        );
        assert_fk(
            &robot,
            &episodes[1].joints[0],
            &picker["ee"],
            "after the picker",
        );
        assert!(slider["hash"].as_str().unwrap().contains("t=0"), "{slider}");
        assert!(
            picker["hash"].as_str().unwrap().contains("ep=1"),
            "{picker}"
        );
        let sum = |s: &Value| s["pixels"]["checksum"].as_u64().unwrap();
        assert_ne!(
            sum(init),
            sum(slider),
            "{stem}: the slider changed nothing drawn"
        );
        assert_ne!(
            sum(slider),
            sum(picker),
            "{stem}: the picker changed nothing drawn"
        );
        let drawn = init["pixels"]["non_background"].as_u64().unwrap();
        let total =
            init["pixels"]["width"].as_u64().unwrap() * init["pixels"]["height"].as_u64().unwrap();
        assert!(
            drawn * 50 > total,
            "{stem}: almost nothing drawn ({drawn} of {total} pixels)"
        );
    }
    assert!(
        saw_seven,
        "a 7-joint robot (irb14000) is among the robot files"
    );
}

#[test]
fn javascript_errors_reach_the_report() {
    let Some(chrome) = chromium() else { return };
    let out = work_dir().join("ur3-error.html");
    let (_, _, html) = robot_page(&root().join("robots/ur3.toml"), &out);
    let broken = html.replace(
        "</body>",
        "<script>throw new Error('armgym-injected-error')</script>\n</body>",
    );
    assert_ne!(broken, html);
    std::fs::write(&out, broken).unwrap();
    let (errors, report) = dump(&chrome, &out, "");
    assert!(
        errors.contains("armgym-injected-error"),
        "errors: {errors:?}"
    );
    assert_eq!(report["ready"], true);
}

/// Pixel position of world point `p` seen by the page's camera in a `w × h` image (pinhole,
/// vertical field of view `fov_deg`, as three.js's PerspectiveCamera).
fn project(cam: &Value, p: &Vector3<f64>, w: f64, h: f64) -> (f64, f64) {
    let pos = Vector3::from(vec3(&cam["position"]));
    let target = Vector3::from(vec3(&cam["target"]));
    let up = Vector3::from(vec3(&cam["up"]));
    let fwd = (target - pos).normalize();
    let right = fwd.cross(&up).normalize();
    let up2 = right.cross(&fwd);
    let d = p - pos;
    let (x, y, z) = (d.dot(&right), d.dot(&up2), d.dot(&fwd));
    let t = (cam["fov_deg"].as_f64().unwrap().to_radians() / 2.0).tan();
    let ndc = (x / (z * t * w / h), y / (z * t));
    ((ndc.0 + 1.0) / 2.0 * w, (1.0 - ndc.1) / 2.0 * h)
}

/// Counts, with the browser, the non-background pixels of screenshot `a`, the pixels where
/// `a` and `b` differ, and how many of those lie in `rect` (x0, y0, x1, y1).
fn compare(chrome: &Path, a: &Path, b: &Path, rect: [f64; 4]) -> Value {
    let page = work_dir().join("compare.html");
    std::fs::write(&page, COMPARE_HTML).unwrap();
    let hash = format!(
        "a={}&b={}&rect={},{},{},{}",
        a.file_name().unwrap().to_string_lossy(),
        b.file_name().unwrap().to_string_lossy(),
        rect[0],
        rect[1],
        rect[2],
        rect[3]
    );
    let dom = browser(
        chrome,
        &["--dump-dom", "--allow-file-access-from-files"],
        &url(&page, &hash),
    );
    let text = pre_text(&dom, "out");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("compare page said {text:?}: {e}"))
}

const COMPARE_HTML: &str = r#"<!doctype html><meta charset="utf-8"><pre id="out"></pre><script>
const p = new URLSearchParams(location.hash.slice(1));
const load = (src) => new Promise((ok, no) => { const i = new Image(); i.onload = () => ok(i); i.onerror = () => no(src); i.src = src; });
const pixels = (img) => { const c = document.createElement('canvas'); c.width = img.width; c.height = img.height;
  const g = c.getContext('2d'); g.drawImage(img, 0, 0); return g.getImageData(0, 0, c.width, c.height); };
Promise.all([load(p.get('a')), load(p.get('b'))]).then(([ia, ib]) => {
  const a = pixels(ia), b = pixels(ib);
  const r = p.get('rect').split(',').map(Number);
  const bg = [0xf4, 0xf5, 0xf7];
  let nonBg = 0, diff = 0, inRect = 0;
  for (let y = 0; y < a.height; y++) for (let x = 0; x < a.width; x++) {
    const i = 4 * (y * a.width + x);
    const d = (u, v) => Math.abs(u[i] - v[0]) + Math.abs(u[i + 1] - v[1]) + Math.abs(u[i + 2] - v[2]);
    if (d(a.data, bg) > 24) nonBg++;
    if (d(a.data, [b.data[i], b.data[i + 1], b.data[i + 2]]) > 24) {
      diff++;
      if (x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3]) inRect++;
    }
  }
  document.getElementById('out').textContent = JSON.stringify({ width: a.width, height: a.height, non_background: nonBg, diff, diff_in_rect: inRect });
}).catch((e) => { document.getElementById('out').textContent = JSON.stringify({ error: String(e) }); });
</script>"#;

#[test]
fn screenshot_shows_the_arm_where_armgym_puts_it() {
    let Some(chrome) = chromium() else { return };
    let dir = work_dir();
    let file = dir.join("ur3-shot.html");
    let (robot, episodes, _) = robot_page(&root().join("robots/ur3.toml"), &file);
    let (errors, report) = dump(&chrome, &file, "ep=0&t=last");
    assert!(errors.is_empty(), "{errors}");
    let shot = |name: &str, hash: &str| {
        let png = dir.join(name);
        let _ = std::fs::remove_file(&png);
        browser(
            &chrome,
            &[&format!("--screenshot={}", png.display())],
            &url(&file, hash),
        );
        assert!(png.is_file(), "no screenshot {}", png.display());
        png
    };
    let shown = shot("ur3-last.png", "ep=0&t=last");
    let hidden = shot("ur3-last-noarm.png", "ep=0&t=last&arm=0");
    let first = shot("ur3-first.png", "ep=0&t=0");
    // Where armgym's FK puts the arm in the last frame: base, link frames, end effector.
    let q = episodes[0].joints.last().unwrap();
    let frames = link_frames(&robot, q).unwrap();
    let mut points: Vec<Vector3<f64>> = frames
        .links()
        .iter()
        .map(|f| f.translation.vector)
        .collect();
    points.push(frames.ee().translation.vector);
    points.push(robot.base().translation.vector);
    let (w, h) = (f64::from(WIDTH), f64::from(HEIGHT));
    let px: Vec<(f64, f64)> = points
        .iter()
        .map(|p| project(&report["camera"], p, w, h))
        .collect();
    // Collision boxes reach a few centimetres beyond the frame origins: pad the box by 60 px.
    let pad = 60.0;
    let rect = [
        px.iter().map(|p| p.0).fold(f64::INFINITY, f64::min) - pad,
        px.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) - pad,
        px.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max) + pad,
        px.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max) + pad,
    ];
    assert!(
        rect[0] > 0.0 && rect[2] < w && rect[1] > 0.0 && rect[3] < h,
        "arm off screen: {rect:?}"
    );
    let arm = compare(&chrome, &shown, &hidden, rect);
    eprintln!("arm shown vs hidden: {arm}, expected region {rect:?}");
    assert_eq!(
        (arm["width"].as_u64(), arm["height"].as_u64()),
        (Some(WIDTH.into()), Some(HEIGHT.into())),
        "{arm}"
    );
    let total = f64::from(WIDTH * HEIGHT);
    let non_bg = arm["non_background"].as_f64().unwrap();
    assert!(non_bg > 0.05 * total, "screenshot nearly blank: {arm}");
    let diff = arm["diff"].as_f64().unwrap();
    let inside = arm["diff_in_rect"].as_f64().unwrap();
    assert!(
        diff > 0.01 * total,
        "hiding the arm changes too little: {arm}"
    );
    // The rectangle is a fraction of the image, and the arm's pixels are in it.
    let area = (rect[2] - rect[0]) * (rect[3] - rect[1]);
    assert!(area < 0.6 * total, "{rect:?}");
    assert!(
        inside >= 0.97 * diff,
        "arm pixels outside where armgym's FK puts it: {arm}, {rect:?}"
    );
    // (d) a different frame from the hash draws a different picture.
    let moved = compare(&chrome, &shown, &first, rect);
    eprintln!("last frame vs frame 0: {moved}");
    assert!(
        moved["diff"].as_f64().unwrap() > 0.002 * total,
        "frame 0 looks like the last frame: {moved}"
    );
}
