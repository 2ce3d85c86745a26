//! Linear segment with parabolic blends (LSPB): the trapezoidal velocity
//! profile of thesis Eq. 4.12 with null boundary velocities.

use crate::error::{Result, TrajectoryError};
use crate::profile::{check_interval, nan_state, Profile, ProfileState};

/// A trapezoidal (LSPB) profile from `s0` at `t0` to `sf` at `tf`, starting
/// and ending at rest.
///
/// With duration `T = tf − t0`, cruise velocity `v` and blend time
/// `T_a = (s0 − sf + v·T)/v`, acceleration `a = v/T_a`, and `τ = t − t0`:
///
/// * `τ ≤ T_a`: `s = s0 + ½aτ²` (accelerate),
/// * `τ ≤ T − T_a`: `s = s0 + v(τ − T_a/2)` (cruise),
/// * otherwise: `s = sf − ½a(T − τ)²` (decelerate).
///
/// At a phase boundary the earlier phase's acceleration is reported
/// (position and velocity are continuous there). Time is clamped to
/// `[t0, tf]`, so before `t0` the state is `(s0, 0, 0)` and after `tf` it is
/// `(sf, 0, 0)`; a NaN time gives a state of NaNs.
///
/// Unlike the thesis's code, which for `t0 ≠ 0` recomputes the profile on a
/// normalised time axis, this type always follows Eq. 4.12 in the shifted
/// time `t − t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lspb {
    s0: f64,
    sf: f64,
    t0: f64,
    tf: f64,
    v: f64,
    ta: f64,
    a: f64,
}

impl Lspb {
    /// The profile with the thesis's default cruise velocity
    /// `v = 1.5·(sf − s0)/(tf − t0)`, which gives `T_a = T/3`.
    ///
    /// `s0 == sf` gives the constant profile (`v = T_a = a = 0`).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for a non-finite position or time (or a
    /// non-finite `sf − s0`), [`TrajectoryError::NonPositiveDuration`] if
    /// `tf ≤ t0`.
    pub fn new(s0: f64, sf: f64, t0: f64, tf: f64) -> Result<Self> {
        let (ds, duration) = check_inputs(s0, sf, t0, tf)?;
        Self::build(s0, sf, t0, tf, 1.5 * ds / duration)
    }

    /// The profile with a chosen cruise velocity `v`.
    ///
    /// `v` must have the sign of `sf − s0` and a magnitude in the admissible
    /// interval `(|Δs|/T, 2|Δs|/T]`: at the lower end the blends would
    /// vanish (infinite acceleration), above the upper end the two blends
    /// would overlap. The upper end itself is the triangular (bang-bang)
    /// profile with no cruise phase. For `s0 == sf` only `v = 0` is
    /// admissible.
    ///
    /// # Errors
    /// As [`Lspb::new`], plus [`TrajectoryError::NonFinite`] for a
    /// non-finite `v` and [`TrajectoryError::CruiseVelocityOutOfRange`] for a
    /// `v` outside the admissible interval (or so close to its lower end that
    /// the blend time rounds to zero).
    pub fn with_velocity(s0: f64, sf: f64, t0: f64, tf: f64, v: f64) -> Result<Self> {
        check_inputs(s0, sf, t0, tf)?;
        if !v.is_finite() {
            return Err(TrajectoryError::NonFinite {
                what: "cruise velocity",
            });
        }
        Self::build(s0, sf, t0, tf, v)
    }

    /// The admissible cruise-velocity magnitudes `(|Δs|/T, 2|Δs|/T]` as
    /// `(exclusive_min, inclusive_max)`; both are 0 when `s0 == sf`.
    ///
    /// # Errors
    /// As [`Lspb::new`].
    pub fn admissible_velocity(s0: f64, sf: f64, t0: f64, tf: f64) -> Result<(f64, f64)> {
        let (ds, duration) = check_inputs(s0, sf, t0, tf)?;
        let min = ds.abs() / duration;
        Ok((min, 2.0 * min))
    }

    fn build(s0: f64, sf: f64, t0: f64, tf: f64, v: f64) -> Result<Self> {
        let ds = sf - s0;
        let duration = tf - t0;
        let min = ds.abs() / duration;
        let max = 2.0 * min;
        let out_of_range = TrajectoryError::CruiseVelocityOutOfRange { v, min, max };
        if ds == 0.0 {
            if v != 0.0 {
                return Err(out_of_range);
            }
            return Ok(Self {
                s0,
                sf,
                t0,
                tf,
                v: 0.0,
                ta: 0.0,
                a: 0.0,
            });
        }
        if v.signum() != ds.signum() {
            return Err(out_of_range);
        }
        // T_a = (s0 − sf + v·T)/v written as T − Δs/v, which cannot overflow;
        // admissible velocities are exactly those with 0 < T_a ≤ T/2. A
        // relative slack of a few ulps accepts v = 2Δs/T computed by the
        // caller with rounding.
        let ta = duration - ds / v;
        let half = 0.5 * duration;
        if !(ta > 0.0 && ta <= half * (1.0 + 4.0 * f64::EPSILON)) {
            return Err(out_of_range);
        }
        let ta = ta.min(half);
        let a = v / ta;
        // Just above the lower end the acceleration can overflow.
        if !a.is_finite() {
            return Err(out_of_range);
        }
        Ok(Self {
            s0,
            sf,
            t0,
            tf,
            v,
            ta,
            a,
        })
    }

    /// Cruise velocity `v`.
    pub fn cruise_velocity(&self) -> f64 {
        self.v
    }

    /// Blend (acceleration) time `T_a`.
    pub fn blend_time(&self) -> f64 {
        self.ta
    }

    /// Acceleration magnitude during the blends, `a = v/T_a` (signed like `v`).
    pub fn blend_acceleration(&self) -> f64 {
        self.a
    }

    /// Start position `s0`.
    pub fn start_position(&self) -> f64 {
        self.s0
    }

    /// Final position `sf`.
    pub fn end_position(&self) -> f64 {
        self.sf
    }
}

fn check_inputs(s0: f64, sf: f64, t0: f64, tf: f64) -> Result<(f64, f64)> {
    let duration = check_interval(t0, tf)?;
    let ds = sf - s0;
    if !ds.is_finite() {
        return Err(TrajectoryError::NonFinite { what: "positions" });
    }
    Ok((ds, duration))
}

impl Profile for Lspb {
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
        let duration = self.tf - self.t0;
        let tau = (t - self.t0).clamp(0.0, duration);
        let (position, velocity, acceleration) = if self.v == 0.0 {
            (self.s0, 0.0, 0.0)
        } else if tau <= self.ta {
            (self.s0 + 0.5 * self.a * tau * tau, self.a * tau, self.a)
        } else if tau <= duration - self.ta {
            (self.s0 + self.v * (tau - 0.5 * self.ta), self.v, 0.0)
        } else {
            let r = duration - tau;
            (self.sf - 0.5 * self.a * r * r, self.a * r, -self.a)
        };
        ProfileState {
            time: t,
            position,
            velocity,
            acceleration,
        }
    }
}
