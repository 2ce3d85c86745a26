//! Reading finished run directories for a report: their configuration (which group, which
//! thesis row), summary, prediction files and learning curve. A run directory without a
//! complete summary and prediction file — a run still going, killed, or half-written — is
//! skipped, never reported.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{io_err, Result, SweepError};
use crate::report::metric::{prediction_json_key, PREDICTION};
use crate::report::thesis::RowKey;
use crate::state::{self, Prediction, PREDICTION_FILE};

/// One value of a run; `censored` when the run never reached the criterion and the value is
/// the run's length (a lower bound on the first step at the criterion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Value {
    /// The value.
    pub x: f64,
    /// Right-censored at the end of the run.
    pub censored: bool,
}

/// One logged row of a learning curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// `time/total_timesteps`.
    pub step: f64,
    /// `rollout/success_rate`.
    pub success: f64,
    /// `rollout/ep_rew_mean`.
    pub reward: f64,
    /// `rollout/ep_len_mean`.
    pub length: f64,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// Its directory.
    pub dir: PathBuf,
    /// `training.seed`.
    pub seed: u64,
    /// `training.total_timesteps` of its configuration.
    pub total_timesteps: u64,
    /// The group's name (`experiment/variant` for a sweep's run).
    pub group: String,
    /// What identifies its group: the configuration without seed, threads and bookkeeping.
    pub group_key: String,
    /// The thesis row it compares with, when its robot, task and algorithm have one.
    pub row: RowKey,
    /// The algorithm as the thesis names it (`TD3 + HER`).
    pub algorithm: String,
    /// The test of the policy it delivers ([`delivered_prediction`]).
    pub delivered: Prediction,
    /// Its metrics by key (missing: not defined for this run, e.g. the reward from the
    /// criterion on when it never reached it, or a delivered policy not yet tested).
    pub values: BTreeMap<String, Value>,
    /// Its learning curve.
    pub curve: Vec<CurvePoint>,
}

/// Keys of a run's configuration that do not change its numbers, left out of its group key.
/// (`agent.actor_average_tau` changes only the delivered policy, which each run records.)
const NOT_IN_GROUP: [(&str, &str); 7] = [
    ("agent", "actor_average_tau"),
    ("training", "seed"),
    ("training", "threads"),
    ("training", "checkpoint_every"),
    ("training", "save_replay"),
    ("training", "eval_every"),
    ("training", "eval_episodes"),
];

/// The run directories under `roots` (a root may be one): folders with `config.toml` and
/// `summary.json`, sorted.
pub fn find_runs(roots: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for r in roots {
        if !r.is_dir() {
            return Err(SweepError::Input(format!(
                "{}: not a folder (expected a run directory or a folder of them)",
                r.display()
            )));
        }
        walk(r, &mut out)?;
    }
    out.sort();
    out.dedup();
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    if dir.join("config.toml").is_file() && dir.join("summary.json").is_file() {
        out.push(dir.to_path_buf());
        return Ok(());
    }
    let entries = std::fs::read_dir(dir).map_err(io_err(dir))?;
    let mut subs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    subs.sort();
    for s in subs {
        let name = s.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if matches!(
            name,
            "checkpoints" | "policy" | "tensorboard" | "predict" | "slurm"
        ) || name.starts_with('.')
        {
            continue;
        }
        walk(&s, out)?;
    }
    Ok(())
}

/// The group name of a run directory: `experiment/variant` for `…/<experiment>/<variant>/seed<S>`
/// (a sweep's layout), else the directory's own name.
pub fn group_name(dir: &Path) -> String {
    let parts: Vec<String> = dir
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let n = parts.len();
    let is_seed = |s: &str| {
        s.strip_prefix("seed")
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
    };
    if n >= 3 && is_seed(&parts[n - 1]) {
        return format!("{}/{}", parts[n - 3], parts[n - 2]);
    }
    parts.last().cloned().unwrap_or_default()
}

fn get<'a>(doc: &'a toml::Table, section: &str, key: &str) -> Option<&'a toml::Value> {
    doc.get(section)?.as_table()?.get(key)
}

