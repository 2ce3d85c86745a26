//! `VecEnv`: N copies of one environment ([`armgym_env::VecEnv`]) stepped in parallel on
//! rayon's pool with the GIL released, autoreset in the same step (Gymnasium's `SAME_STEP`
//! mode: `next_obs` keeps each finished episode's final observation). Every output is a fresh
//! NumPy array written from Rust; the Python class `armgym.vector.ReachVectorEnv` builds the
//! Gymnasium dictionaries from them.

use crate::arrays::{new1, new2, rows};
use crate::{errors, options};
use armgym_env::{EnvSpec, StepBatch, VecEnv, ACTION_LEN, GOAL_LEN, OBS_LEN};
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::PathBuf;
use std::sync::Arc;

/// `observation`, `achieved_goal` and `desired_goal` arrays of a batch.
pub type ObsArrays<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<f32>>,
);

/// The three entries of observation rows (N × [`OBS_LEN`]) as fresh arrays:
/// `observation` (N × 6), `achieved_goal` (N × 3), `desired_goal` (N × 3).
pub fn split_obs<'py>(py: Python<'py>, flat: &[f32], n: usize) -> ObsArrays<'py> {
    let part = |range: std::ops::Range<usize>| {
        let w = range.len();
        new2(py, n, w, |s: &mut [f32]| {
            for (dst, row) in s.chunks_exact_mut(w).zip(flat.chunks_exact(OBS_LEN)) {
                dst.copy_from_slice(&row[range.clone()]);
            }
        })
    };
    (
        part(armgym_env::OBSERVATION),
        part(armgym_env::ACHIEVED_GOAL),
        part(armgym_env::DESIRED_GOAL),
    )
}

/// The environment's description for the Python side: robot, task, sizes, boxes, reward and
/// the configuration written out in full.
pub fn describe<'py>(py: Python<'py>, spec: &EnvSpec) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let task = spec.task();
    d.set_item("robot", spec.robot().name())?;
    d.set_item("task", task.name.as_str())?;
    d.set_item("dof", spec.robot().dof())?;
    d.set_item("max_steps", spec.config().max_steps)?;
    d.set_item("reward", spec.reward_kind().name())?;
    d.set_item("success_distance", spec.config().success_distance)?;
    d.set_item(
        "normalize_observations",
        spec.config().normalize_observations,
    )?;
    let b = |a: &armgym_collision::Aabb| -> ([f64; 3], [f64; 3]) { (a.min.into(), a.max.into()) };
    d.set_item("search_box", b(&task.search))?;
    d.set_item("target_box", b(&task.target))?;
    d.set_item("home", task.home.as_slice().to_vec())?;
    d.set_item("static_target", task.static_target())?;
    d.set_item("options", options::config_to_dict(py, spec.config())?)?;
    let (low, high) = obs_bounds(spec);
    d.set_item("obs_low", low.to_vec())?;
    d.set_item("obs_high", high.to_vec())?;
    Ok(d)
}

/// Bounds of every observation value, as observed (scaled when normalising): positions and
/// goals within the robot's reach of its base origin — `R = Σ (|a| + |d| + the largest
/// prismatic travel) + |tool offset|`, the triangle inequality over the DH chain — or inside
/// the Search box (which a target given to `reset` must lie in), velocities within `2R` per
/// step duration; widened by 1 % + 1 mm so that rounding to f32 stays inside.
pub fn obs_bounds(spec: &EnvSpec) -> ([f32; OBS_LEN], [f32; OBS_LEN]) {
    let robot = spec.robot();
    let reach: f64 = robot
        .joints()
        .iter()
        .map(|j| {
            let travel = match j.kind {
                armgym_kinematics::JointKind::Prismatic => j.limits[0].abs().max(j.limits[1].abs()),
                armgym_kinematics::JointKind::Revolute => 0.0,
            };
            j.a.abs() + j.d.abs() + travel
        })
        .sum::<f64>()
        + robot.tool().translation.vector.norm();
    let r = reach * 1.01 + 1e-3;
    let base = robot.base().translation.vector;
    let search = &spec.task().search;
    let lo = (base - nalgebra::Vector3::repeat(r)).inf(&search.min);
    let hi = (base + nalgebra::Vector3::repeat(r)).sup(&search.max);
    let vmax = nalgebra::Vector3::repeat(2.0 * r / spec.config().step_duration);
    let (mut low, mut high) = ([0.0f32; OBS_LEN], [0.0f32; OBS_LEN]);
    spec.encode(&lo, &(-vmax), &lo, &mut low);
    spec.encode(&hi, &vmax, &hi, &mut high);
    (low, high)
}

