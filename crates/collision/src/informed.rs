//! "Informed" inverse kinematics (thesis 3.5, THESIS_CODE.md §5): Levenberg–Marquardt with
//! waypoints and joint-limit handling, followed by the self-collision, singularity and
//! obstacle tests on the solution, with the reason when it is rejected.

use crate::{place_into, self_collision, CollisionModel, Obstacles, PlacedBoxes};
use armgym_kinematics::{
    ik_into, is_singular, jacobian_from_frames, link_frames_into, Frames, IkOptions, IkResult,
    IkStatus, KinematicsError, Pose, Robot,
};

/// The thesis's singularity test: some singular value of J within `1e-10` of zero.
pub const THESIS_SINGULAR_THRESHOLD: f64 = 1e-10;

/// Options of [`informed_ik`] and [`check_configuration`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InformedIkOptions {
    /// The solver's options (method, waypoints, iterations, tolerance, weights).
    pub ik: IkOptions,
    /// A solution whose smallest singular value of J is below this is rejected as singular.
    pub singular_threshold: f64,
    /// Test the solution for self-collision on the model's pair list.
    pub check_self_collision: bool,
    /// Test the solution against the obstacles.
    pub check_obstacles: bool,
}

impl Default for InformedIkOptions {
    /// The thesis's environment settings: LM, 5 waypoints, 100 iterations, E < 1e-30,
    /// singular below 1e-10, all checks on.
    fn default() -> Self {
        InformedIkOptions {
            ik: IkOptions::thesis_env(),
            singular_threshold: THESIS_SINGULAR_THRESHOLD,
            check_self_collision: true,
            check_obstacles: true,
        }
    }
}

/// Why an informed solve was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkFailure {
    /// The iteration limit was reached at a waypoint.
    NotConverged,
    /// The iteration limit was reached with a joint limit blocking the update.
    JointLimit,
    /// The target or start held NaN/∞, or the update became non-finite.
    Numerical,
    /// The solution is (within the threshold) singular.
    Singular,
    /// Two colliders of the robot overlap at the solution.
    SelfCollision {
        /// Collider indices `[i, j]`.
        pair: [u16; 2],
    },
    /// A collider touches an obstacle at the solution.
    Obstacle {
        /// Collider index.
        collider: usize,
        /// Obstacle index.
        obstacle: usize,
    },
}

impl IkFailure {
    /// A short stable name (`not_converged`, `joint_limit`, `numerical`, `singular`,
    /// `self_collision`, `obstacle`) for logs and CSV.
    pub fn name(&self) -> &'static str {
        match self {
            IkFailure::NotConverged => "not_converged",
            IkFailure::JointLimit => "joint_limit",
            IkFailure::Numerical => "numerical",
            IkFailure::Singular => "singular",
            IkFailure::SelfCollision { .. } => "self_collision",
            IkFailure::Obstacle { .. } => "obstacle",
        }
    }
}

/// The tests of one configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ConfigurationCheck {
    /// The first overlapping pair of the model's list, if any.
    pub self_collision: Option<[u16; 2]>,
    /// The first (collider, obstacle) overlap, if any.
    pub obstacle: Option<(usize, usize)>,
    /// Whether J's smallest singular value is below the threshold.
    pub singular: bool,
}

/// Reusable buffers of [`informed_ik`] and [`check_configuration`], so that neither allocates.
#[derive(Clone, Copy, Debug, Default)]
pub struct CollisionScratch {
    /// Link frames of the last configuration checked.
    pub frames: Frames,
    /// The model's boxes placed for it.
    pub placed: PlacedBoxes,
}

/// Outcome of [`informed_ik`]: the solver's result and every test's outcome, with the first
/// reason in `failure`, in the thesis's order (THESIS_CODE.md §1.3): solver, self-collision,
/// singularity, obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InformedIkResult {
    /// The solver's result (its `q` is the configuration reached, also on failure).
    pub ik: IkResult,
    /// The tests at `ik.q` (those switched off read as passed).
    pub check: ConfigurationCheck,
    /// Why the solve is rejected; `None` when accepted.
    pub failure: Option<IkFailure>,
}

