//! Numerical inverse kinematics (thesis 3.5.2, 5.3.3): one driver, four update rules.
//!
//! The driver ([`ik()`]) walks intermediate waypoints (LERP of the position, SLERP of the
//! orientation) from the start pose to the target, iterates the chosen update rule at each,
//! keeps joints inside their limits the way the thesis does (a joint whose update would leave
//! its range keeps its last valid value), and reports what happened in an [`IkResult`].
//! The update rules live one per file: [`jt`], [`nr`], [`gn`], [`lm`].

pub mod gn;
pub mod jt;
pub mod lm;
pub mod nr;

use crate::pose::angle_axis;
use crate::{
    jacobian_from_frames, link_frames_into, pose_error, Frames, JointVector, KinematicsError, Pose,
    Robot, MAX_JOINTS,
};
use nalgebra::{SVector, Translation3, UnitQuaternion, Vector6};
use std::path::PathBuf;

/// Joint-space step of an update rule (only the first `n` entries are meaningful).
pub type Step = SVector<f64, MAX_JOINTS>;

/// Which update rule the solver iterates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IkMethod {
    /// Jacobian transpose with Buss's step length (Eq. 3.26–3.27).
    JacobianTranspose,
    /// Newton–Raphson with the Moore–Penrose pseudo-inverse (Eq. 3.28).
    NewtonRaphson,
    /// Gauss–Newton on the normal equations (Eq. 3.29), minimum-norm when they are singular.
    GaussNewton,
    /// Levenberg–Marquardt with Sugihara's damping `W_n = E·I + w̃·I` (Eq. 3.30–3.32).
    #[default]
    LevenbergMarquardt,
}

/// Settings of a solve. `Default` is LM, 100 iterations per waypoint, E < 1e-30, W_e = I,
/// a single waypoint (straight to the target), damping bias 1e-4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Update rule.
    pub method: IkMethod,
    /// Most updates per waypoint.
    pub max_iterations: usize,
    /// Converged when `E = ½·eᵀ·W_e·e` is strictly below this.
    pub tolerance: f64,
    /// Diagonal of W_e (x, y, z, rx, ry, rz), each ≥ 0; `[1,1,1,0,0,0]` solves position only.
    pub weights: [f64; 6],
    /// Number of waypoints including the start (as the thesis's `linspace(0, 1, W)`); 1 goes
    /// straight to the target. The thesis's environment uses 5.
    pub waypoints: usize,
    /// Sugihara's bias w̃ in the LM damping (1e-4 in the thesis).
    pub damping_bias: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            method: IkMethod::LevenbergMarquardt,
            max_iterations: 100,
            tolerance: 1e-30,
            weights: [1.0; 6],
            waypoints: 1,
            damping_bias: 1e-4,
        }
    }
}

impl IkOptions {
    /// The thesis environment's settings: LM, 5 waypoints, 100 iterations each, E < 1e-30.
    pub fn thesis_env() -> Self {
        IkOptions {
            waypoints: 5,
            ..IkOptions::default()
        }
    }

    /// The same options solving for position only (W_e = diag(1,1,1,0,0,0)).
    pub fn position_only(self) -> Self {
        IkOptions {
            weights: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            ..self
        }
    }

    fn validate(&self) -> Result<(), KinematicsError> {
        let bad = |key: &str, expected: String| {
            Err(KinematicsError::Invalid {
                file: PathBuf::from("<ik options>"),
                key: key.into(),
                expected,
            })
        };
        if self.waypoints == 0 {
            return bad("waypoints", "at least 1".into());
        }
        if !self.tolerance.is_finite() || self.tolerance < 0.0 {
            return bad(
                "tolerance",
                format!("a finite number >= 0, got {}", self.tolerance),
            );
        }
        if self.weights.iter().any(|w| !w.is_finite() || *w < 0.0)
            || self.weights.iter().all(|w| *w == 0.0)
        {
            return bad(
                "weights",
                format!(
                    "six finite numbers >= 0, not all zero, got {:?}",
                    self.weights
                ),
            );
        }
        if !self.damping_bias.is_finite() || self.damping_bias < 0.0 {
            return bad(
                "damping_bias",
                format!("a finite number >= 0, got {}", self.damping_bias),
            );
        }
        Ok(())
    }
}

