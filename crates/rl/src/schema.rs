//! The agents' part of an experiment file: `[agent]`, `[training]`, `[logging]`, and
//! `--set section.key=value` overrides.
//!
//! ```toml
//! [agent]
//! algorithm = "td3"          # "td3" | "ddpg" | "sac"
//! preset = "thesis"          # base values: "thesis" (the published runs, THESIS_CODE §2.1,
//!                            # the default) or "sb3" (SB3 2.2.1 defaults); keys below override
//! gamma = 0.95               # any key of Td3Config / DdpgConfig / SacConfig
//! learning_rate_schedule = "constant"   # or "linear": down to 0 at the last step
//! her = { n_sampled_goal = 4, goal_selection_strategy = "future" }   # optional
//! # her.relabel_terminated = true: relabelled transitions that reach their new goal are terminal
//! # (the environment's rule); default false, SB3 2.2.1's stored flag
//! [training]
//! total_timesteps = 100000
//! n_envs = 1
//! seed = 0
//! eval_every = 10000         # time steps between evaluations (0: none)
//! eval_episodes = 100
//! checkpoint_every = 10000   # time steps between checkpoints (0: only at the end)
//! threads = 1                # rayon threads: environments and critic heads (0: all cores)
//! log_interval = 10          # episodes between logged rows (SB3 log_interval)
//! criterion = 0.98           # success-rate criterion of the summary (default 0.98 E1, 0.80 E2)
//! save_replay = true         # replay buffer and running episodes in checkpoints: exact resume
//! stop_at_criterion = false  # end the run at the first logged row at the criterion
//! [logging]
//! dir = "results"
//! tensorboard = true
//! csv = true
//! view = true               # RUN_DIR/view.html of the policy's episodes at the end (armgym train)
//! ```
//!
//! Unknown keys are errors naming the key.

use std::path::PathBuf;

use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::algorithms::config::AgentConfig;
use crate::algorithms::OffPolicyAlgorithm;
use crate::{Ddpg, DdpgConfig, HerConfig, Sac, SacConfig, Td3, Td3Config};

/// The configured algorithm.
#[derive(Clone, Debug, PartialEq)]
pub enum AlgorithmConfig {
    /// TD3.
    Td3(Td3Config),
    /// DDPG.
    Ddpg(DdpgConfig),
    /// SAC.
    Sac(SacConfig),
}

impl AlgorithmConfig {
    /// The algorithm's short name (`td3`, `ddpg`, `sac`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Td3(_) => "td3",
            Self::Ddpg(_) => "ddpg",
            Self::Sac(_) => "sac",
        }
    }

    /// A fresh agent.
    pub fn build(
        &self,
        obs_dim: usize,
        act_dim: usize,
        seed: u64,
        device: &Device,
    ) -> crate::Result<Box<dyn OffPolicyAlgorithm>> {
        Ok(match self {
            Self::Td3(c) => Box::new(Td3::new(c.clone(), obs_dim, act_dim, seed, device)?),
            Self::Ddpg(c) => Box::new(Ddpg::new(c.clone(), obs_dim, act_dim, seed, device)?),
            Self::Sac(c) => Box::new(Sac::new(c.clone(), obs_dim, act_dim, seed, device)?),
        })
    }
}

