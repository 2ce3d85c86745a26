//! The common interface of one-dimensional timing profiles (LSPB, quintic).

use crate::error::Result;
use crate::grid::time_grid;

/// Position, velocity and acceleration of a 1-D profile at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileState {
    /// Time (s).
    pub time: f64,
    /// Position s(t).
    pub position: f64,
    /// Velocity ṡ(t).
    pub velocity: f64,
    /// Acceleration s̈(t).
    pub acceleration: f64,
}

/// A scalar motion profile s(t) on `[start_time, end_time]`.
///
/// Implementations clamp time to that interval (the boundary state holds
/// outside it) and return NaN fields for a NaN time.
pub trait Profile {
    /// First instant of the motion.
    fn start_time(&self) -> f64;
    /// Last instant of the motion.
    fn end_time(&self) -> f64;
    /// Position, velocity and acceleration at time `t`.
    fn state(&self, t: f64) -> ProfileState;

    /// Position at time `t`.
    fn position(&self, t: f64) -> f64 {
        self.state(t).position
    }
    /// Velocity at time `t`.
    fn velocity(&self, t: f64) -> f64 {
        self.state(t).velocity
    }
    /// Acceleration at time `t`.
    fn acceleration(&self, t: f64) -> f64 {
        self.state(t).acceleration
    }

    /// The profile sampled on the thesis's grid `arange(t0, tf + dt, dt)`
    /// (see [`time_grid`]); a last sample past the end (by rounding) gets the
    /// final state but keeps its own time.
    ///
    /// # Errors
    /// Those of [`time_grid`] (bad `dt`, too many samples).
    fn sample(&self, dt: f64) -> Result<Vec<ProfileState>> {
        let grid = time_grid(self.start_time(), self.end_time(), dt)?;
        Ok(grid.into_iter().map(|t| self.state(t)).collect())
    }
}

/// A state of NaN fields (at NaN time), for NaN queries.
pub(crate) fn nan_state() -> ProfileState {
    ProfileState {
        time: f64::NAN,
        position: f64::NAN,
        velocity: f64::NAN,
        acceleration: f64::NAN,
    }
}

/// Checks `t0`, `tf` finite and `tf − t0` finite and > 0; returns the duration.
pub(crate) fn check_interval(t0: f64, tf: f64) -> Result<f64> {
    use crate::error::TrajectoryError;
    if !t0.is_finite() || !tf.is_finite() {
        return Err(TrajectoryError::NonFinite {
            what: "time bounds",
        });
    }
    let d = tf - t0;
    if !(d > 0.0 && d.is_finite()) {
        return Err(TrajectoryError::NonPositiveDuration {
            what: "tf - t0",
            value: d,
        });
    }
    Ok(d)
}
