//! A sweep expanded into runs: experiments × grid variants × seeds, each with its override
//! list and its stable directory `<out>/<experiment>/<variant>/seed<S>/`, every one resolved
//! and validated before anything starts.

use std::path::{Path, PathBuf};

use armgym_rl::run::{resolve, Resolved};
use armgym_rl::schema::apply_override;

use crate::error::{Result, SweepError};
use crate::spec::SweepSpec;

/// One run of a sweep.
#[derive(Clone, Debug)]
pub struct Run {
    /// Position in the sweep (the Slurm array index).
    pub index: usize,
    /// The experiment file.
    pub experiment_file: PathBuf,
    /// The experiment's name (its file stem).
    pub experiment: String,
    /// The grid variant's name (`default` without a grid).
    pub variant: String,
    /// `training.seed`.
    pub seed: u64,
    /// Overrides as `armgym train --set` takes them, in the order they apply.
    pub overrides: Vec<String>,
    /// The run directory.
    pub dir: PathBuf,
    /// The resolved configuration `armgym train` will write to `config.toml`.
    pub resolved: Resolved,
}

impl Run {
    /// `training.total_timesteps` of the run.
    pub fn total_timesteps(&self) -> u64 {
        self.resolved.run.training.total_timesteps
    }

    /// Whether the run ends at its criterion (`training.stop_at_criterion`).
    pub fn stops_at_criterion(&self) -> bool {
        self.resolved.run.training.stop_at_criterion
    }

    /// Whether the agent keeps a Polyak-averaged actor, which it delivers as its policy: DDPG
    /// and TD3 always (their target actor), SAC with `actor_average_tau` above 0 — unless the
    /// run's policy folder is there without `actor_target.bpk` (trained before SAC kept one).
    pub fn has_target_actor(&self) -> bool {
        match &self.resolved.run.algorithm {
            armgym_rl::schema::AlgorithmConfig::Sac(c) => {
                c.actor_average_tau > 0.0
                    && crate::state::policy_has_average(&self.dir).unwrap_or(true)
            }
            _ => true,
        }
    }

    /// The prediction tests the run ends with: the thesis's way, then the delivered policy
    /// (the averaged actor: DDPG's/TD3's target actor, SAC's averaged actor; SAC without one:
    /// its mean action), and for SAC with an averaged actor also the trained actor's mean
    /// action (what SAC delivered before, for comparison).
    pub fn predictions(&self) -> Vec<crate::state::Prediction> {
        use crate::state::Prediction;
        let delivered = Prediction::delivered(self.has_target_actor());
        let mut tests = vec![Prediction::Thesis, delivered];
        let sac = matches!(
            self.resolved.run.algorithm,
            armgym_rl::schema::AlgorithmConfig::Sac(_)
        );
        if sac && delivered == Prediction::TargetActor {
            tests.push(Prediction::MeanAction);
        }
        tests
    }

    /// `experiment/variant/seedS`, the run's name in messages.
    pub fn label(&self) -> String {
        format!("{}/{}/seed{}", self.experiment, self.variant, self.seed)
    }
}

/// A TOML value as `--set` parses it back (strings quoted, arrays and tables inline).
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => toml::Value::String(s.clone()).to_string(),
        toml::Value::Array(a) => format!(
            "[{}]",
            a.iter().map(value_text).collect::<Vec<_>>().join(", ")
        ),
        toml::Value::Table(t) => format!(
            "{{ {} }}",
            t.iter()
                .map(|(k, v)| format!("{k} = {}", value_text(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        other => other.to_string(),
    }
}

/// A value as a piece of a folder name: `0.001`, `64x64`, `relu`.
fn value_slug(v: &toml::Value) -> String {
    let text = match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(a) => a.iter().map(value_slug).collect::<Vec<_>>().join("x"),
        other => value_text(other),
    };
    text.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The grid's variants: names and override lists, in lexicographic order of the grid's
/// indices (the last key varies fastest). Without a grid, one variant `default`.
pub fn variants(grid: &[(String, Vec<toml::Value>)]) -> Vec<(String, Vec<String>)> {
    if grid.is_empty() {
        return vec![("default".into(), Vec::new())];
    }
    // A variant is named by the keys' last parts, or their whole paths where two share one.
    let last = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    let ambiguous = grid
        .iter()
        .any(|(a, _)| grid.iter().filter(|(b, _)| last(a) == last(b)).count() > 1);
    let mut out = vec![(Vec::<String>::new(), Vec::<String>::new())];
    for (key, values) in grid {
        let short = if ambiguous { key.clone() } else { last(key) };
        let mut next = Vec::new();
        for (names, sets) in &out {
            for v in values {
                let mut n = names.clone();
                n.push(format!("{short}-{}", value_slug(v)));
                let mut s = sets.clone();
                s.push(format!("{key}={}", value_text(v)));
                next.push((n, s));
            }
        }
        out = next;
    }
    out.into_iter().map(|(n, s)| (n.join("+"), s)).collect()
}

/// Reads an experiment file as a table.
fn read_experiment(file: &Path) -> Result<toml::Table> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| SweepError::Input(format!("{}: cannot read: {e}", file.display())))?;
    toml::from_str(&text).map_err(|e| SweepError::Input(format!("{}: {e}", file.display())))
}