/// `[training]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainingConfig {
    /// Environment steps in all (summed over copies). 100 000.
    pub total_timesteps: u64,
    /// Environment copies stepped together. 1 (the published runs).
    pub n_envs: usize,
    /// Seed of networks, exploration, environments and replay sampling. 0.
    pub seed: u64,
    /// Steps between evaluations on fresh targets (0: none). 10 000.
    pub eval_every: u64,
    /// Episodes (targets) per evaluation. 100.
    pub eval_episodes: usize,
    /// Steps between checkpoints (0: only at the end). 10 000.
    pub checkpoint_every: u64,
    /// Threads of rayon's pool, which steps the environments and trains the critic heads side by
    /// side (0: rayon's default, all cores). Default 1; the thesis experiments set 2, a few per
    /// cent faster on the 2-vCPU machine (the heads' parallel critic step gains a little more
    /// than the serial parts lose, results/bench/train.md). The numbers do not depend on it.
    pub threads: usize,
    /// Finished episodes between logged rows (SB3 `log_interval`, the published runs: 10).
    pub log_interval: u64,
    /// Success-rate criterion of the summary; default 0.98 for E1, 0.80 for E2.
    pub criterion: Option<f64>,
    /// Save the replay buffer (its filled rows) and the running episodes in every checkpoint,
    /// so that a resumed run is exactly the uninterrupted one. true. About 130 bytes per stored
    /// transition of E1/E2 (13 MB after 100 000 steps); false keeps checkpoints small, and a
    /// resume then starts with an empty buffer and new episodes.
    pub save_replay: bool,
    /// End the run at the first logged row whose success rate (the last 100 episodes) is at
    /// the criterion, after that round's updates, instead of at `total_timesteps`, which
    /// stays the limit. false (the published runs train their full length).
    pub stop_at_criterion: bool,
}

impl Default for TrainingConfig {
    fn default() -> Self {
        Self {
            total_timesteps: 100_000,
            n_envs: 1,
            seed: 0,
            eval_every: 10_000,
            eval_episodes: 100,
            checkpoint_every: 10_000,
            threads: 1,
            log_interval: 10,
            criterion: None,
            save_replay: true,
            stop_at_criterion: false,
        }
    }
}

/// `[logging]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoggingConfig {
    /// Root of run directories: `<dir>/<experiment>/<run-id>/`. `results`.
    pub dir: PathBuf,
    /// Write TensorBoard event files. true.
    pub tensorboard: bool,
    /// Write `progress.csv` and `eval.csv`. true.
    pub csv: bool,
    /// After training, write `view.html`: a 3-D view of the delivered policy's episodes on
    /// `training.eval_episodes` evaluation targets (`armgym view RUN_DIR`). true.
    pub view: bool,
}

impl Default for LoggingConfig {
    fn default() -> Self {
        Self {
            dir: PathBuf::from("results"),
            tensorboard: true,
            csv: true,
            view: true,
        }
    }
}

/// Everything the agents read from an experiment file.
#[derive(Clone, Debug, PartialEq)]
pub struct RunConfig {
    /// The algorithm and its settings.
    pub algorithm: AlgorithmConfig,
    /// Hindsight experience replay, when configured.
    pub her: Option<HerConfig>,
    /// `[training]`.
    pub training: TrainingConfig,
    /// `[logging]`.
    pub logging: LoggingConfig,
}

fn overlay<T: Serialize + serde::de::DeserializeOwned>(
    base: T,
    keys: &toml::Table,
) -> Result<T, String> {
    let base = match toml::Value::try_from(base).map_err(|e| e.to_string())? {
        toml::Value::Table(t) => t,
        _ => unreachable!("configurations are tables"),
    };
    let with = |given: &mut dyn Iterator<Item = (&String, &toml::Value)>| {
        let mut table = base.clone();
        for (k, v) in given {
            table.insert(k.clone(), v.clone());
        }
        toml::Value::Table(table).try_into::<T>()
    };
    with(&mut keys.iter()).map_err(|e: toml::de::Error| {
        let message = e.message().trim_end().to_string();
        // serde names unknown keys but not mistyped ones: find the key that fails alone.
        match keys
            .iter()
            .find(|kv| with(&mut std::iter::once(*kv)).is_err())
        {
            Some((k, _)) if !message.contains(&format!("`{k}`")) => format!("key `{k}`: {message}"),
            _ => message,
        }
    })
}

fn section<T: serde::de::DeserializeOwned + Serialize + Default>(
    sections: &toml::Table,
    name: &str,
) -> Result<T, String> {
    match sections.get(name) {
        None => Ok(T::default()),
        Some(toml::Value::Table(t)) => {
            overlay(T::default(), t).map_err(|e| format!("[{name}]: {e}"))
        }
        Some(_) => Err(format!("[{name}] must be a table")),
    }
}

