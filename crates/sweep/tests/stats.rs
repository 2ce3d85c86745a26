//! The report's statistics against an independent computation: numpy's median and mean,
//! scipy's `trim_mean(x, 0.25)` (rliable's IQM) and the stratified bootstrap distribution
//! enumerated exactly by numpy (fixtures/stats_reference.py over fixtures/stats_samples.csv;
//! its output, fixtures/stats_expected.csv, is committed so CI needs no Python).

use std::collections::BTreeMap;

use armgym_sweep::report::stats::{
    bootstrap_distribution, bootstrap_interval, iqm, mean, median, percentile, Estimate,
};

fn samples() -> BTreeMap<String, BTreeMap<usize, Vec<f64>>> {
    let text = include_str!("fixtures/stats_samples.csv");
    let mut out: BTreeMap<String, BTreeMap<usize, Vec<f64>>> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        out.entry(f[0].into())
            .or_default()
            .entry(f[1].parse().unwrap())
            .or_default()
            .push(f[2].parse().unwrap());
    }
    out
}

fn expected() -> BTreeMap<(String, String), f64> {
    include_str!("fixtures/stats_expected.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            ((f[0].to_string(), f[1].to_string()), f[2].parse().unwrap())
        })
        .collect()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs reference {b} (tolerance {tol})"
    );
}

#[test]
fn median_mean_and_iqm_equal_numpy_and_scipy() {
    let exp = expected();
    for (case, strata) in samples() {
        let x: Vec<f64> = strata.values().flatten().copied().collect();
        let e = |s: &str| exp[&(case.clone(), s.to_string())];
        close(median(&x), e("median"), 1e-12, &format!("{case} median"));
        close(mean(&x), e("mean"), 1e-9, &format!("{case} mean"));
        close(iqm(&x), e("iqm"), 1e-9, &format!("{case} iqm"));
    }
}

#[test]
fn the_stratified_bootstrap_matches_the_enumerated_distribution() {
    const RESAMPLES: usize = 40_000;
    let exp = expected();
    for (case, strata) in samples() {
        let strata: Vec<Vec<f64>> = strata.into_values().collect();
        for (name, stat) in [("iqm", iqm as fn(&[f64]) -> f64), ("mean", mean)] {
            let e = |s: &str| exp[&(case.clone(), format!("boot_{name}_{s}"))];
            let d = bootstrap_distribution(&strata, stat, RESAMPLES, 7);
            let m = mean(&d);
            let sd = (d.iter().map(|v| (v - m).powi(2)).sum::<f64>() / d.len() as f64).sqrt();
            let what = format!("{case} {name}");
            // Monte Carlo error of the mean: 5 standard errors.
            close(
                m,
                e("mean"),
                5.0 * e("std") / (RESAMPLES as f64).sqrt() + 1e-12,
                &format!("{what} mean"),
            );
            close(
                sd,
                e("std"),
                0.03 * e("std") + 1e-12,
                &format!("{what} std"),
            );
            let mut s = d.clone();
            s.sort_by(f64::total_cmp);
            let spread = e("hi") - e("lo");
            let tol = 0.06 * spread + 1e-12;
            for (q, end) in [(2.5, "lo"), (97.5, "hi")] {
                // Between the interpolated percentile and the inverted-CDF quantile (they
                // differ where the distribution has atoms), up to the Monte Carlo tolerance.
                let (a, b) = (e(end), e(&format!("{end}_cdf")));
                let got = percentile(&s, q);
                assert!(
                    got >= a.min(b) - tol && got <= a.max(b) + tol,
                    "{what} {q} %: {got} outside [{a}, {b}] ± {tol}"
                );
            }
        }
    }
}

#[test]
fn the_report_interval_is_the_bootstrap_interval_of_the_iqm() {
    let exp = expected();
    let five: Vec<f64> = samples()["five"][&0].clone();
    let est = Estimate::of(&five);
    assert_eq!(est.n, 5);
    close(est.iqm, exp[&("five".into(), "iqm".into())], 1e-12, "iqm");
    let (lo, hi) = (
        exp[&("five".into(), "boot_iqm_lo".into())],
        exp[&("five".into(), "boot_iqm_hi".into())],
    );
    // 2 000 resamples: the ends within a tenth of the exact interval's width.
    close(est.lo, lo, 0.1 * (hi - lo), "lo");
    close(est.hi, hi, 0.1 * (hi - lo), "hi");
    assert!(est.lo <= est.iqm && est.iqm <= est.hi);
    // Seeded: the same every time.
    assert_eq!(Estimate::of(&five), est);
    // Pooling the strata (resampling across them) would widen the interval of the mean several
    // times over: the enumerated stratified interval is [5.33, 6.67].
    let strata: Vec<Vec<f64>> = samples()["strata"].values().cloned().collect();
    let (l, h) = bootstrap_interval(&strata, mean, 0.95, 20_000, 3);
    close(
        l,
        exp[&("strata".into(), "boot_mean_lo".into())],
        0.2,
        "strata lo",
    );
    close(
        h,
        exp[&("strata".into(), "boot_mean_hi".into())],
        0.2,
        "strata hi",
    );
}
