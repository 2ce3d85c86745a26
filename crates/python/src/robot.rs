//! `Robot`: a robot file's model and collision model, with batch forward kinematics,
//! Jacobians, inverse kinematics and self-collision over NumPy arrays (float64, one row per
//! configuration or pose), each batch computed with the GIL released.

use crate::arrays::{contiguous, new1, rows};
use crate::errors;
use armgym_collision::{place_into, self_collision, CollisionModel, CollisionScratch};
use armgym_kinematics::{
    fk, ik, jacobian, link_frames_into, IkMethod, IkOptions, IkStatus, Pose, Robot,
};
use nalgebra::{Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A robot (the native `armgym.Robot`).
#[pyclass(module = "armgym._armgym", name = "Robot")]
pub struct PyRobot {
    robot: Robot,
    model: CollisionModel,
    file: PathBuf,
}

/// A new array of `shape` whose data `fill` writes (row-major).
fn new_dyn<'py>(
    py: Python<'py>,
    shape: &[usize],
    fill: impl FnOnce(&mut [f64]),
) -> Bound<'py, PyArrayDyn<f64>> {
    let a = PyArrayDyn::<f64>::zeros(py, shape, false);
    // SAFETY: created just above, referenced nowhere else, C-contiguous.
    if let Ok(s) = unsafe { a.as_slice_mut() } {
        fill(s);
    }
    a
}

/// Target poses from `(N, 4, 4)` homogeneous matrices or `(N, 7)` rows `x, y, z, qw, qx, qy,
/// qz` (the `armgym ik` CSV columns; the quaternion normalised), or one of either.
fn poses(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Pose>, bool)> {
    let a = contiguous::<f64>(obj, "float64", "poses")?;
    let shape = a.shape().to_vec();
    let ro = a.readonly();
    let v = ro
        .as_slice()
        .map_err(|_| PyValueError::new_err("poses: array is not contiguous"))?;
    let (n, matrix, single) = match shape.as_slice() {
        [4, 4] => (1, true, true),
        [n, 4, 4] => (*n, true, false),
        [7] => (1, false, true),
        [n, 7] => (*n, false, false),
        _ => {
            return Err(PyValueError::new_err(format!(
                "poses: expected shape (N, 4, 4) matrices or (N, 7) rows x,y,z,qw,qx,qy,qz, got \
                 {shape:?}"
            )))
        }
    };
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        if matrix {
            let m = &v[16 * k..16 * (k + 1)];
            let r = Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
            let err = (r.transpose() * r - Matrix3::identity()).norm();
            if !err.is_finite() || err > 1e-6 || r.determinant() < 0.0 {
                return Err(PyValueError::new_err(format!(
                    "poses[{k}]: the 3×3 block is not a rotation (‖RᵀR − I‖ = {err:e})"
                )));
            }
            out.push(Pose::from_parts(
                Translation3::new(m[3], m[7], m[11]),
                Rotation3::from_matrix_unchecked(r),
            ));
        } else {
            let r = &v[7 * k..7 * (k + 1)];
            let q = Quaternion::new(r[3], r[4], r[5], r[6]);
            let norm = q.norm();
            if !norm.is_finite() || norm <= 1e-9 {
                return Err(PyValueError::new_err(format!(
                    "poses[{k}]: quaternion (qw,qx,qy,qz) has norm {norm}, cannot be normalised"
                )));
            }
            out.push(Pose::from_parts(
                Translation3::new(r[0], r[1], r[2]),
                UnitQuaternion::new_normalize(q).to_rotation_matrix(),
            ));
        }
    }
    Ok((out, single))
}

fn method(name: &str) -> PyResult<IkMethod> {
    Ok(match name {
        "lm" => IkMethod::LevenbergMarquardt,
        "nr" => IkMethod::NewtonRaphson,
        "gn" => IkMethod::GaussNewton,
        "jt" => IkMethod::JacobianTranspose,
        other => {
            return Err(PyValueError::new_err(format!(
                "method: expected \"lm\" (Levenberg–Marquardt), \"nr\" (Newton–Raphson), \"gn\" \
                 (Gauss–Newton) or \"jt\" (Jacobian transpose), got {other:?}"
            )))
        }
    })
}

