//! What the CLI's end-to-end tests share: the binary, the checkout's paths, fresh temporary
//! directories and checks of a run's exit code and output.
//!
//! Each test file compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The thesis's six arms as its tables (and the bench reports) label them.
pub const THESIS_LABELS: [&str; 6] = [
    "UR3",
    "IRB 120",
    "IRB 120 ext.",
    "IRB 14000 L",
    "IRB 14000 R",
    "Epson LS3",
];

/// The `summary.json` keys two runs of the same configuration and seed must agree on (the wall
/// time and speed keys aside).
pub const SUMMARY_KEYS: [&str; 6] = [
    "total_timesteps",
    "n_updates",
    "rows",
    "first_step_at_criterion",
    "fraction_at_criterion",
    "mean_reward_from_criterion",
];

/// Whether a run directory holds a finished checkpoint: a `checkpoints/step_*` folder with its
/// `trainer_state.json`, as the trainer resumes from. A `.partial-step_*` folder already holds
/// that file just before its rename, and a kill then leaves nothing to resume.
pub fn has_checkpoint(dir: &Path) -> bool {
    std::fs::read_dir(dir.join("checkpoints"))
        .map(|d| {
            d.filter_map(|e| e.ok()).any(|e| {
                e.file_name().to_string_lossy().starts_with("step_")
                    && e.path().join("trainer_state.json").is_file()
            })
        })
        .unwrap_or(false)
}

/// The workspace root (experiments/, robots/, results/).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The workspace's robots directory.
pub fn robots() -> PathBuf {
    root().join("robots")
}

/// A shipped robot file, `robots/NAME.toml`.
pub fn robot_file(name: &str) -> PathBuf {
    robots().join(format!("{name}.toml"))
}

/// A fresh directory under the system temp dir, unique per process and call, so tests running
/// in parallel (and concurrent test runs) never share files.
pub fn temp_dir(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let dir = std::env::temp_dir().join(format!(
        "armgym-cli-test-{}-{n}-{nanos}-{tag}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// The `armgym` binary under test.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_armgym"))
}

/// Runs `armgym ARGS` to completion.
pub fn armgym<S: AsRef<OsStr>>(args: &[S]) -> Output {
    command()
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run armgym: {e}"))
}

/// A path as the `&str` an argument list takes.
pub fn path_str(p: &Path) -> &str {
    p.to_str()
        .unwrap_or_else(|| panic!("non-UTF-8 path {}", p.display()))
}

/// Stdout of a run that must have succeeded (else the test fails showing stderr).
pub fn ok_stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "armgym failed ({:?}): {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Asserts an input error: exit code 2, every needle in stderr, no panic.
pub fn input_error(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "{err:?} lacks {n:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// The settings that make a training run of an end-to-end test small and quick: one thread,
/// minibatches of 32, a [32, 32] network, the fast IK preset and no TensorBoard files. Tests add
/// what they need on top (`with_sets`).
pub const TINY_RUN: [&str; 5] = [
    "training.threads=1",
    "agent.batch_size=32",
    "agent.net_arch={ hidden = [32, 32], activation = \"relu\" }",
    "environment.ik.preset=\"fast\"",
    "logging.tensorboard=false",
];

/// `args` followed by `--set S` for every setting of [`TINY_RUN`] and then of `extra`.
pub fn with_sets<'a>(mut args: Vec<&'a str>, extra: &[&'a str]) -> Vec<&'a str> {
    for set in TINY_RUN.iter().copied().chain(extra.iter().copied()) {
        args.extend(["--set", set]);
    }
    args
}