/// Reads one run; `Ok(None)` (with the reason) when it is not complete.
///
/// # Errors
/// [`SweepError::Input`] when `config.toml` cannot be read or lacks the robot, task or
/// algorithm.
pub fn read_run(dir: &Path) -> Result<std::result::Result<RunRecord, String>> {
    let cfg_path = dir.join("config.toml");
    let text = std::fs::read_to_string(&cfg_path)
        .map_err(|e| SweepError::Input(format!("{}: cannot read: {e}", cfg_path.display())))?;
    let mut doc: toml::Table = toml::from_str(&text)
        .map_err(|e| SweepError::Input(format!("{}: {e}", cfg_path.display())))?;
    let need = |section: &str, key: &str| {
        get(&doc, section, key)
            .and_then(|v| v.as_str().map(str::to_string))
            .ok_or_else(|| {
                SweepError::Input(format!(
                    "{}: key `{section}.{key}`: expected a string",
                    cfg_path.display()
                ))
            })
    };
    let robot_file = need("robot", "file")?;
    let robot = Path::new(&robot_file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let task = need("environment", "task")?;
    let algorithm = need("agent", "algorithm")?.to_lowercase();
    let her = get(&doc, "agent", "her").is_some();
    let steps = get(&doc, "training", "total_timesteps")
        .and_then(toml::Value::as_integer)
        .unwrap_or(0)
        .max(0) as u64;
    let seed = get(&doc, "training", "seed")
        .and_then(toml::Value::as_integer)
        .unwrap_or(0)
        .max(0) as u64;
    let stops = get(&doc, "training", "stop_at_criterion")
        .and_then(toml::Value::as_bool)
        .unwrap_or(false);
    let Some(summary) = state::read_summary(dir, steps, stops) else {
        return Ok(Err(format!(
            "summary.json missing, unreadable or short of {steps} steps{}",
            if stops {
                " without reaching its criterion"
            } else {
                ""
            }
        )));
    };
    let Some(online) = state::read_prediction(&dir.join(PREDICTION_FILE), Prediction::Thesis)
    else {
        return Ok(Err(format!(
            "{PREDICTION_FILE} missing or incomplete (100 targets, seed {}, the trained actor \
             as SB3's predict)",
            state::PREDICTION_SEED
        )));
    };
    let delivered_test = delivered_prediction(&algorithm, dir);
    let delivered = state::read_prediction(&dir.join(delivered_test.file()), delivered_test);
    // The group key: the configuration without what does not change a run's numbers.
    for (s, k) in NOT_IN_GROUP {
        if let Some(t) = doc.get_mut(s).and_then(toml::Value::as_table_mut) {
            t.remove(k);
        }
    }
    doc.remove("logging");
    if let Some(t) = doc.get_mut("robot").and_then(toml::Value::as_table_mut) {
        t.insert("file".into(), toml::Value::String(robot.clone()));
    }
    let group_key = toml::to_string(&doc).unwrap_or_default();

    let curve = read_curve(&dir.join("progress.csv"));
    let mut values = BTreeMap::new();
    let mut put = |k: &str, x: Option<f64>, censored: bool| {
        if let Some(x) = x.filter(|x| x.is_finite()) {
            values.insert(k.to_string(), Value { x, censored });
        }
    };
    match summary.first_step_at_criterion {
        Some(s) => put("first_step", Some(s as f64), false),
        None => put("first_step", Some(summary.total_timesteps as f64), true),
    }
    // Wall time to the criterion, censored at the run's whole time where it was not reached.
    match summary.first_time_at_criterion_s {
        Some(t) => put("first_time", Some(t), false),
        None => put("first_time", Some(summary.elapsed_s), true),
    }
    put(
        "fraction_at_criterion",
        Some(summary.fraction_at_criterion),
        false,
    );
    put(
        "mean_reward_from_criterion",
        summary.mean_reward_from_criterion,
        false,
    );
    put(
        "mean_length_from_criterion",
        summary.mean_length_from_criterion,
        false,
    );
    let max_success = curve.iter().map(|p| p.success).fold(f64::NAN, f64::max);
    put("max_success", Some(max_success), false);
    put("final_success", summary.final_success_rate, false);
    put("wall_s", Some(summary.elapsed_s), false);
    put("steps_per_s", Some(summary.steps_per_s), false);
    for (prefix, p) in [
        ("predict", Some(&online)),
        ("predict_delivered", delivered.as_ref()),
    ] {
        let Some(p) = p else { continue };
        for m in PREDICTION {
            put(
                &format!("{prefix}.{}", m.key),
                p[prediction_json_key(m.key)].as_f64(),
                false,
            );
        }
    }
    let thesis_alg = crate::report::thesis::ALGORITHMS
        .iter()
        .find(|(a, h, _)| *a == algorithm && *h == her)
        .map(|(_, _, n)| n.to_string())
        .unwrap_or_else(|| algorithm.to_uppercase());
    Ok(Ok(RunRecord {
        dir: dir.to_path_buf(),
        seed,
        total_timesteps: steps,
        group: group_name(dir),
        group_key,
        row: RowKey {
            robot,
            task,
            algorithm,
            her,
        },
        algorithm: thesis_alg,
        delivered: delivered_test,
        values,
        curve,
    }))
}

/// The prediction test of the policy the run in `dir` of `algorithm` (lower case) delivers, as
/// `armgym eval` loads it by default: the actor its validation chose
/// (`policy/delivered.json`, [`armgym_rl::delivery`]; the trained actor's test is the thesis's
/// for DDPG and TD3, which act alike sampled or not, and the mean action's for SAC); else
/// DDPG's and TD3's target actor, SAC's averaged actor where its policy folder holds one
/// (`actor_target.bpk`), else SAC's trained actor's mean action. An unreadable
/// `delivered.json` counts as none here; `armgym eval` names it.
pub fn delivered_prediction(algorithm: &str, dir: &Path) -> Prediction {
    let sac = algorithm == "sac";
    if let Ok(Some(delivery)) = armgym_rl::delivery::read_delivery(dir) {
        return match delivery.weights() {
            Ok(armgym_rl::ActorWeights::Online) if sac => Prediction::MeanAction,
            Ok(armgym_rl::ActorWeights::Online) => Prediction::Thesis,
            _ => Prediction::TargetActor,
        };
    }
    Prediction::delivered(!sac || state::policy_has_average(dir) == Some(true))
}

/// The learning curve of a `progress.csv` (header names looked up; incomplete rows skipped).
pub fn read_curve(path: &Path) -> Vec<CurvePoint> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let mut lines = text.lines();
    let Some(header) = lines.next() else {
        return Vec::new();
    };
    let cols: Vec<&str> = header.split(',').collect();
    let col = |name: &str| cols.iter().position(|c| *c == name);
    let (Some(s), Some(sr), Some(rw), Some(ln)) = (
        col("time/total_timesteps"),
        col("rollout/success_rate"),
        col("rollout/ep_rew_mean"),
        col("rollout/ep_len_mean"),
    ) else {
        return Vec::new();
    };
    lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != cols.len() {
                return None;
            }
            Some(CurvePoint {
                step: f[s].parse().ok()?,
                success: f[sr].parse().ok()?,
                reward: f[rw].parse().ok()?,
                length: f[ln].parse().ok()?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_are_named_by_experiment_and_variant_or_by_folder() {
        assert_eq!(
            group_name(Path::new("results/sweeps/x/ur3_e1_td3/default/seed4")),
            "ur3_e1_td3/default"
        );
        assert_eq!(group_name(Path::new("results/ur3-td3-e1")), "ur3-td3-e1");
        assert_eq!(group_name(Path::new("a/b/seedling")), "seedling");
    }

    #[test]
    fn curves_skip_incomplete_rows_and_find_columns_by_name() {
        let dir = std::env::temp_dir().join(format!("armgym-curve-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("progress.csv");
        std::fs::write(
            &p,
            "time/total_timesteps,rollout/ep_len_mean,rollout/ep_rew_mean,rollout/success_rate\n\
             10,5,-1,0.5\n20,4,-0.5,0.75\n30,4",
        )
        .unwrap();
        let c = read_curve(&p);
        assert_eq!(c.len(), 2);
        assert_eq!(c[1].step, 20.0);
        assert_eq!(c[1].success, 0.75);
        assert_eq!(c[1].reward, -0.5);
        assert_eq!(c[1].length, 4.0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
