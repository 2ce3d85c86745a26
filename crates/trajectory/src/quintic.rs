//! Quintic polynomial profile with position, velocity and acceleration
//! prescribed at both ends.

use crate::error::{Result, TrajectoryError};
use crate::profile::{check_interval, nan_state, Profile, ProfileState};

/// Position, velocity and acceleration prescribed at one end of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoundaryState {
    /// Position.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
    /// Acceleration.
    pub acceleration: f64,
}

impl BoundaryState {
    /// A boundary state.
    pub fn new(position: f64, velocity: f64, acceleration: f64) -> Self {
        Self {
            position,
            velocity,
            acceleration,
        }
    }

    /// Position `s` with zero velocity and acceleration.
    pub fn at_rest(position: f64) -> Self {
        Self::new(position, 0.0, 0.0)
    }

    fn is_finite(&self) -> bool {
        self.position.is_finite() && self.velocity.is_finite() && self.acceleration.is_finite()
    }
}

/// The quintic `s(t) = Σ_{k=0..5} c_k (t − t0)^k` that meets a
/// [`BoundaryState`] at `t0` and another at `tf`.
///
/// The coefficients come in closed form; they equal the solution of the
/// thesis's 6×6 boundary system `C = X⁻¹·[s0, v0, a0, sf, vf, af]` (written
/// in the shifted time `t − t0`, which is better conditioned than powers of
/// absolute time). At exactly `t0` and `tf` the prescribed boundary states
/// are returned bit for bit. Time is clamped to `[t0, tf]`: outside it the boundary
/// state holds (with its velocity and acceleration, which are then not the
/// derivatives of the held position unless they are zero). A NaN time gives
/// a state of NaNs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    t0: f64,
    tf: f64,
    c: [f64; 6],
    start: BoundaryState,
    end: BoundaryState,
}

impl Quintic {
    /// The quintic from `start` at `t0` to `end` at `tf`.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for any non-finite input or
    /// coefficient (e.g. overflow from extreme values),
    /// [`TrajectoryError::NonPositiveDuration`] if `tf ≤ t0`.
    pub fn new(t0: f64, tf: f64, start: BoundaryState, end: BoundaryState) -> Result<Self> {
        let t = check_interval(t0, tf)?;
        if !start.is_finite() || !end.is_finite() {
            return Err(TrajectoryError::NonFinite {
                what: "boundary state",
            });
        }
        let c = quintic_coefficients(t, start, end);
        if c.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                what: "quintic coefficients",
            });
        }
        Ok(Self {
            t0,
            tf,
            c,
            start,
            end,
        })
    }

    /// Rest-to-rest quintic from `s0` at `t0` to `sf` at `tf`: the gym's
    /// per-step joint interpolation during training.
    ///
    /// # Errors
    /// As [`Quintic::new`].
    pub fn rest_to_rest(s0: f64, sf: f64, t0: f64, tf: f64) -> Result<Self> {
        Self::new(
            t0,
            tf,
            BoundaryState::at_rest(s0),
            BoundaryState::at_rest(sf),
        )
    }

    /// The state prescribed at `t0`.
    pub fn start_state(&self) -> BoundaryState {
        self.start
    }

    /// The state prescribed at `tf`.
    pub fn end_state(&self) -> BoundaryState {
        self.end
    }

    /// Coefficients `c_0..c_5` of the powers of `(t − t0)`, lowest first.
    pub fn coefficients(&self) -> [f64; 6] {
        self.c
    }

    /// Jerk (third derivative) at time `t`, clamped like [`Profile::state`].
    pub fn jerk(&self, t: f64) -> f64 {
        let x = self.tau(t);
        let c = &self.c;
        6.0 * c[3] + x * (24.0 * c[4] + x * 60.0 * c[5])
    }

    fn tau(&self, t: f64) -> f64 {
        (t - self.t0).clamp(0.0, self.tf - self.t0)
    }
}

/// Closed-form solution of the 6×6 boundary system in `τ ∈ [0, t]`.
pub(crate) fn quintic_coefficients(t: f64, start: BoundaryState, end: BoundaryState) -> [f64; 6] {
    let (s0, v0, a0) = (start.position, start.velocity, start.acceleration);
    let (s1, v1, a1) = (end.position, end.velocity, end.acceleration);
    let h = s1 - s0;
    let t2 = t * t;
    let t3 = t2 * t;
    [
        s0,
        v0,
        0.5 * a0,
        (20.0 * h - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t3),
        (-30.0 * h + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2) / (2.0 * t3 * t),
        (12.0 * h - 6.0 * (v1 + v0) * t + (a1 - a0) * t2) / (2.0 * t3 * t2),
    ]
}

impl Profile for Quintic {
    fn start_time(&self) -> f64 {
        self.t0
    }

    fn end_time(&self) -> f64 {
        self.tf
    }

    fn state(&self, t: f64) -> ProfileState {
        if t.is_nan() {
            return nan_state();
        }
        let x = self.tau(t);
        // Exact boundary states rather than the polynomial's rounding of them.
        let exact = if x == 0.0 {
            Some(self.start)
        } else if x == self.tf - self.t0 {
            Some(self.end)
        } else {
            None
        };
        if let Some(b) = exact {
            return ProfileState {
                time: t,
                position: b.position,
                velocity: b.velocity,
                acceleration: b.acceleration,
            };
        }
        let c = &self.c;
        // Horner's scheme for the polynomial and its two derivatives.
        let position = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
        let velocity =
            c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
        let acceleration = 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
        ProfileState {
            time: t,
            position,
            velocity,
            acceleration,
        }
    }
}