/// Why a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkStatus {
    /// E fell below the tolerance at every waypoint.
    Converged,
    /// The iteration limit was reached at a waypoint.
    NotConverged,
    /// The iteration limit was reached while a joint limit was blocking an update in the
    /// last iteration: the target is likely outside the reachable, limited range.
    JointLimit,
    /// The target pose holds NaN or infinity; nothing was iterated.
    NonFiniteTarget,
    /// The start configuration holds NaN or infinity; nothing was iterated.
    NonFiniteStart,
    /// The update rule could not produce a finite step (for example an undamped rule at an
    /// exact singularity), or E became non-finite.
    NumericalFailure,
}

/// Outcome of a solve. `q` is the best configuration reached (the start for non-finite input),
/// returned also when the solve failed, as the thesis's solver does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkResult {
    /// Whether `status == Converged`.
    pub converged: bool,
    /// Why the solve ended.
    pub status: IkStatus,
    /// Joint vector reached.
    pub q: JointVector,
    /// Updates applied, summed over waypoints.
    pub iterations: usize,
    /// Waypoints completed (converged), out of `IkOptions::waypoints`.
    pub waypoints_done: usize,
    /// Final `E = ½·eᵀ·W_e·e` against the target (not the last waypoint).
    pub error: f64,
    /// `‖p_d − p‖` [m] against the target.
    pub position_error: f64,
    /// Angle of `R_d·Rᵀ` [rad] against the target.
    pub orientation_error: f64,
    /// Number of joint updates rejected by the limits.
    pub limit_hits: usize,
}

/// `E = ½·ẽᵀẽ` with the weighted error `ẽ = W_e^{1/2}·e`.
#[inline]
fn weighted(e: &Vector6<f64>, w_sqrt: &Vector6<f64>) -> (Vector6<f64>, f64) {
    let ew = e.component_mul(w_sqrt);
    let big_e = 0.5 * ew.norm_squared();
    (ew, big_e)
}

/// The orientations a solve interpolates between: the start's and the target's unit
/// quaternions, the target's on the start's hemisphere (the short way round). Computed once
/// per solve, not once per waypoint.
struct Slerp {
    q0: UnitQuaternion<f64>,
    q1: UnitQuaternion<f64>,
}

impl Slerp {
    fn new(start: &Pose, target: &Pose) -> Slerp {
        let q0 = UnitQuaternion::from_rotation_matrix(&start.rotation);
        let mut q1 = UnitQuaternion::from_rotation_matrix(&target.rotation);
        if q0.coords.dot(&q1.coords) < 0.0 {
            // Same rotation, other hemisphere: take the short way.
            q1 = UnitQuaternion::new_unchecked(-q1.into_inner());
        }
        Slerp { q0, q1 }
    }
}

/// Waypoint `t ∈ [0, 1]` on the way from `start` to `target`: LERP of the position, SLERP of
/// the orientation (`rot` from [`Slerp::new`] of the same poses; `None` only when `t = 1`).
fn waypoint(start: &Pose, target: &Pose, rot: Option<&Slerp>, t: f64) -> Pose {
    let Some(rot) = rot.filter(|_| t < 1.0) else {
        return *target;
    };
    let p = start.translation.vector.lerp(&target.translation.vector, t);
    let (q0, q1) = (&rot.q0, &rot.q1);
    let q = q0.try_slerp(q1, t, 1e-12).unwrap_or_else(|| {
        UnitQuaternion::new_normalize(q0.into_inner().lerp(&q1.into_inner(), t))
    });
    Pose::from_parts(Translation3::from(p), q.to_rotation_matrix())
}

