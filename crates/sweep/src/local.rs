//! The local backend: a pool of `armgym train` children, at most `workers` at once, each run
//! taken from where its directory says it stands (done, trained, resumable, or to start), its
//! prediction test run as soon as it is trained; one progress line per running run and an
//! overall bar.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::process::Child;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::child::{self, Stage};
use crate::error::{io_err, Result};
use crate::expand::Run;
use crate::lock::{try_lock, RunLock};
use crate::state::{self, FailRecord, RunState};

/// How the pool runs.
#[derive(Clone, Debug)]
pub struct LocalOptions {
    /// The `armgym` binary the children run.
    pub exe: PathBuf,
    /// Runs at once.
    pub workers: usize,
    /// Retry runs whose last attempt failed (else they are skipped and counted as failed).
    pub retry_failed: bool,
    /// Draw progress bars (on a terminal); without, one line per event.
    pub progress: bool,
}

/// What a sweep did.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Runs already complete when it started.
    pub already_done: usize,
    /// Runs it completed.
    pub completed: usize,
    /// Runs that failed (now or before, when not retried), with their records.
    pub failed: Vec<(String, FailRecord)>,
    /// Runs another process holds the lock of (running elsewhere).
    pub busy: Vec<String>,
    /// Wall seconds of the whole sweep.
    pub wall_s: f64,
    /// Wall seconds its children ran, summed over children.
    pub child_s: f64,
    /// Children started.
    pub children: usize,
    /// Whether it was stopped by SIGINT or SIGTERM.
    pub interrupted: bool,
}

/// Workers for a thread budget: at most `requested` (default: all the cores), and never so
/// many that workers × threads exceeds the cores; at least one. The note says when the
/// request was cut.
pub fn worker_budget(
    requested: Option<usize>,
    threads: usize,
    cores: usize,
) -> (usize, Option<String>) {
    let fit = (cores / threads.max(1)).max(1);
    match requested {
        Some(w) if w > fit => (
            fit,
            Some(format!(
                "{w} workers × {threads} threads would exceed the {cores} cores: running {fit}"
            )),
        ),
        Some(w) => (w.max(1), None),
        None => (fit, None),
    }
}

static STOP: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    STOP.store(true, Ordering::SeqCst);
}

/// SIGINT and SIGTERM set a flag the pool polls: it then stops its children and returns, the
/// runs resumable from their last checkpoints.
fn install_stop_handler() {
    #[cfg(unix)]
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        let h = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        libc::signal(libc::SIGINT, h);
        libc::signal(libc::SIGTERM, h);
    }
}

struct Job<'a> {
    run: &'a Run,
    _lock: RunLock,
    stages: VecDeque<Stage>,
    child: Option<(Child, Stage, Instant)>,
    fell_back: bool,
    bar: ProgressBar,
}

fn stages_for(run: &Run, state: &RunState) -> VecDeque<Stage> {
    let mut s = VecDeque::new();
    match state {
        RunState::Fresh | RunState::Restart | RunState::Failed(_) => s.push_back(Stage::Train),
        RunState::Resume(_) => s.push_back(Stage::Resume),
        RunState::Trained | RunState::Done => {}
    }
    let trained_already = matches!(state, RunState::Trained);
    if !matches!(state, RunState::Done) {
        for p in run.predictions() {
            if !(trained_already && state::read_prediction(&run.dir.join(p.file()), p).is_some()) {
                s.push_back(Stage::Predict(p));
            }
        }
    }
    s
}

/// Empties a run directory for a fresh start (what a killed first session left is useless
/// without a checkpoint, and `progress.csv` is appended to).
fn clear(run: &Run) -> Result<()> {
    if run.dir.exists() {
        std::fs::remove_dir_all(&run.dir).map_err(io_err(&run.dir))?;
    }
    Ok(())
}

