//! Motion through a sequence of via points: linear segments joined by
//! parabolic (trapezoidal) or quintic blends (thesis 4.2.3, THESIS_CODE §7.3).

use crate::arc_length::integrate;
use crate::error::{Result, TrajectoryError};
use crate::grid::time_grid;
use crate::points::{flatten, norm, AsCoords};

/// The shape of the blend around each via point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BlendKind {
    /// Constant acceleration: the velocity ramps linearly (LSPB); position
    /// and velocity are continuous, acceleration jumps at blend boundaries.
    Parabolic,
    /// Quintic position blend with zero acceleration at both ends (the
    /// velocity follows a smoothstep): position, velocity and acceleration
    /// are continuous; the peak acceleration is 1.5 times the parabolic one.
    Quintic,
}

/// Position, velocity and acceleration of a multi-dimensional motion at one
/// instant.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionState {
    /// Position.
    pub position: Vec<f64>,
    /// Velocity.
    pub velocity: Vec<f64>,
    /// Acceleration.
    pub acceleration: Vec<f64>,
}

/// A [`MultiSegment`] sampled on a time grid.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiSegmentSamples {
    /// Sample times, `arange(0, duration + dt, dt)` (see
    /// [`crate::time_grid`]).
    pub time: Vec<f64>,
    /// Position at each time.
    pub position: Vec<Vec<f64>>,
    /// Velocity at each time.
    pub velocity: Vec<Vec<f64>>,
    /// Acceleration at each time.
    pub acceleration: Vec<Vec<f64>>,
    /// The thesis's arc-length estimate `Σ ‖ṡ_k‖·dt` over the samples.
    pub arc_length: f64,
}

/// Coordinated motion of any dimension through `n ≥ 2` points.
///
/// Inputs: points `P_0..P_{n−1}`, segment durations `ΔT_0..ΔT_{n−2}` and
/// blend half-widths `tb_0..tb_{n−1}`. The motion starts at `t = 0` at rest
/// at `P_0` and ends at rest at `P_{n−1}` at `t = duration()`:
///
/// * via times `T_0 = tb_0`, `T_{i+1} = T_i + ΔT_i`;
/// * segment `i` is the line through `P_i` at `T_i` with velocity
///   `v_i = (P_{i+1} − P_i)/ΔT_i`;
/// * blend `i` spans `[T_i − tb_i, T_i + tb_i]` (centred on `T_i`) and takes
///   the velocity from `v_{i−1}` to `v_i`, with `v_{−1} = v_{n−1} = 0`
///   (the initial blend from rest and the final blend to rest);
/// * between blends the motion is linear at constant velocity.
///
/// Interior via points are passed near, not through: at `T_i` a parabolic
/// blend is `‖v_i − v_{i−1}‖·tb_i/4` away from `P_i` (a quintic one
/// `‖v_i − v_{i−1}‖·tb_i·3/16`). The two end points are met exactly.
///
/// Time is clamped to `[0, duration()]`; a NaN time gives NaN values.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiSegment {
    dim: usize,
    points: Vec<f64>,
    velocities: Vec<f64>,
    via_times: Vec<f64>,
    blend_times: Vec<f64>,
    blend_starts: Vec<f64>,
    kind: BlendKind,
    duration: f64,
}

