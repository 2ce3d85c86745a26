//! `Env`: one environment ([`armgym_env::Env`]) with an explicit reset — the native half of
//! `armgym.make`. A step builds Gymnasium's whole return value here (the observation dict of
//! three fresh arrays, reward, flags, info dict), so that the Python class adds one call.

use crate::arrays::rows;
use crate::options;
use crate::vec_env::{compute_reward, describe};
use armgym_env::{Env, OBS_LEN};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use pyo3::{intern, IntoPyObjectExt};
use std::path::PathBuf;

/// One environment of a definition (the native half of `armgym.make`).
#[pyclass(module = "armgym._armgym", name = "Env")]
pub struct PyEnv {
    env: Env,
    index: u64,
    /// Reset and not stepped since construction or a seeded reset (see `reset`).
    fresh: bool,
}

/// The observation dict `{observation, achieved_goal, desired_goal}` of one row.
fn obs_dict<'py>(py: Python<'py>, obs: &[f32; OBS_LEN]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        intern!(py, "observation"),
        PyArray1::from_slice(py, &obs[armgym_env::OBSERVATION]),
    )?;
    d.set_item(
        intern!(py, "achieved_goal"),
        PyArray1::from_slice(py, &obs[armgym_env::ACHIEVED_GOAL]),
    )?;
    d.set_item(
        intern!(py, "desired_goal"),
        PyArray1::from_slice(py, &obs[armgym_env::DESIRED_GOAL]),
    )?;
    Ok(d)
}

/// The action as three f32 values: a float32 array directly, anything else through NumPy.
fn action3(a: &Bound<'_, PyAny>) -> PyResult<[f32; 3]> {
    if let Ok(arr) = a.extract::<PyReadonlyArray1<'_, f32>>() {
        if let Ok([x, y, z]) = arr.as_slice() {
            return Ok([*x, *y, *z]);
        }
    }
    let (v, n, single) = rows::<f32>(a, "float32", armgym_env::ACTION_LEN, "action")?;
    if !single || n != 1 {
        return Err(PyValueError::new_err(format!(
            "action: expected shape (3,), got {n} rows"
        )));
    }
    Ok([v[0], v[1], v[2]])
}

#[pymethods]
impl PyEnv {
    /// `Env(robot_file, seed=0, index=0, options=None)`: environment `index` of a batch
    /// seeded with `seed` (the same random stream as copy `index` of `VecEnv(.., seed)`).
    #[new]
    #[pyo3(signature = (robot_file, seed=0, index=0, options=None))]
    fn new(
        robot_file: PathBuf,
        seed: u64,
        index: u64,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let spec = options::spec(&robot_file, options)?;
        Ok(PyEnv {
            env: Env::new(spec, seed, index),
            index,
            fresh: true,
        })
    }

    /// The environment's description (robot, task, boxes, options in full).
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, self.env.spec())
    }

    /// `reset(seed=None, target=None) -> obs dict`. A seed restarts the random stream
    /// `(seed, index)` (as built with it); without one a new target is drawn — except right
    /// after construction or a seeded reset, whose first observation is returned, so that
    /// `Env(.., seed=s).reset()` equals `reset(seed=s)`. `target` (x, y, z in metres) sets
    /// the target instead of drawing one; it must lie in the task's Search box (the arm cannot
    /// move outside it).
    #[pyo3(signature = (seed=None, target=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
        target: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some(s) = seed {
            self.env = Env::new(self.env.spec().clone(), s, self.index);
            self.fresh = true;
        }
        let obs = match target {
            Some(t) => {
                let search = &self.env.spec().task().search;
                if !search.contains(&nalgebra::Vector3::from(t)) {
                    return Err(PyValueError::new_err(format!(
                        "target: expected a point of the Search box [{:?}, {:?}] (m), got {t:?}",
                        <[f64; 3]>::from(search.min),
                        <[f64; 3]>::from(search.max)
                    )));
                }
                self.env.reset_with_target(t)
            }
            None if self.fresh => self.env.observation(),
            None => self.env.reset(),
        };
        self.fresh = false;
        obs_dict(py, &obs)
    }

    /// `step(action) -> (obs, reward, terminated, truncated, info)` with Gymnasium's
    /// meaning; the action (3 values) is clipped to [-1, 1]. `info`: `is_success`,
    /// `distance` (m), `ik_iterations`, `episode_length`, `episode_return`,
    /// `truncation_reason` (a name of `END_REASONS`, or None).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let a = action3(action)?;
        // One step is a few microseconds of IK: releasing the GIL would cost more than it
        // frees, so a single environment keeps it (the vector environment releases it).
        let s = self.env.step(a);
        self.fresh = false;
        let info = PyDict::new(py);
        info.set_item(intern!(py, "is_success"), s.info.is_success)?;
        info.set_item(intern!(py, "distance"), s.info.distance)?;
        info.set_item(intern!(py, "ik_iterations"), s.info.ik_iterations)?;
        info.set_item(intern!(py, "episode_length"), s.info.episode_length)?;
        info.set_item(intern!(py, "episode_return"), s.info.episode_return)?;
        info.set_item(
            intern!(py, "truncation_reason"),
            s.info.truncation.map(|r| r.name()),
        )?;
        let items: [Bound<'py, PyAny>; 5] = [
            obs_dict(py, &s.obs)?.into_any(),
            f64::from(s.reward).into_bound_py_any(py)?,
            s.terminated.into_bound_py_any(py)?,
            s.truncated.into_bound_py_any(py)?,
            info.into_any(),
        ];
        PyTuple::new(py, items)
    }

    /// `compute_reward(achieved_goal, desired_goal)` for `(N, 3)` batches (float64 array) or
    /// one pair (float): the step's reward formula on observation values, for HER.
    fn compute_reward<'py>(
        &self,
        py: Python<'py>,
        achieved_goal: &Bound<'py, PyAny>,
        desired_goal: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        compute_reward(py, self.env.spec(), achieved_goal, desired_goal)
    }

    /// Joint configuration (float64, dof values).
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.env.joints())
    }

    /// End-effector position (m).
    fn position(&self) -> [f64; 3] {
        self.env.position()
    }

    /// Target (m).
    fn goal(&self) -> [f64; 3] {
        self.env.goal()
    }

    /// Runs `actions.shape[0]` steps in Rust with the rows of `actions` (float32 `(T, 3)`),
    /// resetting after every episode end, and returns the seconds the steps took: the Rust
    /// side of the one-environment overhead benchmark (the same steps `step` takes from
    /// Python on the same seed and actions).
    fn bench_rust(&mut self, py: Python<'_>, actions: &Bound<'_, PyAny>) -> PyResult<f64> {
        let (a, n, _) = rows::<f32>(actions, "float32", armgym_env::ACTION_LEN, "actions")?;
        let env = &mut self.env;
        self.fresh = false;
        let secs = py.detach(|| {
            let t = std::time::Instant::now();
            for k in 0..n {
                let s = env.step([a[3 * k], a[3 * k + 1], a[3 * k + 2]]);
                if s.terminated || s.truncated {
                    env.reset();
                }
            }
            t.elapsed().as_secs_f64()
        });
        Ok(secs)
    }
}
