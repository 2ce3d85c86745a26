//! Trajectories and parametric curves for serial robot arms (thesis
//! chapter 4.2), in any dimension: 3-D end-effector paths and n-joint
//! configuration paths alike.
//!
//! | module (file) | what |
//! |---|---|
//! | `lerp` | [`lerp`], [`lerp_point`], [`lerp_into`]: linear interpolation (Eq. 4.4) |
//! | `slerp` | [`slerp`]: spherical linear interpolation of unit quaternions (Eq. 4.5) |
//! | `profile` | [`Profile`], [`ProfileState`]: common interface of 1-D timing profiles |
//! | `lspb` | [`Lspb`]: trapezoidal profile, linear segment with parabolic blends (Eq. 4.12) |
//! | `quintic` | [`Quintic`], [`BoundaryState`]: quintic polynomial between boundary states |
//! | `multi_segment` | [`MultiSegment`]: motion through via points with parabolic or quintic blends (4.2.3) |
//! | `bezier` | [`Bezier`], [`bernstein`], [`binomial`]: Bézier curves (Eq. 4.7–4.8) |
//! | `basis` | [`basis_function`] (Cox–de Boor, Eq. 4.10–4.11), [`find_span`], [`nonzero_basis_into`] |
//! | `knots` | [`KnotMethod`], [`parameters`], [`generate_knot_vector`], [`validate_knots`] |
//! | `bspline` | [`BSpline`]: evaluation, derivatives, arc length (Eq. 4.9) |
//! | `interpolate` | [`BSpline::interpolate`]: global interpolation through points |
//! | `fit` | [`BSpline::least_squares_fit`], [`BSpline::optimize_control_points`]: least-squares smoothing |
//! | `arc_length` | [`integrate`], [`polyline_length`]: numerical arc length (Eq. 4.6) |
//! | `grid` | [`time_grid`] (NumPy `arange`), [`linspace`] |
//! | `points` | [`AsCoords`]: points as arrays, slices, `Vec`s or nalgebra vectors |
//! | `polyline` | [`distance_to_polyline`]: a point's distance to a 3-D polyline |
//! | `smoothing` | [`smooth_path`], [`Smoothed`]: the thesis's path smoothing (cubic B-spline, 4 control points) with fallbacks for short paths |
//! | `error` | [`TrajectoryError`] |
//!
//! Conventions shared by the whole crate:
//!
//! * `f64` everywhere; points of run-time dimension are passed as anything
//!   implementing [`AsCoords`] and stored flat.
//! * Constructors validate their input and return [`TrajectoryError`]
//!   rather than panic (empty or non-finite input, degrees too high, bad
//!   knots, non-positive durations, ...). Once built, a value can always be
//!   evaluated.
//! * Evaluation clamps the parameter or time to the object's domain and
//!   returns NaN values for a NaN parameter; it never panics.
//! * Inputs near the limits of `f64` (magnitudes around 1e300 and beyond)
//!   can overflow to infinities or NaN in results; they never cause a panic.
//! * The methods that write into a caller's buffer (`eval_into`, ...) do not
//!   allocate.
//!
//! Path smoothing as in the thesis (cubic B-spline, 4 control points fitted
//! by least squares to the agent's path):
//!
//! ```
//! use armgym_trajectory::{BSpline, KnotMethod};
//!
//! let path = [
//!     [0.30, -0.10, 0.10],
//!     [0.32, -0.09, 0.12],
//!     [0.33, -0.08, 0.11],
//!     [0.35, -0.07, 0.10],
//!     [0.36, -0.06, 0.095],
//! ];
//! let smooth = BSpline::optimize_control_points(&path, 3, 4, KnotMethod::ChordLength)?;
//! let samples = smooth.sample(100)?;
//! assert_eq!(samples.len(), 100);
//! assert_eq!(samples[0], path[0].to_vec());
//! # Ok::<(), armgym_trajectory::TrajectoryError>(())
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod arc_length;
mod basis;
mod bezier;
mod bspline;
mod error;
mod fit;
mod grid;
mod interpolate;
mod knots;
mod lerp;
mod lspb;
mod multi_segment;
mod points;
mod polyline;
mod profile;
mod quintic;
mod slerp;
pub mod smoothing;

pub use arc_length::{integrate, polyline_length, DEFAULT_ARC_LENGTH_TOLERANCE, MAX_PANELS};
pub use basis::{
    basis_function, find_span, nonzero_basis_derivatives_into, nonzero_basis_into, MAX_STACK_DEGREE,
};
pub use bezier::{bernstein, binomial, Bezier};
pub use bspline::BSpline;
pub use error::{Result, TrajectoryError};
pub use grid::{linspace, time_grid, MAX_SAMPLES};
pub use knots::{
    clamped_uniform_knots, generate_knot_vector, knot_vector_by_averaging, parameters,
    validate_knots, KnotMethod,
};
pub use lerp::{lerp, lerp_into, lerp_point, lerp_slice};
pub use lspb::Lspb;
pub use multi_segment::{BlendKind, MotionState, MultiSegment, MultiSegmentSamples};
pub use points::AsCoords;
pub use polyline::distance_to_polyline;
pub use profile::{Profile, ProfileState};
pub use quintic::{BoundaryState, Quintic};
pub use slerp::{rotation_angle_between, slerp, SLERP_NLERP_THRESHOLD};
pub use smoothing::{smooth_path, Smoothed};
