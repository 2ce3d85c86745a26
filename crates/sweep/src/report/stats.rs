//! Interval estimates for few-seed RL results (Agarwal et al., NeurIPS 2021, "Deep RL at the
//! Edge of the Statistical Precipice", the rliable library): median, interquartile mean and a
//! stratified-bootstrap percentile interval.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Resamples of the bootstrap (the issue asks for at least 2 000).
pub const BOOTSTRAP_RESAMPLES: usize = 2000;
/// The bootstrap's seed: a report is the same every time it is made.
pub const BOOTSTRAP_SEED: u64 = 20_211_206;

/// The arithmetic mean; NaN for no values.
pub fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.iter().sum::<f64>() / xs.len() as f64
}

fn sorted(xs: &[f64]) -> Vec<f64> {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v
}

/// The median (the mean of the two middle values for an even count, as numpy's); NaN for no
/// values.
pub fn median(xs: &[f64]) -> f64 {
    percentile(&sorted(xs), 50.0)
}

/// The interquartile mean: the mean of the values left after cutting ⌊n/4⌋ from each end of
/// the sorted values — scipy's `trim_mean(x, 0.25)`, which rliable's IQM is. For n < 4 it is the
/// mean. NaN for no values.
pub fn iqm(xs: &[f64]) -> f64 {
    let v = sorted(xs);
    let cut = v.len() / 4;
    mean(&v[cut..v.len() - cut])
}

/// The `q`-th percentile (0–100) of sorted values, linearly interpolated between the closest
/// ranks (numpy's default); NaN for no values.
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let pos = q / 100.0 * (n - 1) as f64;
            let lo = pos.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            let frac = pos - lo as f64;
            sorted[lo] + (sorted[hi] - sorted[lo]) * frac
        }
    }
}

/// A statistic of a sample.
pub type Statistic = fn(&[f64]) -> f64;

/// The stratified bootstrap's distribution of `stat`: each resample draws, with replacement,
/// as many values from each stratum as it has (a group of runs is one stratum; an aggregate
/// over a table's rows has one per row), then applies `stat` to them all together.
pub fn bootstrap_distribution(
    strata: &[Vec<f64>],
    stat: Statistic,
    resamples: usize,
    seed: u64,
) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let total: usize = strata.iter().map(Vec::len).sum();
    let mut sample = Vec::with_capacity(total);
    let mut out = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        sample.clear();
        for s in strata.iter().filter(|s| !s.is_empty()) {
            for _ in 0..s.len() {
                sample.push(s[rng.random_range(0..s.len())]);
            }
        }
        out.push(stat(&sample));
    }
    out
}

/// The percentile interval at `confidence` (0.95: the 2.5th and 97.5th percentiles) of the
/// stratified bootstrap of `stat`; `(NaN, NaN)` without values.
pub fn bootstrap_interval(
    strata: &[Vec<f64>],
    stat: Statistic,
    confidence: f64,
    resamples: usize,
    seed: u64,
) -> (f64, f64) {
    if strata.iter().all(Vec::is_empty) {
        return (f64::NAN, f64::NAN);
    }
    let d = sorted(&bootstrap_distribution(strata, stat, resamples, seed));
    let tail = (1.0 - confidence) / 2.0 * 100.0;
    (percentile(&d, tail), percentile(&d, 100.0 - tail))
}

/// The figures the report gives for one metric of one group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Values.
    pub n: usize,
    /// Median.
    pub median: f64,
    /// Interquartile mean.
    pub iqm: f64,
    /// Mean.
    pub mean: f64,
    /// 95 % stratified-bootstrap interval of the IQM: low end.
    pub lo: f64,
    /// High end.
    pub hi: f64,
}

impl Estimate {
    /// The estimate of one sample (one stratum), with [`BOOTSTRAP_RESAMPLES`] resamples.
    pub fn of(xs: &[f64]) -> Self {
        let (lo, hi) = bootstrap_interval(
            &[xs.to_vec()],
            iqm,
            0.95,
            BOOTSTRAP_RESAMPLES,
            BOOTSTRAP_SEED,
        );
        Self {
            n: xs.len(),
            median: median(xs),
            iqm: iqm(xs),
            mean: mean(xs),
            lo,
            hi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_worked_cases() {
        // Sorted 1 2 3 4 100: cut one each end → mean(2, 3, 4) = 3.
        assert_eq!(iqm(&[100.0, 2.0, 1.0, 4.0, 3.0]), 3.0);
        // n = 8: cut 2 each end → mean(3, 4, 5, 6) = 4.5.
        assert_eq!(iqm(&[8.0, 7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0]), 4.5);
        assert_eq!(iqm(&[1.0, 5.0]), 3.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        // numpy.percentile([1, 2, 3, 4], 2.5) = 1.075.
        assert!((percentile(&[1.0, 2.0, 3.0, 4.0], 2.5) - 1.075).abs() < 1e-12);
        assert!(iqm(&[]).is_nan());
    }

    #[test]
    fn a_constant_sample_has_a_point_interval() {
        let (lo, hi) = bootstrap_interval(&[vec![2.0; 5]], iqm, 0.95, 500, 1);
        assert_eq!((lo, hi), (2.0, 2.0));
    }

    #[test]
    fn strata_are_resampled_within_themselves() {
        // Each stratum constant: every resample holds three 0s and two 10s, so the mean is 4.
        let d = bootstrap_distribution(&[vec![0.0; 3], vec![10.0; 2]], mean, 200, 3);
        assert!(d.iter().all(|&m| (m - 4.0).abs() < 1e-12));
    }
}
