//! A minimal reader of experiment files: the robot and the environment.
//!
//! ```toml
//! [robot]
//! file = "robots/ur3.toml"     # relative: to the current directory, else to the experiment
//!                              # file's directory or the nearest ancestor holding it
//! [environment]                # optional: an EnvConfig (see armgym_env::config); defaults
//! task = "e1"
//! step_size = 0.04
//! [environment.ik]
//! preset = "thesis"
//! ```
//!
//! An optional `[task]` gives the task inline instead (see [`crate::task::INLINE_TASK_KEY`]).
//! The sections `agent`, `training` and `logging` belong to the agents and are not read here
//! (they are kept raw in [`Experiment::agent_sections`]); any other top-level key is an error.

use crate::config::EnvConfig;
use crate::spec::EnvSpec;
use crate::task::{load_robot_with_tasks, parse_error, InlineTask, INLINE_TASK_KEY};
use crate::EnvError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Top-level sections this reader leaves to the agents.
pub const AGENT_SECTIONS: &[&str] = &["agent", "training", "logging"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    robot: RobotSection,
    #[serde(default)]
    environment: EnvConfig,
    task: Option<toml::Table>,
    agent: Option<toml::Value>,
    training: Option<toml::Value>,
    logging: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    file: PathBuf,
}

/// An experiment file's robot and environment.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The experiment file.
    pub file: PathBuf,
    /// The robot file, resolved.
    pub robot_file: PathBuf,
    /// The `[environment]` section (defaults where absent).
    pub environment: EnvConfig,
    /// The `agent`, `training` and `logging` sections as written, for the agents' reader.
    pub agent_sections: toml::Table,
    /// An inline task (`[task]`, see [`crate::task::INLINE_TASK_KEY`]) used instead of the
    /// robot file's `[tasks.NAME]`; parsed when the environment is built.
    pub task: Option<toml::Table>,
}

impl Experiment {
    /// Reads an experiment file.
    ///
    /// # Errors
    /// [`EnvError::Io`]; as [`Experiment::parse`].
    pub fn load(path: &Path) -> Result<Experiment, EnvError> {
        let text = std::fs::read_to_string(path).map_err(|source| EnvError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Experiment::parse(&text, path)
    }

    /// Parses experiment text; `file` names it in messages and anchors a relative robot path.
    ///
    /// # Errors
    /// [`EnvError::Parse`] for invalid TOML, a missing `[robot] file`, or an unknown or
    /// mistyped key (naming the section and line); [`EnvError::Invalid`] for an environment
    /// value out of range (key `environment.…`) or a robot file that does not exist (key
    /// `robot.file`).
    pub fn parse(text: &str, file: &Path) -> Result<Experiment, EnvError> {
        let spec: ExperimentFile = toml::from_str(text).map_err(|e| parse_error(file, text, &e))?;
        spec.environment.validate(file, "environment")?;
        let robot_file = resolve(&spec.robot.file, file).ok_or_else(|| EnvError::Invalid {
            file: file.to_path_buf(),
            key: "robot.file".into(),
            expected: format!(
                "an existing robot file (relative paths: to the current directory or to the \
                 experiment file's directory or an ancestor of it), got {}",
                spec.robot.file.display()
            ),
        })?;
        let mut agent_sections = toml::Table::new();
        for (k, v) in [
            ("agent", spec.agent),
            ("training", spec.training),
            ("logging", spec.logging),
        ] {
            if let Some(v) = v {
                agent_sections.insert(k.to_string(), v);
            }
        }
        Ok(Experiment {
            file: file.to_path_buf(),
            robot_file,
            environment: spec.environment,
            agent_sections,
            task: spec.task,
        })
    }

    /// The environment's definition: the inline `[task]` if there is one, else the robot
    /// file's task `environment.task`, with this configuration.
    ///
    /// # Errors
    /// As [`EnvSpec::load`] and [`InlineTask::parse`]; [`EnvError::Invalid`] (key `task.name`)
    /// when the inline task is not the one `environment.task` names.
    pub fn spec(&self) -> Result<EnvSpec, EnvError> {
        let Some(table) = &self.task else {
            return EnvSpec::load(&self.robot_file, self.environment.clone());
        };
        let (robot, mut model, _) = load_robot_with_tasks(&self.robot_file)?;
        let inline = InlineTask::parse(&robot, &self.file, table)?;
        if inline.task.name != self.environment.task {
            return Err(EnvError::Invalid {
                file: self.file.clone(),
                key: format!("{INLINE_TASK_KEY}.name"),
                expected: format!(
                    "the task named by environment.task (\"{}\"), got \"{}\"",
                    self.environment.task, inline.task.name
                ),
            });
        }
        inline.apply_pairs(&mut model, &self.file)?;
        EnvSpec::new(robot, model, inline.task, self.environment.clone())
    }
}

/// `p` if absolute; else `./p` if it exists, else `dir/p` for the experiment file's directory
/// and each of its ancestors, nearest first.
fn resolve(p: &Path, experiment: &Path) -> Option<PathBuf> {
    if p.is_absolute() {
        return p.is_file().then(|| p.to_path_buf());
    }
    if p.is_file() {
        return Some(p.to_path_buf());
    }
    let dir = experiment.parent()?;
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    dir.ancestors().map(|d| d.join(p)).find(|c| c.is_file())
}
