//! The child processes of a run: ordinary `armgym train` and `armgym eval` invocations of the
//! binary the sweep runs in, so a sweep's run directory is exactly a hand-started run's.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use crate::error::{io_err, Result, SweepError};
use crate::expand::Run;
use crate::state::{Prediction, PREDICTION_SEED, PREDICTION_TARGETS};

/// The log of a run's children (their standard error, and `train`'s summary on stdout).
pub const LOG_FILE: &str = "sweep.log";

/// One step of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// `armgym train EXPERIMENT --set … --out DIR`.
    Train,
    /// `armgym train --resume DIR`.
    Resume,
    /// `armgym eval DIR …` into a prediction file.
    Predict(Prediction),
}

impl Stage {
    /// The stage's name in messages and failure records.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Train => "train",
            Stage::Resume => "resume",
            Stage::Predict(p) => p.stage_name(),
        }
    }
}

/// The arguments after the binary's name.
pub fn args(run: &Run, stage: Stage) -> Vec<String> {
    let dir = run.dir.display().to_string();
    match stage {
        Stage::Train => {
            let mut a = vec!["train".into(), run.experiment_file.display().to_string()];
            for o in &run.overrides {
                a.push("--set".into());
                a.push(o.clone());
            }
            a.extend(["--out".into(), dir]);
            a
        }
        Stage::Resume => vec!["train".into(), "--resume".into(), dir],
        Stage::Predict(p) => {
            let mut a = vec![
                "eval".into(),
                dir,
                "--targets".into(),
                PREDICTION_TARGETS.to_string(),
                "--seed".into(),
                PREDICTION_SEED.to_string(),
            ];
            a.extend(p.eval_args().iter().map(|s| s.to_string()));
            a
        }
    }
}

/// The prediction file a predict stage writes, and the temporary name it is written under.
pub fn prediction_paths(run: &Run, which: Prediction) -> (PathBuf, PathBuf) {
    let fin = run.dir.join(which.file());
    (fin.clone(), fin.with_extension("txt.partial"))
}

/// A shell-quoted command line, for `--dry-run` and logs.
pub fn command_line(exe: &Path, args: &[String]) -> String {
    std::iter::once(exe.display().to_string())
        .chain(args.iter().cloned())
        .map(|a| {
            if a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "/._-=+,:".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Starts a stage's child with its output in the run's log (a prediction's stdout in its
/// temporary file). The child is killed if this process dies, even by `kill -9` (Linux's
/// parent-death signal), so an interrupted sweep leaves no orphan writing into a run directory
/// that the rerun takes over.
///
/// # Errors
/// The log cannot be opened or the binary cannot be started.
pub fn spawn(exe: &Path, run: &Run, stage: Stage) -> Result<Child> {
    std::fs::create_dir_all(&run.dir).map_err(io_err(&run.dir))?;
    let log_path = run.dir.join(LOG_FILE);
    let log = File::options()
        .create(true)
        .append(true)
        .open(&log_path)
        .map_err(io_err(&log_path))?;
    let err = log.try_clone().map_err(io_err(&log_path))?;
    let out: Stdio = match stage {
        Stage::Predict(p) => {
            let (_, tmp) = prediction_paths(run, p);
            File::create(&tmp).map_err(io_err(&tmp))?.into()
        }
        _ => log.into(),
    };
    let mut cmd = Command::new(exe);
    cmd.args(args(run, stage))
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err);
    die_with_parent(&mut cmd);
    cmd.spawn().map_err(|e| {
        SweepError::Backend(format!(
            "{}: cannot start {}: {e}",
            run.label(),
            exe.display()
        ))
    })
}

#[cfg(target_os = "linux")]
fn die_with_parent(cmd: &mut Command) {
    use std::os::unix::process::CommandExt;
    // SAFETY: prctl and getppid are async-signal-safe; the closure allocates nothing.
    let parent = std::process::id();
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The parent may have died before prctl took effect.
            if libc::getppid() as u32 != parent {
                return Err(std::io::Error::other("the sweep process is gone"));
            }
            Ok(())
        });
    }
}

#[cfg(not(target_os = "linux"))]
fn die_with_parent(_cmd: &mut Command) {}

/// The last `lines` lines of a run's log.
pub fn log_tail(run_dir: &Path, lines: usize) -> String {
    let text = std::fs::read_to_string(run_dir.join(LOG_FILE)).unwrap_or_default();
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}