/// Runs the sweep's runs on this machine.
///
/// # Errors
/// A run directory cannot be written or a child cannot be started; failed runs are not errors
/// (they are in [`Outcome::failed`]).
pub fn run_local(runs: &[Run], opts: &LocalOptions) -> Result<Outcome> {
    install_stop_handler();
    let start = Instant::now();
    let mut out = Outcome::default();
    let mp = MultiProgress::with_draw_target(if opts.progress {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    });
    let say = |mp: &MultiProgress, line: String| {
        if opts.progress {
            let _ = mp.println(line);
        } else {
            eprintln!("{line}");
        }
    };
    let total_steps: u64 = runs.iter().map(Run::total_timesteps).sum();
    let overall = mp.add(ProgressBar::new(total_steps.max(1)));
    overall.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {percent:>3}% {msg} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    overall.set_prefix("sweep");
    let run_style = ProgressStyle::with_template("  {prefix:<48} [{bar:20}] {pos}/{len} {msg}")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    let mut pending: VecDeque<&Run> = runs.iter().collect();
    let mut jobs: Vec<Job> = Vec::new();
    let mut finished_steps = 0u64;
    let mut last_poll = Instant::now() - Duration::from_secs(10);
    loop {
        if STOP.load(Ordering::SeqCst) {
            for j in &mut jobs {
                if let Some((c, _, _)) = j.child.as_mut() {
                    let _ = c.kill();
                    let _ = c.wait();
                }
            }
            out.interrupted = true;
            say(
                &mp,
                format!(
                    "armgym sweep: interrupted; {} runs stopped, resumable by running the sweep again",
                    jobs.len()
                ),
            );
            break;
        }
        // Fill free slots.
        while jobs.len() < opts.workers {
            let Some(run) = pending.pop_front() else {
                break;
            };
            let Some(lock) = try_lock(&run.dir)? else {
                out.busy.push(run.label());
                say(
                    &mp,
                    format!("{}: busy (another process holds its lock)", run.label()),
                );
                continue;
            };
            let mut st = state::inspect(run);
            if let RunState::Failed(f) = &st {
                if opts.retry_failed {
                    let _ = std::fs::remove_file(run.dir.join(state::FAILED_FILE));
                    st = state::inspect(run);
                } else {
                    out.failed.push((run.label(), f.clone()));
                    finished_steps += run.total_timesteps();
                    say(
                        &mp,
                        format!("{}: failed before (--retry-failed retries it)", run.label()),
                    );
                    continue;
                }
            }
            if st == RunState::Done {
                out.already_done += 1;
                finished_steps += run.total_timesteps();
                continue;
            }
            if matches!(st, RunState::Restart | RunState::Fresh) {
                clear(run)?;
            }
            let bar = mp.add(ProgressBar::new(run.total_timesteps()));
            bar.set_style(run_style.clone());
            bar.set_prefix(run.label());
            say(
                &mp,
                format!(
                    "{}: {}",
                    run.label(),
                    match &st {
                        RunState::Resume(c) => format!("resuming from {}", c.display()),
                        RunState::Trained => "trained; running the prediction test".into(),
                        RunState::Restart => "restarting (no usable checkpoint)".into(),
                        _ => "starting".into(),
                    }
                ),
            );
            jobs.push(Job {
                run,
                _lock: lock,
                stages: stages_for(run, &st),
                child: None,
                fell_back: false,
                bar,
            });
        }
        if jobs.is_empty() && pending.is_empty() {
            break;
        }
        // Start the next stage of idle jobs; collect finished children.
        let mut i = 0;
        while i < jobs.len() {
            let j = &mut jobs[i];
            if j.child.is_none() {
                match j.stages.pop_front() {
                    Some(stage) => {
                        let c = child::spawn(&opts.exe, j.run, stage)?;
                        out.children += 1;
                        j.bar.set_message(stage.name());
                        j.child = Some((c, stage, Instant::now()));
                    }
                    None => {
                        let _ = std::fs::remove_file(j.run.dir.join(state::FAILED_FILE));
                        let ok = state::inspect(j.run) == RunState::Done;
                        let label = j.run.label();
                        j.bar.finish_and_clear();
                        mp.remove(&j.bar);
                        if ok {
                            out.completed += 1;
                            say(&mp, format!("{label}: done"));
                        } else {
                            // Every stage exited 0 but the directory is not complete.
                            let f = FailRecord {
                                stage: "check".into(),
                                exit_code: None,
                                signal: None,
                                stderr_tail:
                                    "all stages succeeded but the run directory is not complete"
                                        .into(),
                            };
                            state::write_failure(&j.run.dir, &f)?;
                            out.failed.push((label.clone(), f));
                            say(&mp, format!("{label}: FAILED (incomplete run directory)"));
                        }
                        finished_steps += j.run.total_timesteps();
                        jobs.swap_remove(i);
                        continue;
                    }
                }
            }
            let Some((c, stage, t0)) = j.child.as_mut() else {
                i += 1;
                continue;
            };
            let status = match c.try_wait() {
                Ok(Some(s)) => s,
                Ok(None) => {
                    i += 1;
                    continue;
                }
                Err(e) => return Err(io_err(&j.run.dir)(e)),
            };
            let stage = *stage;
            out.child_s += t0.elapsed().as_secs_f64();
            j.child = None;
            let mut ok = status.success();
            if ok {
                if let Stage::Predict(p) = stage {
                    let (fin, tmp) = child::prediction_paths(j.run, p);
                    ok = state::read_prediction(&tmp, p).is_some()
                        && std::fs::rename(&tmp, &fin).is_ok();
                }
            }
            if ok {
                continue;
            }
            if stage == Stage::Resume && !j.fell_back {
                // A checkpoint that cannot be resumed (damaged files): start again.
                say(
                    &mp,
                    format!(
                        "{}: resume failed ({}); restarting from nothing",
                        j.run.label(),
                        child::log_tail(&j.run.dir, 1)
                    ),
                );
                j.fell_back = true;
                clear(j.run)?;
                let mut s = stages_for(j.run, &RunState::Fresh);
                std::mem::swap(&mut j.stages, &mut s);
                continue;
            }
            #[cfg(unix)]
            let signal = std::os::unix::process::ExitStatusExt::signal(&status);
            #[cfg(not(unix))]
            let signal = None;
            let f = FailRecord {
                stage: stage.name().into(),
                exit_code: status.code(),
                signal,
                stderr_tail: child::log_tail(&j.run.dir, 20),
            };
            state::write_failure(&j.run.dir, &f)?;
            let label = j.run.label();
            say(
                &mp,
                format!(
                    "{label}: FAILED in {} (exit {}): {}",
                    stage.name(),
                    f.exit_code
                        .map(|c| c.to_string())
                        .unwrap_or_else(|| format!("signal {}", f.signal.unwrap_or(0))),
                    child::log_tail(&j.run.dir, 1)
                ),
            );
            out.failed.push((label, f));
            finished_steps += j.run.total_timesteps();
            j.bar.finish_and_clear();
            mp.remove(&j.bar);
            jobs.swap_remove(i);
        }
        if last_poll.elapsed() >= Duration::from_millis(500) {
            last_poll = Instant::now();
            let mut running_steps = 0;
            for j in &jobs {
                let s = state::logged_step(&j.run.dir).min(j.run.total_timesteps());
                j.bar.set_position(s);
                running_steps += s;
            }
            overall.set_position(finished_steps + running_steps);
            overall.set_message(format!(
                "done {}, running {}, failed {}, left {}",
                out.already_done + out.completed,
                jobs.len(),
                out.failed.len(),
                pending.len()
            ));
        }
        // Short: a finished child's successor starts within 10 ms (try_wait costs a syscall).
        std::thread::sleep(Duration::from_millis(10));
    }
    overall.finish_and_clear();
    out.wall_s = start.elapsed().as_secs_f64();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workers_times_threads_never_exceed_the_cores() {
        assert_eq!(worker_budget(Some(2), 1, 2).0, 2);
        let (w, note) = worker_budget(Some(4), 1, 2);
        assert_eq!(w, 2);
        assert!(note.unwrap().contains("exceed the 2 cores"));
        assert_eq!(worker_budget(Some(2), 2, 2).0, 1);
        assert_eq!(worker_budget(None, 2, 8).0, 4);
        // A run wanting more threads than there are cores still runs, alone.
        assert_eq!(worker_budget(None, 4, 2).0, 1);
    }
}
