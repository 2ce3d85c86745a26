//! A figure beside the thesis's: beats (interval entirely on the better side), within (the
//! interval holds the thesis's figure), misses (entirely on the worse side).

use crate::report::metric::Better;

/// The verdict on one figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The whole interval is better than the thesis's figure.
    Beats,
    /// The interval holds the thesis's figure.
    Within,
    /// The whole interval is worse.
    Misses,
    /// Not compared: the runs are not the thesis's length (100 000 steps), so their training
    /// figures measure another thing.
    OtherLength,
    /// Not decidable: runs that never reached the criterion make the interval a lower bound
    /// that lies below the thesis's figure, or the metric has no direction.
    Undecided,
}

impl Verdict {
    /// The word in report.md and report.csv.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Beats => "beats",
            Verdict::Within => "within",
            Verdict::Misses => "misses",
            Verdict::Undecided => "undecided",
            Verdict::OtherLength => "other run length",
        }
    }
}

/// The verdict for the interval `[lo, hi]` against the thesis's `thesis`. With `censored`
/// values (first steps of runs that never reached the criterion, counted at the run's length),
/// the true interval lies at or above the one computed: a lower-is-better figure can then only
/// be declared missed.
pub fn verdict(lo: f64, hi: f64, thesis: f64, better: Better, censored: bool) -> Verdict {
    if !(lo.is_finite() && hi.is_finite() && thesis.is_finite()) {
        return Verdict::Undecided;
    }
    match better {
        Better::Neither => Verdict::Undecided,
        Better::Higher if lo > thesis => Verdict::Beats,
        Better::Higher if hi < thesis => Verdict::Misses,
        Better::Higher => Verdict::Within,
        Better::Lower if lo > thesis => Verdict::Misses,
        Better::Lower if censored => Verdict::Undecided,
        Better::Lower if hi < thesis => Verdict::Beats,
        Better::Lower => Verdict::Within,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_follow_the_direction_and_the_interval() {
        assert_eq!(
            verdict(0.97, 0.99, 0.96, Better::Higher, false),
            Verdict::Beats
        );
        assert_eq!(
            verdict(0.95, 0.99, 0.96, Better::Higher, false),
            Verdict::Within
        );
        assert_eq!(
            verdict(0.90, 0.95, 0.96, Better::Higher, false),
            Verdict::Misses
        );
        assert_eq!(
            verdict(0.001, 0.002, 0.0024, Better::Lower, false),
            Verdict::Beats
        );
        assert_eq!(
            verdict(0.003, 0.004, 0.0024, Better::Lower, false),
            Verdict::Misses
        );
        // An interval that touches the figure holds it.
        assert_eq!(
            verdict(0.96, 0.99, 0.96, Better::Higher, false),
            Verdict::Within
        );
        assert_eq!(
            verdict(1.0, 1.0, 1.0, Better::Higher, false),
            Verdict::Within
        );
        // Censored first steps: a lower bound below the figure decides nothing …
        assert_eq!(
            verdict(5000.0, 8000.0, 9395.0, Better::Lower, true),
            Verdict::Undecided
        );
        // … one above it is a miss.
        assert_eq!(
            verdict(10000.0, 20000.0, 9395.0, Better::Lower, true),
            Verdict::Misses
        );
    }
}
