//! `Policy`: a trained run's actor (`armgym.load_policy`), loaded as `armgym eval` loads it
//! ([`armgym_rl::run::load_policy_run`]: the resolved `config.toml`, the newest checkpoint, else
//! the final policy folder) and acting as it acts: the policy's mean action by default, or with
//! `deterministic=False` as SB3's `predict` default (`armgym eval --sample`: SAC samples; DDPG
//! and TD3 give their deterministic action either way).

use crate::arrays::{new2, rows};
use crate::options;
use armgym_rl::{ActorWeights, OffPolicyAlgorithm};
use numpy::PyArray2;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A trained policy (the native `armgym.Policy`). Burn's modules are not shared between
/// threads, so the object stays on the thread that loaded it.
#[pyclass(module = "armgym._armgym", name = "Policy", unsendable)]
pub struct PyPolicy {
    agent: Box<dyn OffPolicyAlgorithm>,
    actor: ActorWeights,
    run_dir: PathBuf,
    robot_file: PathBuf,
    environment: toml::Table,
}

#[pymethods]
impl PyPolicy {
    /// `Policy.load(run_dir, actor="auto")`: `actor` is `"auto"` (the run's delivered policy,
    /// as `armgym eval`'s default: the actor its validation chose, `policy/delivered.json`,
    /// else the Polyak-averaged actor, DDPG/TD3's target actor or SAC's averaged actor), `"online"` (the trained actor, as the thesis evaluated) or `"target"`.
    #[staticmethod]
    #[pyo3(signature = (run_dir, actor="auto"))]
    fn load(run_dir: PathBuf, actor: &str) -> PyResult<Self> {
        let choice = match actor {
            "auto" => None,
            "online" => Some(ActorWeights::Online),
            "target" => Some(ActorWeights::Target),
            other => {
                return Err(PyValueError::new_err(format!(
                    "actor: expected \"auto\", \"online\" or \"target\", got {other:?}"
                )))
            }
        };
        if !run_dir.is_dir() {
            return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
                "run directory {}: not a directory (expected one written by armgym train)",
                run_dir.display()
            )));
        }
        crate::errors::require_file(&run_dir.join("config.toml"), "run configuration")?;
        let armgym_rl::run::LoadedPolicy {
            resolved,
            agent,
            actor: acting,
            ..
        } = armgym_rl::run::load_policy_run(&run_dir, choice)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let robot_file = std::path::absolute(&resolved.experiment.robot_file)
            .unwrap_or_else(|_| resolved.experiment.robot_file.clone());
        let environment = match resolved.document.get("environment") {
            Some(toml::Value::Table(t)) => t.clone(),
            _ => toml::Table::new(),
        };
        Ok(PyPolicy {
            agent,
            actor: acting,
            run_dir,
            robot_file,
            environment,
        })
    }

    /// `predict(obs, deterministic=True)`: actions `(N, 3)` (float32) for flat observation
    /// rows `(N, 12)` or one `(12,)` (then `(3,)`), as `armgym eval` acts (`False`: as
    /// `armgym eval --sample`).
    #[pyo3(signature = (obs, deterministic=true))]
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
        deterministic: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let obs_dim = self.agent.obs_dim();
        let act_dim = self.agent.act_dim();
        let (flat, n, single) = rows::<f32>(obs, "float32", obs_dim, "obs")?;
        let mut actions = vec![0.0f32; n * act_dim];
        let r = if deterministic {
            self.agent.act(&flat, true, &mut actions)
        } else {
            self.agent.act_predict(&flat, &mut actions)
        };
        r.map_err(|e| PyRuntimeError::new_err(format!("predict: {e}")))?;
        let a: Bound<'py, PyArray2<f32>> =
            new2(py, n, act_dim, |s: &mut [f32]| s.copy_from_slice(&actions));
        if single {
            return a.call_method1("reshape", (act_dim,));
        }
        Ok(a.into_any())
    }

    /// The algorithm (`"TD3"`, `"DDPG"`, `"SAC"`).
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.agent.name()
    }

    /// Which actor acts: `"online"` or `"target"`.
    #[getter]
    fn actor(&self) -> &'static str {
        self.actor.name()
    }

    /// Values per observation row.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.agent.obs_dim()
    }

    /// The run directory.
    #[getter]
    fn run_dir(&self) -> PathBuf {
        self.run_dir.clone()
    }

    /// The run's robot file (absolute).
    #[getter]
    fn robot_file(&self) -> PathBuf {
        self.robot_file.clone()
    }

    /// The run's `[environment]` options in full, for `make(policy.robot_file, **options)`.
    #[getter]
    fn environment<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        options::table_to_dict(py, &self.environment)
    }
}
