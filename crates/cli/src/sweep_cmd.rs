//! `armgym sweep SWEEP.toml [--workers N] [--backend local|slurm] [--dry-run] [--status]
//! [--retry-failed] [--run-index I]`: expands a sweep file into runs, validates every run's
//! configuration before starting any, and runs them on a local pool of `armgym train`
//! children or as a Slurm job array (library: `armgym_sweep`).

use crate::error::InputError;
use anyhow::Context;
use armgym_sweep::child::{args as child_args, command_line, Stage};
use armgym_sweep::local::{run_local, worker_budget, LocalOptions};
use armgym_sweep::state::{self, RunState};
use armgym_sweep::{slurm, status, SweepError};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// Where the runs go.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// A pool of child processes on this machine.
    #[default]
    Local,
    /// A Slurm job array (`sbatch`), one task per run.
    Slurm,
}

/// Arguments of `armgym sweep`.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// The sweep file (`sweeps/*.toml`).
    pub sweep: PathBuf,
    /// Runs at once (local backend; Slurm's array throttle). Default: the sweep file's
    /// `workers`, else cores / threads; never more than cores / threads locally.
    #[arg(long)]
    pub workers: Option<usize>,
    /// Where the runs go.
    #[arg(long, value_enum, default_value_t = Backend::Local)]
    pub backend: Backend,
    /// Print the runs and what would be done (the Slurm script), start nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Where every run stands (from the run directories; Slurm's queue when `squeue` exists).
    #[arg(long, conflicts_with_all = ["dry_run", "run_index"])]
    pub status: bool,
    /// Retry runs whose last attempt failed.
    #[arg(long)]
    pub retry_failed: bool,
    /// Run only the run with this index, in the foreground (what a Slurm array task calls).
    #[arg(long, value_name = "I")]
    pub run_index: Option<usize>,
}

fn sweep_error(e: SweepError) -> anyhow::Error {
    if e.is_input() {
        InputError(e.to_string()).into()
    } else {
        anyhow::Error::from(e)
    }
}

/// Runs the command.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let spec = armgym_sweep::spec::read(&args.sweep).map_err(sweep_error)?;
    let runs = armgym_sweep::expand(&spec).map_err(sweep_error)?;
    for r in &runs {
        state::check_config(r).map_err(sweep_error)?;
    }
    if args.status {
        write!(out, "{}", status::status_table(&runs))?;
        if let Some(q) = slurm::queue(&spec.name) {
            writeln!(out, "squeue (armgym-{}):", spec.name)?;
            write!(
                out,
                "{}",
                if q.trim().is_empty() {
                    "  (no jobs)\n"
                } else {
                    &q
                }
            )?;
        }
        return Ok(());
    }
    let exe = std::env::current_exe().context("the armgym binary's own path")?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let requested = args.workers.or(spec.workers);
    if let Some(i) = args.run_index {
        let run = runs.get(i).ok_or_else(|| {
            InputError(format!(
                "--run-index {i}: {} has {} runs (0 to {})",
                args.sweep.display(),
                runs.len(),
                runs.len().saturating_sub(1)
            ))
        })?;
        eprintln!("armgym sweep: run {i}: {}", run.dir.display());
        let opts = LocalOptions {
            exe,
            workers: 1,
            retry_failed: true,
            progress: false,
        };
        let o = run_local(std::slice::from_ref(run), &opts).map_err(sweep_error)?;
        return finish(&o, out);
    }
    match args.backend {
        Backend::Slurm => {
            let throttle = requested.unwrap_or(cores);
            let Some(job) = slurm::array_job(&spec, &runs, &exe, throttle) else {
                writeln!(out, "all {} runs are complete", runs.len())?;
                return Ok(());
            };
            if args.dry_run {
                writeln!(out, "# {}", job.script.display())?;
                write!(out, "{}", job.text)?;
            } else {
                let answer = slurm::submit(&job).map_err(sweep_error)?;
                writeln!(
                    out,
                    "{answer} ({} tasks, script {})",
                    job.indices.len(),
                    job.script.display()
                )?;
            }
            Ok(())
        }
        Backend::Local => {
            let (workers, note) = worker_budget(requested, spec.threads, cores);
            if let Some(n) = note {
                eprintln!("armgym sweep: {n}");
            }
            if args.dry_run {
                writeln!(
                    out,
                    "{} runs, {workers} workers × {} threads",
                    runs.len(),
                    spec.threads
                )?;
                for r in &runs {
                    let st = state::inspect(r);
                    let next = match &st {
                        RunState::Done => String::new(),
                        RunState::Resume(_) => command_line(&exe, &child_args(r, Stage::Resume)),
                        RunState::Trained => {
                            match r.predictions().into_iter().find(|&p| {
                                state::read_prediction(&r.dir.join(p.file()), p).is_none()
                            }) {
                                Some(p) => command_line(&exe, &child_args(r, Stage::Predict(p))),
                                None => String::new(),
                            }
                        }
                        _ => command_line(&exe, &child_args(r, Stage::Train)),
                    };
                    writeln!(
                        out,
                        "{:>4} {:<8} {}  {next}",
                        r.index,
                        st.word(),
                        r.dir.display()
                    )?;
                }
                return Ok(());
            }
            eprintln!(
                "armgym sweep: {} runs of {}, {workers} workers × {} threads",
                runs.len(),
                spec.name,
                spec.threads
            );
            let opts = LocalOptions {
                exe,
                workers,
                retry_failed: args.retry_failed,
                progress: std::io::stderr().is_terminal(),
            };
            let o = run_local(&runs, &opts).map_err(sweep_error)?;
            finish(&o, out)
        }
    }
}

/// Prints the outcome; an error when a run failed or the sweep was interrupted.
fn finish(o: &armgym_sweep::local::Outcome, out: &mut dyn Write) -> anyhow::Result<()> {
    let overhead = if o.children > 0 {
        format!(
            ", children {:.1} s in all ({} children)",
            o.child_s, o.children
        )
    } else {
        String::new()
    };
    writeln!(
        out,
        "armgym sweep: {} completed, {} already done, {} failed, {} busy; wall {:.1} s{overhead}",
        o.completed,
        o.already_done,
        o.failed.len(),
        o.busy.len(),
        o.wall_s
    )?;
    for (label, f) in &o.failed {
        writeln!(
            out,
            "  failed {label}: {} (exit {:?}, signal {:?})\n{}",
            f.stage,
            f.exit_code,
            f.signal,
            f.stderr_tail
                .lines()
                .map(|l| format!("    | {l}"))
                .collect::<Vec<_>>()
                .join("\n")
        )?;
    }
    out.flush()?;
    if o.interrupted {
        anyhow::bail!("interrupted (rerun the same command to resume)");
    }
    if !o.failed.is_empty() {
        anyhow::bail!(
            "{} runs failed (their records: failed.json in each run directory; --retry-failed retries them)",
            o.failed.len()
        );
    }
    Ok(())
}