/// An algorithm's `[agent]` keys over its preset (the thesis's values or SB3's defaults),
/// range-checked: the one path every algorithm's configuration is read through.
fn agent_config<C: AgentConfig>(
    thesis: bool,
    keys: &toml::Table,
    algorithm: &str,
) -> Result<C, String> {
    let base = if thesis { C::thesis() } else { C::default() };
    let c: C = overlay(base, keys).map_err(|e| format!("[agent] ({algorithm}): {e}"))?;
    AgentConfig::validate(&c).map_err(|e| format!("[agent]: {e}"))?;
    Ok(c)
}

impl RunConfig {
    /// Reads the `agent`, `training` and `logging` sections (as kept by
    /// `armgym_env::Experiment::agent_sections`).
    ///
    /// # Errors
    /// A message naming the section and key that is unknown, mistyped or out of range.
    pub fn from_sections(sections: &toml::Table) -> Result<Self, String> {
        let agent = match sections.get("agent") {
            None => toml::Table::new(),
            Some(toml::Value::Table(t)) => t.clone(),
            Some(_) => return Err("[agent] must be a table".into()),
        };
        let mut keys = agent.clone();
        let algorithm = match keys.remove("algorithm") {
            None => "td3".to_string(),
            Some(toml::Value::String(s)) => s,
            Some(v) => return Err(format!("agent.algorithm: expected a string, got {v}")),
        };
        let preset = match keys.remove("preset") {
            None => "thesis".to_string(),
            Some(toml::Value::String(s)) => s,
            Some(v) => return Err(format!("agent.preset: expected a string, got {v}")),
        };
        let her = match keys.remove("her") {
            None => None,
            Some(v) => Some(
                v.try_into::<HerConfig>()
                    .map_err(|e| format!("agent.her: {}", e.message().trim_end()))?,
            ),
        };
        let thesis = match preset.as_str() {
            "thesis" => true,
            "sb3" => false,
            other => {
                return Err(format!(
                    "agent.preset: expected \"thesis\" or \"sb3\", got \"{other}\""
                ))
            }
        };
        let algorithm = match algorithm.as_str() {
            "td3" => AlgorithmConfig::Td3(agent_config(thesis, &keys, "td3")?),
            "ddpg" => AlgorithmConfig::Ddpg(agent_config(thesis, &keys, "ddpg")?),
            "sac" => AlgorithmConfig::Sac(agent_config(thesis, &keys, "sac")?),
            other => {
                return Err(format!(
                    "agent.algorithm: expected \"td3\", \"ddpg\" or \"sac\", got \"{other}\""
                ))
            }
        };
        let training: TrainingConfig = section(sections, "training")?;
        if training.n_envs == 0 {
            return Err("training.n_envs: must be at least 1".into());
        }
        if training.log_interval == 0 {
            return Err("training.log_interval: must be at least 1".into());
        }
        if training.eval_every > 0 && training.eval_episodes == 0 {
            return Err("training.eval_episodes: must be at least 1".into());
        }
        Ok(Self {
            algorithm,
            her,
            training,
            logging: section(sections, "logging")?,
        })
    }
}

