//! The error type shared by every fallible function of the crate.

use thiserror::Error;

/// Why a trajectory or curve could not be built or evaluated.
///
/// Every constructor validates its input up front and returns one of these
/// instead of panicking, so a value that was built successfully can always be
/// evaluated without further checks. The enum is `#[non_exhaustive]`: new
/// variants may be added without a major version bump.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// No points were given where at least one is needed.
    #[error("no points were given")]
    EmptyPoints,

    /// Fewer points than the operation needs.
    #[error("{what} needs at least {needed} points, got {got}")]
    TooFewPoints {
        /// What needed the points.
        what: &'static str,
        /// The smallest admissible number.
        needed: usize,
        /// The number given.
        got: usize,
    },

    /// Points (or output buffers) of zero dimension.
    #[error("points must have at least one coordinate")]
    ZeroDimension,

    /// A point, buffer or list does not have the expected length.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// What had the wrong length.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The length given.
        got: usize,
    },

    /// A NaN or infinite value where a finite one is required.
    #[error("{what} must be finite")]
    NonFinite {
        /// The offending input.
        what: &'static str,
    },

    /// A duration (t_f − t_0, a segment duration or a blend time) that is not
    /// strictly positive.
    #[error("{what} must be > 0, got {value}")]
    NonPositiveDuration {
        /// Which duration.
        what: &'static str,
        /// The value given.
        value: f64,
    },

    /// A sampling step that is not strictly positive and finite.
    #[error("time step must be finite and > 0, got {0}")]
    InvalidTimeStep(f64),

    /// A request for more samples than [`crate::MAX_SAMPLES`].
    #[error("{requested} samples requested, at most {max} allowed")]
    TooManySamples {
        /// Number of samples the request implies.
        requested: f64,
        /// The limit.
        max: usize,
    },

    /// An LSPB cruise velocity outside the admissible interval.
    #[error("cruise velocity {v} outside the admissible interval ({min}, {max}]")]
    CruiseVelocityOutOfRange {
        /// The velocity given.
        v: f64,
        /// Exclusive lower bound of the admissible magnitude (|Δs|/T).
        min: f64,
        /// Inclusive upper bound of the admissible magnitude (2|Δs|/T).
        max: f64,
    },

    /// A curve degree that the number of points cannot support.
    #[error("degree {degree} needs at least {needed} points, got {points}")]
    DegreeTooHigh {
        /// The degree asked for.
        degree: usize,
        /// The number of points needed for that degree.
        needed: usize,
        /// The number of points given.
        points: usize,
    },

    /// A degree that the operation does not support (e.g. 0 for interpolation).
    #[error("{what} needs degree >= {min}, got {degree}")]
    DegreeTooLow {
        /// The operation.
        what: &'static str,
        /// The smallest admissible degree.
        min: usize,
        /// The degree given.
        degree: usize,
    },

    /// A knot vector whose length is not `control points + degree + 1`.
    #[error("knot vector must have {expected} knots, got {got}")]
    KnotCount {
        /// `control points + degree + 1`.
        expected: usize,
        /// The length given.
        got: usize,
    },

    /// A knot vector that decreases somewhere.
    #[error("knot vector decreases at index {index}")]
    NonMonotoneKnots {
        /// First index `i` with `knots[i] < knots[i - 1]`.
        index: usize,
    },

    /// A knot vector whose parametric domain `[t_p, t_n]` is empty.
    #[error("knot vector has an empty domain")]
    EmptyKnotDomain,

    /// A least-squares control-point count outside `degree < M < N_P` (and `M >= 2`).
    #[error("number of control points {m} must satisfy {min} <= M <= {max}")]
    ControlPointCountOutOfRange {
        /// The count asked for.
        m: usize,
        /// The smallest admissible count.
        min: usize,
        /// The largest admissible count.
        max: usize,
    },

    /// All points coincide (or consecutive points coincide where the
    /// parameterisation needs distinct points), so chord-length or
    /// centripetal parameters are undefined or repeated.
    #[error("coincident points make the parameterisation degenerate")]
    CoincidentPoints,

    /// A linear system (interpolation or least squares) is singular or its
    /// solution is not finite.
    #[error("the {what} system is singular")]
    SingularSystem {
        /// Which system.
        what: &'static str,
    },

    /// The number of durations or blend times does not fit the number of points.
    #[error("{what}: expected {expected} values, got {got}")]
    CountMismatch {
        /// Which list.
        what: &'static str,
        /// The number expected.
        expected: usize,
        /// The number given.
        got: usize,
    },

    /// Blends of neighbouring via points overlap: `tb_i + tb_{i+1} > ΔT_i`.
    #[error("blends around segment {segment} overlap: {blends} > duration {duration}")]
    OverlappingBlends {
        /// Index of the segment.
        segment: usize,
        /// `tb_i + tb_{i+1}`.
        blends: f64,
        /// `ΔT_i`.
        duration: f64,
    },

    /// A size computation overflowed `usize`.
    #[error("size overflow")]
    Overflow,
}

/// Shorthand for `Result<T, TrajectoryError>`.
pub type Result<T> = core::result::Result<T, TrajectoryError>;