/// Solves `fk(q) = target` from the start configuration `q0`.
///
/// Never panics and never loops without bound: at most `waypoints × max_iterations` updates.
/// Non-finite targets or starts return at once with the matching [`IkStatus`].
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q0` has the wrong length; [`KinematicsError::Invalid`]
/// for options out of range (zero waypoints, negative tolerance or weights, all-zero weights).
pub fn ik(
    robot: &Robot,
    target: &Pose,
    q0: &[f64],
    opts: &IkOptions,
) -> Result<IkResult, KinematicsError> {
    let mut frames = Frames::new();
    ik_into(robot, target, q0, opts, &mut frames)
}

/// [`ik()`], leaving in `frames` the link frames of the configuration reached (`result.q`),
/// which the solver has computed anyway: callers that test the solution (collision checks,
/// the Jacobian's singularity test) start from them instead of repeating the FK. For
/// non-finite input `frames` holds the start's frames when the start is finite, and is
/// otherwise unspecified.
///
/// # Errors
/// As [`ik()`]; `frames` is then unspecified.
pub fn ik_into(
    robot: &Robot,
    target: &Pose,
    q0: &[f64],
    opts: &IkOptions,
    frames: &mut Frames,
) -> Result<IkResult, KinematicsError> {
    link_frames_into(robot, q0, frames)?;
    let start = *frames.ee();
    opts.validate()?;
    let n = robot.dof();
    let mut q = JointVector::from_slice(q0).unwrap_or(JointVector::zeros(n));
    let w_sqrt = Vector6::from_iterator(opts.weights.iter().map(|w| w.sqrt()));
    let mut result = IkResult {
        converged: false,
        status: IkStatus::NotConverged,
        q,
        iterations: 0,
        waypoints_done: 0,
        error: f64::NAN,
        position_error: f64::NAN,
        orientation_error: f64::NAN,
        limit_hits: 0,
    };
    let finite_target = target.rotation.matrix().iter().all(|v| v.is_finite())
        && target.translation.vector.iter().all(|v| v.is_finite());
    if !finite_target {
        result.status = IkStatus::NonFiniteTarget;
        return Ok(result);
    }
    if q0.iter().any(|v| !v.is_finite()) {
        result.status = IkStatus::NonFiniteStart;
        return Ok(result);
    }
    let mut status = IkStatus::Converged;
    // Multiplying by √1 changes nothing: skip the row scaling for the usual W_e = I.
    let unit_weights = opts.weights.iter().all(|w| *w == 1.0);
    let slerp = (opts.waypoints > 1).then(|| Slerp::new(&start, target));
    'waypoints: for k in 0..opts.waypoints {
        let t = if opts.waypoints == 1 {
            1.0
        } else {
            k as f64 / (opts.waypoints - 1) as f64
        };
        let goal = waypoint(&start, target, slerp.as_ref(), t);
        let mut blocked = false;
        for iter in 0..=opts.max_iterations {
            let (ew, big_e) = weighted(&pose_error(&goal, frames.ee()), &w_sqrt);
            if !big_e.is_finite() {
                status = IkStatus::NumericalFailure;
                break 'waypoints;
            }
            if big_e < opts.tolerance {
                result.waypoints_done += 1;
                continue 'waypoints;
            }
            if iter == opts.max_iterations {
                status = if blocked {
                    IkStatus::JointLimit
                } else {
                    IkStatus::NotConverged
                };
                break 'waypoints;
            }
            let mut jac = jacobian_from_frames(robot, frames);
            if !unit_weights {
                for r in 0..6 {
                    jac.row_mut(r).scale_mut(w_sqrt[r]);
                }
            }
            let step = match opts.method {
                IkMethod::JacobianTranspose => jt::step(&jac, &ew),
                IkMethod::NewtonRaphson => nr::step(&jac, &ew),
                IkMethod::GaussNewton => gn::step(&jac, &ew, n),
                IkMethod::LevenbergMarquardt => lm::step(&jac, &ew, big_e, opts.damping_bias, n),
            };
            let Some(step) = step.filter(|s| s.iter().all(|v| v.is_finite())) else {
                status = IkStatus::NumericalFailure;
                break 'waypoints;
            };
            blocked = false;
            for (i, j) in robot.joints().iter().enumerate() {
                let v = q[i] + step[i];
                if j.within_limits(v) {
                    q[i] = v;
                } else {
                    // Thesis: a joint that would leave its range keeps its last valid value.
                    blocked = true;
                    result.limit_hits += 1;
                }
            }
            result.iterations += 1;
            link_frames_into(robot, &q, frames)?;
        }
    }
    let e = pose_error(target, frames.ee());
    result.error = weighted(&e, &w_sqrt).1;
    result.position_error = e.fixed_rows::<3>(0).norm();
    result.orientation_error =
        angle_axis(&(target.rotation.matrix() * frames.ee().rotation.matrix().transpose())).norm();
    result.status = status;
    result.converged = status == IkStatus::Converged;
    result.q = q;
    Ok(result)
}