/// Applies `section.key=value` (value parsed as a TOML value, else taken as a string) to a
/// whole experiment document; nested keys (`agent.her.n_sampled_goal=8`) create tables.
///
/// # Errors
/// A message naming the override when it has no `=` or no dotted key, or descends into a
/// key that is not a table.
pub fn apply_override(doc: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| format!("--set {assignment}: expected section.key=value"))?;
    let key = key.trim();
    let path: Vec<&str> = key.split('.').map(str::trim).collect();
    if path.len() < 2 || path.iter().any(|p| p.is_empty()) {
        return Err(format!("--set {assignment}: expected section.key=value"));
    }
    let value = value.trim();
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let mut table = doc;
    for part in &path[..path.len() - 1] {
        let entry = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(format!("--set {assignment}: `{part}` is not a table")),
        };
    }
    table.insert(path[path.len() - 1].to_string(), parsed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LrSchedule;

    fn parse(text: &str) -> Result<RunConfig, String> {
        RunConfig::from_sections(&toml::from_str(text).unwrap())
    }

    #[test]
    fn defaults_are_the_thesis_td3() {
        let c = parse("").unwrap();
        assert_eq!(c.algorithm, AlgorithmConfig::Td3(Td3Config::thesis()));
        assert!(c.her.is_none());
        assert_eq!(c.training, TrainingConfig::default());
    }

    #[test]
    fn keys_override_and_unknown_keys_are_named() {
        let c = parse(
            "[agent]\nalgorithm = \"ddpg\"\nn_critics = 2\nher = { n_sampled_goal = 8 }\n\
             [training]\nseed = 3\n",
        )
        .unwrap();
        match c.algorithm {
            AlgorithmConfig::Ddpg(d) => {
                assert_eq!(d.n_critics, 2);
                assert_eq!(d.gamma, 0.95);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(c.her.unwrap().n_sampled_goal, 8);
        assert_eq!(c.training.seed, 3);
        let e = parse("[agent]\nalgorithm = \"td3\"\ngamam = 0.9\n").unwrap_err();
        assert!(e.contains("gamam"), "{e}");
        let e = parse("[training]\nsteps = 5\n").unwrap_err();
        assert!(e.contains("steps"), "{e}");
        let e = parse("[logging]\ntb = true\n").unwrap_err();
        assert!(e.contains("tb"), "{e}");
        let e = parse("[agent]\nalgorithm = \"ppo\"\n").unwrap_err();
        assert!(e.contains("ppo"), "{e}");
        let e = parse("[agent]\nher = { k = 4 }\n").unwrap_err();
        assert!(e.contains('k'), "{e}");
    }

    #[test]
    fn mistyped_keys_are_named() {
        for (text, key, expected) in [
            (
                "[agent]\ngamma = \"x\"\ntau = 0.01\n",
                "[agent] (td3): key `gamma`",
                "f64",
            ),
            (
                "[agent]\nalgorithm = \"sac\"\nlearning_rate_schedule = \"cosine\"\n",
                "[agent] (sac): key `learning_rate_schedule`",
                "`constant` or `linear`",
            ),
            (
                "[training]\nseed = 1\nthreads = -2\n",
                "[training]: key `threads`",
                "usize",
            ),
            ("[logging]\ncsv = 3\n", "[logging]: key `csv`", "boolean"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.starts_with(key), "{e}");
            assert!(e.contains(expected), "{e}");
        }
        assert!(parse("[training]\nseed = 1\n").is_ok());
        assert!(!parse("[logging]\ncsv = false\n").unwrap().logging.csv);
        assert!(parse("").unwrap().logging.view);
        assert!(!parse("[logging]\nview = false\n").unwrap().logging.view);
        let e = parse("[logging]\nview = \"no\"\n").unwrap_err();
        assert!(
            e.starts_with("[logging]: key `view`") && e.contains("boolean"),
            "{e}"
        );
        let linear = parse("[agent]\nlearning_rate_schedule = \"linear\"\n").unwrap();
        match linear.algorithm {
            AlgorithmConfig::Td3(c) => assert_eq!(c.learning_rate_schedule, LrSchedule::Linear),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn overrides_parse_toml_values() {
        let mut doc: toml::Table = toml::from_str("[training]\nseed = 1\n").unwrap();
        apply_override(&mut doc, "training.seed=7").unwrap();
        apply_override(&mut doc, "agent.train_freq=[1, \"episode\"]").unwrap();
        apply_override(&mut doc, "agent.algorithm=sac").unwrap();
        apply_override(&mut doc, "agent.her.n_sampled_goal=2").unwrap();
        let c = RunConfig::from_sections(&doc).unwrap();
        assert_eq!(c.training.seed, 7);
        assert!(matches!(c.algorithm, AlgorithmConfig::Sac(_)));
        assert_eq!(c.her.unwrap().n_sampled_goal, 2);
        assert!(apply_override(&mut doc, "seed=3").is_err());
        assert!(apply_override(&mut doc, "training.seed").is_err());
    }
}
