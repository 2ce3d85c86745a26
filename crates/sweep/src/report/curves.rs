//! Learning curves across seeds: each run's logged rows carried forward onto a common grid of
//! steps, then per grid point the median and a 95 % bootstrap interval of the median.

use crate::report::runs::CurvePoint;
use crate::report::stats::{bootstrap_interval, median, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED};

/// Points of the common grid.
pub const GRID_POINTS: usize = 100;

/// A curve band: per grid step, the median and the interval over the runs logged there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Band {
    /// Grid steps.
    pub steps: Vec<f64>,
    /// Median across runs.
    pub median: Vec<f64>,
    /// Interval low end.
    pub lo: Vec<f64>,
    /// Interval high end.
    pub hi: Vec<f64>,
}

/// The value of a curve at `step`: its last logged row at or before it (none before the
/// first row).
pub fn carried(curve: &[CurvePoint], step: f64, f: fn(&CurvePoint) -> f64) -> Option<f64> {
    let i = curve.partition_point(|p| p.step <= step);
    (i > 0).then(|| f(&curve[i - 1]))
}

/// The band of one quantity (`f`) over several runs' curves.
pub fn band(curves: &[&[CurvePoint]], f: fn(&CurvePoint) -> f64) -> Band {
    let end = curves
        .iter()
        .filter_map(|c| c.last().map(|p| p.step))
        .fold(0.0, f64::max);
    let mut b = Band::default();
    if end <= 0.0 {
        return b;
    }
    for i in 1..=GRID_POINTS {
        let step = end * i as f64 / GRID_POINTS as f64;
        let xs: Vec<f64> = curves.iter().filter_map(|c| carried(c, step, f)).collect();
        if xs.is_empty() {
            continue;
        }
        let (lo, hi) = bootstrap_interval(
            std::slice::from_ref(&xs),
            median,
            0.95,
            BOOTSTRAP_RESAMPLES,
            BOOTSTRAP_SEED.wrapping_add(i as u64),
        );
        b.steps.push(step);
        b.median.push(median(&xs));
        b.lo.push(lo);
        b.hi.push(hi);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(step: f64, success: f64) -> CurvePoint {
        CurvePoint {
            step,
            success,
            reward: 0.0,
            length: 0.0,
        }
    }

    #[test]
    fn rows_are_carried_forward_and_medians_taken_across_runs() {
        let a = [p(10.0, 0.0), p(50.0, 1.0)];
        assert_eq!(carried(&a, 5.0, |p| p.success), None);
        assert_eq!(carried(&a, 10.0, |p| p.success), Some(0.0));
        assert_eq!(carried(&a, 49.0, |p| p.success), Some(0.0));
        assert_eq!(carried(&a, 100.0, |p| p.success), Some(1.0));
        let b = [p(10.0, 0.5), p(100.0, 0.5)];
        let c = [p(10.0, 0.2), p(100.0, 0.2)];
        let band = band(&[&a, &b, &c], |p| p.success);
        // At the end: values 1.0, 0.5, 0.2 → median 0.5, interval within [0.2, 1.0].
        let last = band.steps.len() - 1;
        assert_eq!(band.steps[last], 100.0);
        assert_eq!(band.median[last], 0.5);
        assert!(band.lo[last] >= 0.2 && band.hi[last] <= 1.0);
    }
}