impl MultiSegment {
    /// Builds the motion; see the type's documentation for the meaning of
    /// the inputs.
    ///
    /// # Errors
    /// Point errors as [`crate::Bezier::new`];
    /// [`TrajectoryError::TooFewPoints`] for fewer than 2 points;
    /// [`TrajectoryError::CountMismatch`] unless there are `n − 1`
    /// durations and `n` blend times; [`TrajectoryError::NonFinite`] or
    /// [`TrajectoryError::NonPositiveDuration`] for a duration or blend time
    /// that is not finite and > 0; [`TrajectoryError::OverlappingBlends`] if
    /// `tb_i + tb_{i+1} > ΔT_i` for some segment (no room for the blends);
    /// [`TrajectoryError::NonFinite`] if a velocity or the total duration
    /// overflows.
    pub fn new<P: AsCoords>(
        points: &[P],
        durations: &[f64],
        blend_times: &[f64],
        kind: BlendKind,
    ) -> Result<Self> {
        let (dim, data) = flatten(points, "via point")?;
        let n = data.len() / dim;
        if n < 2 {
            return Err(TrajectoryError::TooFewPoints {
                what: "multi-segment motion",
                needed: 2,
                got: n,
            });
        }
        for (what, list, expected) in [
            ("segment durations", durations, n - 1),
            ("blend times", blend_times, n),
        ] {
            if list.len() != expected {
                return Err(TrajectoryError::CountMismatch {
                    what,
                    expected,
                    got: list.len(),
                });
            }
            for &x in list {
                if !x.is_finite() {
                    return Err(TrajectoryError::NonFinite { what });
                }
                if x <= 0.0 {
                    return Err(TrajectoryError::NonPositiveDuration { what, value: x });
                }
            }
        }
        for (i, &dt) in durations.iter().enumerate() {
            let blends = blend_times[i] + blend_times[i + 1];
            if blends > dt {
                return Err(TrajectoryError::OverlappingBlends {
                    segment: i,
                    blends,
                    duration: dt,
                });
            }
        }
        let mut velocities = Vec::with_capacity((n - 1) * dim);
        for (i, &dt) in durations.iter().enumerate() {
            for k in 0..dim {
                velocities.push((data[(i + 1) * dim + k] - data[i * dim + k]) / dt);
            }
        }
        if velocities.iter().any(|v| !v.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                what: "segment velocity",
            });
        }
        let mut via_times = Vec::with_capacity(n);
        via_times.push(blend_times[0]);
        for (i, &dt) in durations.iter().enumerate() {
            via_times.push(via_times[i] + dt);
        }
        let duration = via_times[n - 1] + blend_times[n - 1];
        if !duration.is_finite() {
            return Err(TrajectoryError::NonFinite {
                what: "total duration",
            });
        }
        let mut blend_starts: Vec<f64> = via_times
            .iter()
            .zip(blend_times)
            .map(|(t, b)| t - b)
            .collect();
        // The first blend starts at exactly 0 (it is T_0 − tb_0 = 0 anyway).
        blend_starts[0] = 0.0;
        Ok(Self {
            dim,
            points: data,
            velocities,
            via_times,
            blend_times: blend_times.to_vec(),
            blend_starts,
            kind,
            duration,
        })
    }

    /// Dimension of the points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Total duration; the motion runs on `[0, duration]`.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The times `T_i` at which the blends are centred.
    pub fn via_times(&self) -> &[f64] {
        &self.via_times
    }

    /// The blend half-widths `tb_i`.
    pub fn blend_times(&self) -> &[f64] {
        &self.blend_times
    }

    /// The blend shape.
    pub fn blend_kind(&self) -> BlendKind {
        self.kind
    }

    /// Constant velocity `v_i` of linear segment `i`, or `None` past the last.
    pub fn segment_velocity(&self, i: usize) -> Option<&[f64]> {
        self.velocities.chunks_exact(self.dim).nth(i)
    }

    fn velocity_or_rest(&self, i: Option<usize>, k: usize) -> f64 {
        match i {
            Some(i) if i + 1 < self.via_times.len() => self.velocities[i * self.dim + k],
            _ => 0.0,
        }
    }

    /// Position, velocity and acceleration at time `t` into the three
    /// buffers, without allocating.
    ///
    /// At a boundary between a blend and a linear section the blend's values
    /// are returned (for parabolic blends the acceleration jumps there). At
    /// `t ≤ 0` and `t ≥ duration` the position is exactly the first or last
    /// point and the velocity exactly 0. NaN `t` fills all three with NaN.
    ///
    /// # Errors
    /// [`TrajectoryError::LengthMismatch`] unless every buffer has length
    /// `dim` (nothing is written then).
    pub fn eval_into(
        &self,
        t: f64,
        position: &mut [f64],
        velocity: &mut [f64],
        acceleration: &mut [f64],
    ) -> Result<()> {
        for (what, len) in [
            ("position buffer", position.len()),
            ("velocity buffer", velocity.len()),
            ("acceleration buffer", acceleration.len()),
        ] {
            if len != self.dim {
                return Err(TrajectoryError::LengthMismatch {
                    what,
                    expected: self.dim,
                    got: len,
                });
            }
        }
        if t.is_nan() {
            position.fill(f64::NAN);
            velocity.fill(f64::NAN);
            acceleration.fill(f64::NAN);
            return Ok(());
        }
        let t = t.clamp(0.0, self.duration);
        let n = self.via_times.len();
        let d = self.dim;
        // Last blend that has started by `t` (blend 0 starts at 0 <= t).
        let j = self
            .blend_starts
            .partition_point(|&s| s <= t)
            .saturating_sub(1);
        let tb = self.blend_times[j];
        if t <= self.via_times[j] + tb || j + 1 == n {
            let tau = t - self.blend_starts[j];
            let h = 2.0 * tb;
            for k in 0..d {
                let v_in = self.velocity_or_rest(j.checked_sub(1), k);
                let v_out = self.velocity_or_rest(Some(j), k);
                let start = self.points[j * d + k] - v_in * tb;
                let dv = v_out - v_in;
                let (p, v, a) = match self.kind {
                    BlendKind::Parabolic => {
                        let a = dv / h;
                        (start + v_in * tau + 0.5 * a * tau * tau, v_in + a * tau, a)
                    }
                    BlendKind::Quintic => {
                        let x = tau / h;
                        let x2 = x * x;
                        (
                            start + v_in * tau + dv * h * x2 * x * (1.0 - 0.5 * x),
                            v_in + dv * x2 * (3.0 - 2.0 * x),
                            dv / h * 6.0 * x * (1.0 - x),
                        )
                    }
                };
                position[k] = p;
                velocity[k] = v;
                acceleration[k] = a;
            }
        } else {
            let dt = t - self.via_times[j];
            for k in 0..d {
                let v = self.velocities[j * d + k];
                position[k] = self.points[j * d + k] + v * dt;
                velocity[k] = v;
                acceleration[k] = 0.0;
            }
        }
        // Exact rest states at the two ends.
        if t <= 0.0 {
            position.copy_from_slice(&self.points[..d]);
            velocity.fill(0.0);
        } else if t >= self.duration {
            position.copy_from_slice(&self.points[(n - 1) * d..]);
            velocity.fill(0.0);
        }
        Ok(())
    }

    /// Allocating form of [`MultiSegment::eval_into`].
    pub fn state(&self, t: f64) -> MotionState {
        let mut s = MotionState {
            position: vec![0.0; self.dim],
            velocity: vec![0.0; self.dim],
            acceleration: vec![0.0; self.dim],
        };
        // Cannot fail: the buffers have the motion's dimension.
        let _ = self.eval_into(t, &mut s.position, &mut s.velocity, &mut s.acceleration);
        s
    }

    /// The motion sampled every `dt` on `arange(0, duration + dt, dt)`, with
    /// the thesis's arc-length estimate `Σ ‖ṡ‖·dt`.
    ///
    /// # Errors
    /// Those of [`crate::time_grid`] (bad `dt`, too many samples).
    pub fn sample(&self, dt: f64) -> Result<MultiSegmentSamples> {
        let time = time_grid(0.0, self.duration, dt)?;
        let mut out = MultiSegmentSamples {
            position: Vec::with_capacity(time.len()),
            velocity: Vec::with_capacity(time.len()),
            acceleration: Vec::with_capacity(time.len()),
            arc_length: 0.0,
            time,
        };
        for &t in &out.time {
            let s = self.state(t);
            out.arc_length += norm(&s.velocity) * dt;
            out.position.push(s.position);
            out.velocity.push(s.velocity);
            out.acceleration.push(s.acceleration);
        }
        Ok(out)
    }

    /// Path length `∫ ‖ṡ(t)‖ dt` over the whole motion by [`crate::integrate`]
    /// (piece by piece, where the speed is smooth) with the default tolerance
    /// [`crate::DEFAULT_ARC_LENGTH_TOLERANCE`].
    pub fn arc_length(&self) -> f64 {
        let n = self.via_times.len();
        let mut breaks = Vec::with_capacity(2 * n);
        for (t, b) in self.via_times.iter().zip(&self.blend_times) {
            breaks.push(t - b);
            breaks.push(t + b);
        }
        breaks[0] = 0.0;
        breaks[2 * n - 1] = self.duration;
        let mut p = vec![0.0; self.dim];
        let mut v = vec![0.0; self.dim];
        let mut a = vec![0.0; self.dim];
        let tol = crate::DEFAULT_ARC_LENGTH_TOLERANCE;
        breaks
            .windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| {
                integrate(
                    |t| {
                        let _ = self.eval_into(t, &mut p, &mut v, &mut a);
                        norm(&v)
                    },
                    w[0],
                    w[1],
                    tol * (w[1] - w[0]) / self.duration,
                )
            })
            .sum()
    }
}