impl InformedIkResult {
    /// Converged, not singular, free of self-collision and obstacles.
    pub fn success(&self) -> bool {
        self.failure.is_none()
    }
}

/// Tests configuration `q`: self-collision on `model.pairs`, every collider against every
/// obstacle, and singularity. The tests switched off in `opts` read as passed.
///
/// # Errors
/// [`KinematicsError::JointCount`] when `q` has the wrong length.
pub fn check_configuration(
    robot: &Robot,
    model: &CollisionModel,
    obstacles: &Obstacles,
    q: &[f64],
    opts: &InformedIkOptions,
    scratch: &mut CollisionScratch,
) -> Result<ConfigurationCheck, KinematicsError> {
    link_frames_into(robot, q, &mut scratch.frames)?;
    Ok(check_frames(robot, model, obstacles, opts, scratch))
}

/// [`check_configuration`] of the configuration whose link frames are already in
/// `scratch.frames` (the solver leaves them there).
fn check_frames(
    robot: &Robot,
    model: &CollisionModel,
    obstacles: &Obstacles,
    opts: &InformedIkOptions,
    scratch: &mut CollisionScratch,
) -> ConfigurationCheck {
    let need_boxes =
        opts.check_self_collision || (opts.check_obstacles && !obstacles.items.is_empty());
    if need_boxes {
        place_into(robot, model, &scratch.frames, &mut scratch.placed);
    }
    let self_collision = if opts.check_self_collision {
        self_collision(&scratch.placed, &model.pairs)
    } else {
        None
    };
    let singular = opts.singular_threshold > 0.0
        && is_singular(
            robot,
            &jacobian_from_frames(robot, &scratch.frames),
            opts.singular_threshold,
        );
    let obstacle = if opts.check_obstacles {
        obstacles.collides(&scratch.placed)
    } else {
        None
    };
    ConfigurationCheck {
        self_collision,
        obstacle,
        singular,
    }
}

/// Solves `fk(q) = target` from `q0` with `opts.ik` and tests the configuration reached.
/// A solve is accepted only if it converged and passes every test switched on; otherwise
/// `failure` says why. Never panics on non-finite input (reported as
/// [`IkFailure::Numerical`]).
///
/// # Errors
/// As [`armgym_kinematics::ik`] (wrong joint count, invalid options).
pub fn informed_ik(
    robot: &Robot,
    model: &CollisionModel,
    obstacles: &Obstacles,
    target: &Pose,
    q0: &[f64],
    opts: &InformedIkOptions,
    scratch: &mut CollisionScratch,
) -> Result<InformedIkResult, KinematicsError> {
    // The solver leaves the link frames of `r.q` in the scratch: the checks start from them.
    let r = ik_into(robot, target, q0, &opts.ik, &mut scratch.frames)?;
    let solver_failure = match r.status {
        IkStatus::Converged => None,
        IkStatus::NotConverged => Some(IkFailure::NotConverged),
        IkStatus::JointLimit => Some(IkFailure::JointLimit),
        IkStatus::NonFiniteTarget | IkStatus::NonFiniteStart | IkStatus::NumericalFailure => {
            Some(IkFailure::Numerical)
        }
    };
    let check = if r.q.iter().all(|v| v.is_finite()) {
        check_frames(robot, model, obstacles, opts, scratch)
    } else {
        ConfigurationCheck::default()
    };
    let failure = solver_failure
        .or(check
            .self_collision
            .map(|pair| IkFailure::SelfCollision { pair }))
        .or(check.singular.then_some(IkFailure::Singular))
        .or(check
            .obstacle
            .map(|(collider, obstacle)| IkFailure::Obstacle { collider, obstacle }));
    Ok(InformedIkResult {
        ik: r,
        check,
        failure,
    })
}
