//! The sweep file (`sweeps/*.toml`): what to run, parsed strictly (unknown keys are errors).
//!
//! ```toml
//! name = "smoke"
//! experiments = ["../experiments/smoke_ur3_e1_td3.toml"]  # relative to this file
//! seeds = [0, 1]
//! steps = 300          # training.total_timesteps of every run (else each experiment's own)
//! threads = 1          # training.threads of every run
//! workers = 2          # local backend: runs at once (default: cores / threads)
//! out = "../results/sweeps/smoke"                          # relative to this file
//! [set]                # overrides for every run, as in the experiment files
//! training = { eval_every = 0, checkpoint_every = 100 }
//! [grid]               # each combination of values is a variant
//! "agent.learning_rate" = [0.001, 0.0003]
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Result, SweepError};

/// A parsed sweep file; relative paths are already joined to the file's folder.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// The file it was read from.
    pub file: PathBuf,
    /// The sweep's name (Slurm job name, report title).
    pub name: String,
    /// Experiment files, in order.
    pub experiments: Vec<PathBuf>,
    /// Seeds (`training.seed`), in order.
    pub seeds: Vec<u64>,
    /// `training.total_timesteps` of every run, when given.
    pub steps: Option<u64>,
    /// `training.threads` of every run.
    pub threads: usize,
    /// Runs at once on the local backend, when given.
    pub workers: Option<usize>,
    /// Output folder.
    pub out: PathBuf,
    /// Overrides for every run: `(dotted key, value)`, leaves of `[set]`.
    pub set: Vec<(String, toml::Value)>,
    /// The grid: `(dotted key, values)`, in the file's order.
    pub grid: Vec<(String, Vec<toml::Value>)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    experiments: Vec<String>,
    seeds: Vec<u64>,
    steps: Option<u64>,
    #[serde(default = "one")]
    threads: usize,
    workers: Option<usize>,
    out: String,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    grid: toml::Table,
}

fn one() -> usize {
    1
}

/// Reads and checks a sweep file.
///
/// # Errors
/// [`SweepError::Input`] naming the file and the key: unreadable file, TOML syntax, an
/// unknown or mistyped key, an empty list, a duplicate seed or experiment, a name that is
/// not a plain word, a `[grid]` entry that is not a non-empty array or not a dotted key.
/// Whether the experiments exist and the overrides are valid keys is checked by
/// [`crate::expand::expand`], which resolves every run.
pub fn read(file: &Path) -> Result<SweepSpec> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| SweepError::Input(format!("{}: cannot read: {e}", file.display())))?;
    parse(&text, file)
}

/// [`read`] on text already read from `file`.
///
/// # Errors
/// As [`read`].
pub fn parse(text: &str, file: &Path) -> Result<SweepSpec> {
    let bad = |m: String| SweepError::Input(format!("{}: {m}", file.display()));
    let raw: Raw = toml::from_str(text).map_err(|e| bad(e.to_string().trim_end().into()))?;
    if raw.name.is_empty()
        || !raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(bad(format!(
            "key `name`: expected letters, digits, `-` or `_`, got {:?}",
            raw.name
        )));
    }
    if raw.experiments.is_empty() {
        return Err(bad("key `experiments`: expected at least one file".into()));
    }
    if raw.seeds.is_empty() {
        return Err(bad("key `seeds`: expected at least one seed".into()));
    }
    let mut seen = std::collections::BTreeSet::new();
    for s in &raw.seeds {
        if !seen.insert(*s) {
            return Err(bad(format!("key `seeds`: seed {s} is listed twice")));
        }
    }
    if raw.threads == 0 {
        return Err(bad("key `threads`: expected at least 1".into()));
    }
    if raw.workers == Some(0) {
        return Err(bad("key `workers`: expected at least 1".into()));
    }
    if raw.steps == Some(0) {
        return Err(bad("key `steps`: expected at least 1".into()));
    }
    let dir = file.parent().unwrap_or(Path::new(""));
    let experiments: Vec<PathBuf> = raw
        .experiments
        .iter()
        .map(|e| clean(&dir.join(e)))
        .collect();
    let mut set = Vec::new();
    flatten("", &raw.set, &mut set);
    for (key, _) in &set {
        if !key.contains('.') {
            return Err(bad(format!(
                "key `set.{key}`: expected a section (`[set.training]` or `set.training = {{ … }}`), got a value"
            )));
        }
    }
    let mut grid = Vec::new();
    for (key, value) in &raw.grid {
        let path_ok = key.split('.').count() >= 2 && key.split('.').all(|p| !p.trim().is_empty());
        if !path_ok {
            return Err(bad(format!(
                "key `grid.\"{key}\"`: expected a dotted key `section.key`"
            )));
        }
        match value {
            toml::Value::Array(values) if !values.is_empty() => {
                grid.push((key.clone(), values.clone()));
            }
            _ => {
                return Err(bad(format!(
                    "key `grid.\"{key}\"`: expected a non-empty array of values, got {value}"
                )))
            }
        }
    }
    Ok(SweepSpec {
        file: file.to_path_buf(),
        name: raw.name,
        experiments,
        seeds: raw.seeds,
        steps: raw.steps,
        threads: raw.threads,
        workers: raw.workers,
        out: clean(&dir.join(raw.out)),
        set,
        grid,
    })
}

/// `a/b/../c` → `a/c`: a path joined to the sweep file's folder, `..` taken lexically where
/// it follows a plain component (so messages and run directories read as written).
fn clean(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

/// The leaves of a table as `(dotted key, value)`.
fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten(&key, t, out),
            other => out.push((key, other.clone())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = r#"
name = "t"
experiments = ["../experiments/a.toml"]
seeds = [0, 1]
out = "out"
[set]
training = { eval_every = 0 }
[set.agent.net_arch]
hidden = [8, 8]
[grid]
"agent.learning_rate" = [0.001, 0.01]
"#;

    #[test]
    fn a_valid_file_parses_with_paths_joined_to_its_folder() {
        let s = parse(OK, Path::new("sweeps/t.toml")).unwrap();
        assert_eq!(s.experiments, vec![PathBuf::from("experiments/a.toml")]);
        assert_eq!(s.out, PathBuf::from("sweeps/out"));
        assert_eq!(s.threads, 1);
        let keys: Vec<_> = s.set.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["agent.net_arch.hidden", "training.eval_every"]);
        assert_eq!(s.grid.len(), 1);
        assert_eq!(s.grid[0].1.len(), 2);
    }

    #[test]
    fn bad_files_name_the_file_and_key() {
        let cases = [
            (OK.replace("seeds", "seedz"), "seedz"),
            (OK.replace("seeds = [0, 1]", "seeds = [0, 0]"), "seeds"),
            (OK.replace("seeds = [0, 1]", "seeds = []"), "seeds"),
            (OK.replace("[0.001, 0.01]", "0.001"), "agent.learning_rate"),
            (OK.replace("\"t\"", "\"a b\""), "name"),
            (
                OK.replace("name = \"t\"", "name = \"t\"\nthreads = 0"),
                "threads",
            ),
            (
                OK.replace("training = {", "eval_every = 0\ntraining = {"),
                "set.eval_every",
            ),
        ];
        for (text, key) in cases {
            let e = parse(&text, Path::new("sw.toml")).unwrap_err().to_string();
            assert!(e.starts_with("sw.toml: "), "{e}");
            assert!(e.contains(key), "{key} not in {e}");
        }
    }
}