/// `compute_reward(achieved, desired)` of a spec on `(N, 3)` or `(3,)` goals; a scalar for
/// one pair.
pub fn compute_reward<'py>(
    py: Python<'py>,
    spec: &EnvSpec,
    achieved: &Bound<'py, PyAny>,
    desired: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, n, single) = rows::<f32>(achieved, "float32", GOAL_LEN, "achieved_goal")?;
    let (d, m, _) = rows::<f32>(desired, "float32", GOAL_LEN, "desired_goal")?;
    if n != m {
        return Err(PyValueError::new_err(format!(
            "compute_reward: achieved_goal has {n} rows, desired_goal {m}"
        )));
    }
    let mut out = vec![0.0f32; n];
    spec.compute_reward(&a, &d, &mut out).map_err(errors::env)?;
    if single {
        return Ok(f64::from(out[0]).into_pyobject(py)?.into_any());
    }
    Ok(new1(py, n, |s: &mut [f64]| {
        for (x, r) in s.iter_mut().zip(&out) {
            *x = f64::from(*r);
        }
    })
    .into_any())
}

/// N environments of one definition (the native half of `armgym.make_vec`).
#[pyclass(module = "armgym._armgym", name = "VecEnv")]
pub struct PyVecEnv {
    env: VecEnv,
    batch: StepBatch,
    actions: Vec<f32>,
    /// Reset (at construction or by a seeded reset) and not stepped since: the next unseeded
    /// reset returns these observations instead of drawing new targets.
    fresh: bool,
}