/// Expands a sweep into its runs and resolves every one exactly as `armgym train` will.
///
/// # Errors
/// [`SweepError::Input`] naming the sweep file and what is wrong: a missing or invalid
/// experiment file, two experiments with the same name, an override with an unknown key or a
/// bad value (the experiment's own message, which names the key), two variants with the same
/// folder name.
pub fn expand(spec: &SweepSpec) -> Result<Vec<Run>> {
    let sweep = spec.file.display();
    let mut names = std::collections::BTreeSet::new();
    let variants = variants(&spec.grid);
    {
        let mut seen = std::collections::BTreeSet::new();
        for (v, _) in &variants {
            if !seen.insert(v.clone()) {
                return Err(SweepError::Input(format!(
                    "{sweep}: key `grid`: two variants share the folder name {v}"
                )));
            }
        }
    }
    let mut runs = Vec::new();
    for file in &spec.experiments {
        let experiment = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if !names.insert(experiment.clone()) {
            return Err(SweepError::Input(format!(
                "{sweep}: key `experiments`: two experiments are named {experiment}"
            )));
        }
        let doc = read_experiment(file)
            .map_err(|e| SweepError::Input(format!("{sweep}: key `experiments`: {e}")))?;
        for (variant, grid_sets) in &variants {
            for &seed in &spec.seeds {
                let mut overrides: Vec<String> = spec
                    .set
                    .iter()
                    .map(|(k, v)| format!("{k}={}", value_text(v)))
                    .collect();
                overrides.extend(grid_sets.iter().cloned());
                if let Some(steps) = spec.steps {
                    overrides.push(format!("training.total_timesteps={steps}"));
                }
                overrides.push(format!("training.threads={}", spec.threads));
                overrides.push(format!("training.seed={seed}"));
                let mut d = doc.clone();
                for o in &overrides {
                    apply_override(&mut d, o)
                        .map_err(|e| SweepError::Input(format!("{sweep}: {e}")))?;
                }
                let resolved = resolve(d, file).map_err(|e| {
                    SweepError::Input(format!(
                        "{sweep}: experiment {experiment}, variant {variant}, seed {seed}: {e}"
                    ))
                })?;
                let dir = spec
                    .out
                    .join(&experiment)
                    .join(variant)
                    .join(format!("seed{seed}"));
                runs.push(Run {
                    index: runs.len(),
                    experiment_file: file.clone(),
                    experiment: experiment.clone(),
                    variant: variant.clone(),
                    seed,
                    overrides,
                    dir,
                    resolved,
                });
            }
        }
    }
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_print_as_set_parses_them() {
        let doc: toml::Table =
            toml::from_str("a = \"x\\\"y\"\nb = [64, 64]\nc = 0.001\nd = { h = [1], s = \"r\" }")
                .unwrap();
        for (k, v) in &doc {
            let mut t = toml::Table::new();
            apply_override(&mut t, &format!("s.{k}={}", value_text(v))).unwrap();
            assert_eq!(t["s"][k.as_str()], *v, "{k}");
        }
    }

    #[test]
    fn the_grid_is_a_cartesian_product_with_readable_names() {
        let grid = vec![
            (
                "agent.learning_rate".to_string(),
                vec![toml::Value::Float(0.001), toml::Value::Float(0.01)],
            ),
            (
                "agent.net_arch.hidden".to_string(),
                vec![toml::Value::Array(vec![
                    toml::Value::Integer(64),
                    toml::Value::Integer(64),
                ])],
            ),
            (
                "training.n_envs".to_string(),
                vec![toml::Value::Integer(1), toml::Value::Integer(2)],
            ),
        ];
        let v = variants(&grid);
        assert_eq!(v.len(), 4);
        assert_eq!(v[0].0, "learning_rate-0.001+hidden-64x64+n_envs-1");
        assert_eq!(v[3].0, "learning_rate-0.01+hidden-64x64+n_envs-2");
        assert_eq!(
            v[1].1,
            [
                "agent.learning_rate=0.001",
                "agent.net_arch.hidden=[64, 64]",
                "training.n_envs=2"
            ]
        );
        assert_eq!(variants(&[])[0].0, "default");
    }
}