fn status_name(s: IkStatus) -> &'static str {
    match s {
        IkStatus::Converged => "converged",
        IkStatus::NotConverged => "not_converged",
        IkStatus::JointLimit => "joint_limit",
        IkStatus::NonFiniteTarget => "non_finite_target",
        IkStatus::NonFiniteStart => "non_finite_start",
        IkStatus::NumericalFailure => "numerical_failure",
    }
}

#[pymethods]
impl PyRobot {
    /// `Robot.from_file(path)`: a robot file (DH table, limits, homes, colliders).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        errors::require_file(&path, "robot file")?;
        let (robot, model) = CollisionModel::load(&path).map_err(errors::collision)?;
        Ok(PyRobot {
            robot,
            model,
            file: path,
        })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// The file it was read from.
    #[getter]
    fn file(&self) -> PathBuf {
        self.file.clone()
    }

    /// Joint limits `(dof, 2)`: lower, upper (rad or m).
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let j = self.robot.joints();
        new_dyn(py, &[j.len(), 2], |s| {
            for (row, joint) in s.chunks_exact_mut(2).zip(j) {
                row.copy_from_slice(&joint.limits);
            }
        })
    }

    /// The named home configurations of the robot file.
    #[getter]
    fn homes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, q) in self.robot.homes() {
            d.set_item(name, PyArray1::from_slice(py, q.as_slice()))?;
        }
        Ok(d)
    }

    /// `fk(q)`: end-effector poses (world frame, tool included) as `(N, 4, 4)` homogeneous
    /// matrices for `(N, dof)` configurations, or `(4, 4)` for one `(dof,)`.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let n_j = self.robot.dof();
        let (q, n, single) = rows::<f64>(q, "float64", n_j, "q")?;
        let robot = &self.robot;
        let mut out = vec![0.0; 16 * n];
        py.detach(|| {
            for (k, m) in out.chunks_exact_mut(16).enumerate() {
                let p = fk(robot, &q[n_j * k..n_j * (k + 1)])?;
                let h = p.to_homogeneous();
                for r in 0..4 {
                    for c in 0..4 {
                        m[4 * r + c] = h[(r, c)];
                    }
                }
            }
            Ok(())
        })
        .map_err(errors::kinematics)?;
        let shape: Vec<usize> = if single { vec![4, 4] } else { vec![n, 4, 4] };
        Ok(new_dyn(py, &shape, |s| s.copy_from_slice(&out)).into_any())
    }

    /// `jacobian(q)`: geometric Jacobians (rows vx, vy, vz, ωx, ωy, ωz; world frame) as
    /// `(N, 6, dof)` for `(N, dof)` configurations, or `(6, dof)` for one.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let n_j = self.robot.dof();
        let (q, n, single) = rows::<f64>(q, "float64", n_j, "q")?;
        let robot = &self.robot;
        let mut out = vec![0.0; 6 * n_j * n];
        py.detach(|| {
            for (k, m) in out.chunks_exact_mut((6 * n_j).max(1)).enumerate() {
                let j = jacobian(robot, &q[n_j * k..n_j * (k + 1)])?;
                for r in 0..6 {
                    for c in 0..n_j {
                        m[n_j * r + c] = j[(r, c)];
                    }
                }
            }
            Ok(())
        })
        .map_err(errors::kinematics)?;
        let shape: Vec<usize> = if single {
            vec![6, n_j]
        } else {
            vec![n, 6, n_j]
        };
        Ok(new_dyn(py, &shape, |s| s.copy_from_slice(&out)).into_any())
    }

    /// `ik(poses, start, method="lm", max_iterations=100, tolerance=1e-30, waypoints=1,
    /// position_only=False, damping_bias=1e-4)`: numerical IK of `(N, 4, 4)` or `(N, 7)`
    /// target poses from `start` (one `(dof,)` configuration for all, or `(N, dof)`; within
    /// the joint limits). Returns a dict of arrays, one entry per pose: `q` (N, dof) the
    /// configuration reached (also when not converged), `success` (converged), `iterations`,
    /// `residual` (E = ½·eᵀ·W·e, the `armgym ik` CSV's `error` column), `position_error` (m),
    /// `orientation_error` (rad) and `status` (a name per pose).
    #[pyo3(signature = (poses, start, method="lm", max_iterations=100, tolerance=1e-30,
        waypoints=1, position_only=false, damping_bias=1e-4))]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        poses: &Bound<'py, PyAny>,
        start: &Bound<'py, PyAny>,
        method: &str,
        max_iterations: usize,
        tolerance: f64,
        waypoints: usize,
        position_only: bool,
        damping_bias: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n_j = self.robot.dof();
        let (targets, _) = self::poses(poses)?;
        let n = targets.len();
        let (q0, m, _) = rows::<f64>(start, "float64", n_j, "start")?;
        if m != 1 && m != n {
            return Err(PyValueError::new_err(format!(
                "start: expected one configuration for all poses or one per pose ({n}), got {m}"
            )));
        }
        for k in 0..m {
            for (i, j) in self.robot.joints().iter().enumerate() {
                let v = q0[n_j * k + i];
                if !j.within_limits(v) {
                    return Err(PyValueError::new_err(format!(
                        "start[{k}]: q{} = {v} is outside the joint limits [{}, {}]",
                        i + 1,
                        j.limits[0],
                        j.limits[1]
                    )));
                }
            }
        }
        let mut opts = IkOptions {
            method: self::method(method)?,
            max_iterations,
            tolerance,
            waypoints,
            damping_bias,
            ..IkOptions::default()
        };
        if position_only {
            opts = opts.position_only();
        }
        let robot = &self.robot;
        let results = py
            .detach(|| {
                targets
                    .iter()
                    .enumerate()
                    .map(|(k, t)| {
                        let s = if m == 1 { 0 } else { k };
                        ik(robot, t, &q0[n_j * s..n_j * (s + 1)], &opts)
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(errors::kinematics)?;
        let d = PyDict::new(py);
        d.set_item(
            "q",
            new_dyn(py, &[n, n_j], |s| {
                for (row, r) in s.chunks_exact_mut(n_j.max(1)).zip(&results) {
                    row.copy_from_slice(r.q.as_slice());
                }
            }),
        )?;
        d.set_item(
            "success",
            new1(py, n, |s: &mut [bool]| {
                s.iter_mut()
                    .zip(&results)
                    .for_each(|(x, r)| *x = r.converged)
            }),
        )?;
        d.set_item(
            "iterations",
            new1(py, n, |s: &mut [i64]| {
                s.iter_mut()
                    .zip(&results)
                    .for_each(|(x, r)| *x = i64::try_from(r.iterations).unwrap_or(i64::MAX))
            }),
        )?;
        let col = |f: fn(&armgym_kinematics::IkResult) -> f64| {
            new1(py, n, |s: &mut [f64]| {
                s.iter_mut().zip(&results).for_each(|(x, r)| *x = f(r))
            })
        };
        d.set_item("residual", col(|r| r.error))?;
        d.set_item("position_error", col(|r| r.position_error))?;
        d.set_item("orientation_error", col(|r| r.orientation_error))?;
        let names: Vec<&str> = results.iter().map(|r| status_name(r.status)).collect();
        d.set_item("status", names)?;
        Ok(d)
    }

    /// `self_collision(q)`: whether each `(N, dof)` configuration (or one `(dof,)`) collides
    /// with itself — any pair of the robot file's reduced pair list overlapping (bool array,
    /// or a bool for one).
    fn self_collision<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n_j = self.robot.dof();
        let (q, n, single) = rows::<f64>(q, "float64", n_j, "q")?;
        let (robot, model) = (&self.robot, &self.model);
        let hits = py
            .detach(|| {
                let mut scratch = CollisionScratch::default();
                (0..n)
                    .map(|k| {
                        link_frames_into(robot, &q[n_j * k..n_j * (k + 1)], &mut scratch.frames)?;
                        place_into(robot, model, &scratch.frames, &mut scratch.placed);
                        Ok(self_collision(&scratch.placed, &model.pairs).is_some())
                    })
                    .collect::<Result<Vec<bool>, _>>()
            })
            .map_err(errors::kinematics)?;
        if single {
            return Ok(hits[0].into_pyobject(py)?.to_owned().into_any());
        }
        Ok(new1(py, n, |s: &mut [bool]| s.copy_from_slice(&hits)).into_any())
    }
}