#[pymethods]
impl PyVecEnv {
    /// `VecEnv(robot_file, num_envs, seed=0, options=None)`: environment `i` has the random
    /// stream `(seed, i)`, the stream of environment `i` of `armgym train`'s batch.
    #[new]
    #[pyo3(signature = (robot_file, num_envs, seed=0, options=None))]
    fn new(
        robot_file: PathBuf,
        num_envs: usize,
        seed: u64,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err(
                "num_envs: expected at least 1, got 0",
            ));
        }
        let spec = options::spec(&robot_file, options)?;
        Ok(Self::with_spec(spec, num_envs, seed))
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.env.len()
    }

    /// The environment's description (robot, task, boxes, options in full).
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, self.env.spec())
    }

    /// `reset(seed=None) -> (observation, achieved_goal, desired_goal)`: with a seed, the
    /// environments start over with streams `(seed, i)` (as built with that seed); without,
    /// each draws a new target from its stream — except right after construction or a seeded
    /// reset, whose first observations are returned.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyTuple>> {
        let n = self.env.len();
        match seed {
            Some(s) => {
                *self = Self::with_spec(self.env.spec().clone(), n, s);
                self.env.observe(&mut self.batch.obs).map_err(errors::env)?;
            }
            None if self.fresh => self.env.observe(&mut self.batch.obs).map_err(errors::env)?,
            None => self.env.reset(&mut self.batch.obs).map_err(errors::env)?,
        }
        self.fresh = false;
        let (o, a, d) = split_obs(py, &self.batch.obs, n);
        PyTuple::new(py, [o.into_any(), a.into_any(), d.into_any()])
    }

    /// `step(actions)` with `(N, 3)` actions (clipped to [-1, 1]) → a tuple of NumPy arrays:
    /// `observation, achieved_goal, desired_goal` (after autoreset), `reward` (float64),
    /// `terminated`, `truncated`, `is_success`, `distance`, `ik_iterations`,
    /// `episode_length`, `episode_return`, `truncation` (int8: −1, or an index into
    /// `END_REASONS`), then the observation the step led to (`final_*`, before autoreset).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let n = self.env.len();
        let (a, rows_n, _) = rows::<f32>(actions, "float32", ACTION_LEN, "actions")?;
        if rows_n != n {
            return Err(PyValueError::new_err(format!(
                "actions: expected shape ({n}, {ACTION_LEN}), got {rows_n} rows"
            )));
        }
        self.actions = a;
        let (env, acts, batch) = (&mut self.env, &self.actions, &mut self.batch);
        py.detach(|| env.step(acts, batch)).map_err(errors::env)?;
        self.fresh = false;
        let b = &self.batch;
        let (o, ag, dg) = split_obs(py, &b.obs, n);
        let (fo, fag, fdg) = split_obs(py, &b.next_obs, n);
        let reward = new1(py, n, |s: &mut [f64]| {
            s.iter_mut()
                .zip(&b.reward)
                .for_each(|(x, r)| *x = f64::from(*r))
        });
        let term = new1(py, n, |s: &mut [bool]| s.copy_from_slice(&b.terminated));
        let trunc = new1(py, n, |s: &mut [bool]| s.copy_from_slice(&b.truncated));
        let info = &b.info;
        let success = new1(py, n, |s: &mut [bool]| {
            s.iter_mut().zip(info).for_each(|(x, i)| *x = i.is_success)
        });
        let distance = new1(py, n, |s: &mut [f64]| {
            s.iter_mut().zip(info).for_each(|(x, i)| *x = i.distance)
        });
        let iters = new1(py, n, |s: &mut [i64]| {
            s.iter_mut()
                .zip(info)
                .for_each(|(x, i)| *x = i64::from(i.ik_iterations))
        });
        let length = new1(py, n, |s: &mut [i64]| {
            s.iter_mut()
                .zip(info)
                .for_each(|(x, i)| *x = i64::from(i.episode_length))
        });
        let ret = new1(py, n, |s: &mut [f64]| {
            s.iter_mut()
                .zip(info)
                .for_each(|(x, i)| *x = i.episode_return)
        });
        let reason = new1(py, n, |s: &mut [i8]| {
            s.iter_mut()
                .zip(info)
                .for_each(|(x, i)| *x = i.truncation.map_or(-1, |r| r as i8))
        });
        let items: [Bound<'py, PyAny>; 15] = [
            o.into_any(),
            ag.into_any(),
            dg.into_any(),
            reward.into_any(),
            term.into_any(),
            trunc.into_any(),
            success.into_any(),
            distance.into_any(),
            iters.into_any(),
            length.into_any(),
            ret.into_any(),
            reason.into_any(),
            fo.into_any(),
            fag.into_any(),
            fdg.into_any(),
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

    /// Joint configurations `(N, dof)` (float64).
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.env.len();
        let dof = self.env.spec().robot().dof();
        new2(py, n, dof, |s: &mut [f64]| {
            for (i, row) in s.chunks_exact_mut(dof.max(1)).enumerate() {
                row.copy_from_slice(self.env.joints(i));
            }
        })
    }

    /// End-effector positions `(N, 3)` in metres (float64).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        new2(py, self.env.len(), 3, |s: &mut [f64]| {
            for (i, row) in s.chunks_exact_mut(3).enumerate() {
                row.copy_from_slice(&self.env.position(i));
            }
        })
    }

    /// Targets `(N, 3)` in metres (float64).
    fn goals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        new2(py, self.env.len(), 3, |s: &mut [f64]| {
            for (i, row) in s.chunks_exact_mut(3).enumerate() {
                row.copy_from_slice(&self.env.goal(i));
            }
        })
    }

    /// Steps the batch `steps` times with uniform random actions drawn in Rust (seeded), the
    /// GIL released throughout, and returns the seconds it took: the Rust-only rate for the
    /// benchmark script, with no Python in the loop.
    #[pyo3(signature = (steps, seed=0))]
    fn bench_rust(&mut self, py: Python<'_>, steps: usize, seed: u64) -> PyResult<f64> {
        let (env, batch) = (&mut self.env, &mut self.batch);
        let n = env.len();
        self.fresh = false;
        py.detach(|| {
            let mut rng = armgym_env::env_rng(seed, u64::MAX);
            let mut actions = vec![0.0f32; n * ACTION_LEN];
            let t = std::time::Instant::now();
            for _ in 0..steps {
                armgym_env::policy::random_actions(&mut rng, &mut actions);
                env.step(&actions, batch)?;
            }
            Ok(t.elapsed().as_secs_f64())
        })
        .map_err(errors::env)
    }
}

impl PyVecEnv {
    fn with_spec(spec: Arc<EnvSpec>, n: usize, seed: u64) -> PyVecEnv {
        PyVecEnv {
            env: VecEnv::new(spec, n, seed),
            batch: StepBatch::new(n),
            actions: vec![0.0; n * ACTION_LEN],
            fresh: true,
        }
    }
}
