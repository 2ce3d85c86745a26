//! Learning-rate schedules: the rate as a function of SB3's `progress_remaining`, which falls
//! from 1 at the first step of a run to 0 at its last (`1 − num_timesteps / total_timesteps`,
//! read after each collection round, before that round's updates).

use serde::{Deserialize, Serialize};

/// How the learning rate of every optimizer of an agent (actor, critics, SAC's temperature)
/// changes over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LrSchedule {
    /// The configured rate throughout (SB3's default, the published runs).
    #[default]
    Constant,
    /// The configured rate times `progress_remaining`: falls linearly to 0 at the end of the
    /// run (RL Baselines3 Zoo's `lin_<rate>`).
    Linear,
}

impl LrSchedule {
    /// The rate for `base` at `progress_remaining` (clamped to [0, 1]).
    pub fn rate(self, base: f64, progress_remaining: f64) -> f64 {
        match self {
            LrSchedule::Constant => base,
            LrSchedule::Linear => base * progress_remaining.clamp(0.0, 1.0),
        }
    }
}

/// An agent's learning rate: the configured rate, its schedule and where the run stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduledRate {
    base: f64,
    schedule: LrSchedule,
    progress_remaining: f64,
}

impl ScheduledRate {
    /// `base` under `schedule`, at the start of a run (progress remaining 1).
    pub fn new(base: f64, schedule: LrSchedule) -> Self {
        Self {
            base,
            schedule,
            progress_remaining: 1.0,
        }
    }

    /// Records how much of the run is left (1 at the start, 0 at the end).
    pub fn set_progress_remaining(&mut self, progress_remaining: f64) {
        self.progress_remaining = progress_remaining;
    }

    /// The rate now.
    pub fn rate(&self) -> f64 {
        self.schedule.rate(self.base, self.progress_remaining)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_falls_from_the_rate_to_zero() {
        let s = LrSchedule::Linear;
        assert_eq!(s.rate(1e-3, 1.0), 1e-3);
        assert_eq!(s.rate(1e-3, 0.25), 2.5e-4);
        assert_eq!(s.rate(1e-3, 0.0), 0.0);
        assert_eq!(s.rate(1e-3, -0.5), 0.0);
        assert_eq!(s.rate(1e-3, 1.5), 1e-3);
        assert_eq!(LrSchedule::Constant.rate(1e-3, 0.1), 1e-3);
        assert_eq!(LrSchedule::default(), LrSchedule::Constant);
        let mut r = ScheduledRate::new(1e-3, LrSchedule::Linear);
        assert_eq!(r.rate(), 1e-3);
        r.set_progress_remaining(0.5);
        assert_eq!(r.rate(), 5e-4);
    }
}
