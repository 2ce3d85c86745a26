//! The Slurm backend: a job array with one task per run that is not complete, each task
//! `armgym sweep SWEEP.toml --run-index I` (which takes the run's lock, so two tasks never
//! write one directory), `--cpus-per-task` = the runs' threads, a `%` throttle, a log per task.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::{io_err, Result, SweepError};
use crate::expand::Run;
use crate::spec::SweepSpec;
use crate::state::{self, RunState};

/// Paths and settings of the array script.
#[derive(Clone, Debug)]
pub struct ArrayJob {
    /// `<out>/slurm/array.sbatch`.
    pub script: PathBuf,
    /// The script's text.
    pub text: String,
    /// The run indices it covers.
    pub indices: Vec<usize>,
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// `1,3-5,8`: a Slurm index list.
fn ranges(indices: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let mut j = i;
        while j + 1 < indices.len() && indices[j + 1] == indices[j] + 1 {
            j += 1;
        }
        parts.push(if i == j {
            indices[i].to_string()
        } else {
            format!("{}-{}", indices[i], indices[j])
        });
        i = j + 1;
    }
    parts.join(",")
}

/// The array script for the runs not yet complete (`None` when every run is), throttled to
/// `throttle` tasks at once. Paths in it are absolute, and the tasks start in the current
/// folder, so relative paths in the sweep and experiment files resolve as they do here.
pub fn array_job(spec: &SweepSpec, runs: &[Run], exe: &Path, throttle: usize) -> Option<ArrayJob> {
    let indices: Vec<usize> = runs
        .iter()
        .filter(|r| state::inspect(r) != RunState::Done)
        .map(|r| r.index)
        .collect();
    if indices.is_empty() {
        return None;
    }
    let dir = absolute(&spec.out.join("slurm"));
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let text = format!(
        "#!/bin/bash\n\
         # Written by `armgym sweep {sweep} --backend slurm`: one task per run of sweep {name}.\n\
         #SBATCH --job-name=armgym-{name}\n\
         #SBATCH --array={array}%{throttle}\n\
         #SBATCH --cpus-per-task={threads}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --chdir={cwd}\n\
         #SBATCH --output={logs}/%A_%a.out\n\
         #SBATCH --error={logs}/%A_%a.out\n\
         exec {exe} sweep {sweep_abs} --run-index \"$SLURM_ARRAY_TASK_ID\"\n",
        sweep = spec.file.display(),
        name = spec.name,
        array = ranges(&indices),
        throttle = throttle.max(1),
        threads = spec.threads,
        cwd = cwd.display(),
        logs = dir.join("logs").display(),
        exe = absolute(exe).display(),
        sweep_abs = absolute(&spec.file).display(),
    );
    Some(ArrayJob {
        script: dir.join("array.sbatch"),
        text,
        indices,
    })
}

/// Writes the script (and its log folder) and submits it with `sbatch`; returns sbatch's
/// answer (the job id line).
///
/// # Errors
/// The files cannot be written, `sbatch` is missing or refuses the job.
pub fn submit(job: &ArrayJob) -> Result<String> {
    let dir = job.script.parent().unwrap_or(Path::new("."));
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).map_err(io_err(&logs))?;
    state::write_atomic(&job.script, job.text.as_bytes())?;
    let out = Command::new("sbatch")
        .arg(&job.script)
        .output()
        .map_err(|e| SweepError::Backend(format!("sbatch: cannot run: {e}")))?;
    if !out.status.success() {
        return Err(SweepError::Backend(format!(
            "sbatch {}: {}",
            job.script.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The sweep's jobs in Slurm's queue (`squeue`), when Slurm is there: lines `JOBID STATE`.
pub fn queue(name: &str) -> Option<String> {
    let out = Command::new("squeue")
        .args([
            "-h",
            "-r",
            "-n",
            &format!("armgym-{name}"),
            "-o",
            "%i %T %M",
        ])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_lists_collapse_runs() {
        assert_eq!(ranges(&[0, 1, 2, 4, 6, 7]), "0-2,4,6-7");
        assert_eq!(ranges(&[3]), "3");
    }
}
