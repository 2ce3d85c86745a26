//! Bézier curves: Bernstein form vs de Casteljau, derivatives, sampling.

mod common;

use armgym_trajectory::{bernstein, binomial, Bezier, TrajectoryError};
use common::{max_abs_diff, Rng};
use nalgebra::Vector3;

#[test]
fn binomial_coefficients() {
    assert_eq!(binomial(0, 0), 1.0);
    assert_eq!(binomial(10, 3), 120.0);
    assert_eq!(binomial(10, 7), 120.0);
    assert_eq!(binomial(52, 5), 2_598_960.0);
    assert_eq!(binomial(60, 30), 118_264_581_564_861_424.0);
    assert_eq!(binomial(3, 4), 0.0);
    for n in 0..30 {
        let row: f64 = (0..=n).map(|k| binomial(n, k)).sum();
        assert_eq!(row, 2f64.powi(n as i32));
    }
}

#[test]
fn bernstein_basis_properties() {
    let mut rng = Rng::new(21);
    for n in 0..15 {
        for _ in 0..20 {
            let t = rng.unit();
            let values: Vec<f64> = (0..=n).map(|i| bernstein(n, i, t)).collect();
            assert!(values.iter().all(|&b| b >= 0.0));
            assert!((values.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        }
        // 0^0 = 1 at the ends.
        assert_eq!(bernstein(n, 0, 0.0), 1.0);
        assert_eq!(bernstein(n, n, 1.0), 1.0);
    }
    assert_eq!(bernstein(3, 1, 0.5), 3.0 * 0.125);
    assert_eq!(bernstein(3, 5, 0.5), 0.0);
}

#[test]
fn bernstein_sum_equals_de_casteljau() {
    let mut rng = Rng::new(22);
    for n in 0..=12 {
        for dim in 1..=4 {
            let pts = rng.points(n + 1, dim);
            let c = Bezier::new(&pts).unwrap();
            assert_eq!(c.degree(), n);
            assert_eq!(c.dim(), dim);
            for _ in 0..20 {
                let t = rng.unit();
                let e = max_abs_diff(&c.eval_bernstein(t), &c.eval_de_casteljau(t));
                assert!(e < 1e-13, "n={n}: {e}");
            }
        }
    }
}

#[test]
fn cubic_matches_explicit_formula() {
    let p = [[0.0, 0.0], [1.0, 3.0], [4.0, 3.0], [5.0, -1.0]];
    let c = Bezier::new(&p).unwrap();
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        let s = 1.0 - t;
        let want: Vec<f64> = (0..2)
            .map(|d| {
                s * s * s * p[0][d]
                    + 3.0 * s * s * t * p[1][d]
                    + 3.0 * s * t * t * p[2][d]
                    + t * t * t * p[3][d]
            })
            .collect();
        assert!(max_abs_diff(&c.eval(t), &want) < 1e-14);
    }
}

#[test]
fn endpoints_and_clamping() {
    let mut rng = Rng::new(23);
    let pts = rng.points(6, 3);
    let c = Bezier::new(&pts).unwrap();
    assert_eq!(c.eval(0.0), pts[0]);
    assert_eq!(c.eval(1.0), pts[5]);
    assert_eq!(c.eval_bernstein(0.0), pts[0]);
    assert_eq!(c.eval_bernstein(1.0), pts[5]);
    assert_eq!(c.eval(-2.0), pts[0]);
    assert_eq!(c.eval(3.0), pts[5]);
    assert!(c.eval(f64::NAN).iter().all(|x| x.is_nan()));
    let v: Vector3<f64> = c.eval_vector(1.0).unwrap();
    assert_eq!(v.as_slice(), pts[5].as_slice());
    assert!(matches!(
        c.eval_vector::<2>(0.5),
        Err(TrajectoryError::LengthMismatch { .. })
    ));
    let samples = c.sample(11).unwrap();
    assert_eq!(samples.len(), 11);
    assert_eq!(samples[0], pts[0]);
    assert_eq!(samples[10], pts[5]);
    assert!(max_abs_diff(&samples[3], &c.eval(0.3)) < 1e-15);
}

#[test]
fn derivatives_match_finite_differences() {
    let mut rng = Rng::new(24);
    for n in 1..=9 {
        let pts = rng.points(n + 1, 3);
        let c = Bezier::new(&pts).unwrap();
        let h = 1e-6;
        for _ in 0..10 {
            let t = rng.range(0.01, 0.99);
            for order in 1..=3 {
                let lower = |x| c.eval_derivative(x, order - 1);
                let fd: Vec<f64> = lower(t + h)
                    .iter()
                    .zip(lower(t - h))
                    .map(|(u, l)| (u - l) / (2.0 * h))
                    .collect();
                let d = c.eval_derivative(t, order);
                let scale = d.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                assert!(max_abs_diff(&d, &fd) / scale < 1e-6, "n={n} order={order}");
            }
        }
        // End tangents: n (P1 − P0) and n (Pn − Pn−1).
        let d0 = c.eval_derivative(0.0, 1);
        let d1 = c.eval_derivative(1.0, 1);
        for k in 0..3 {
            assert!((d0[k] - n as f64 * (pts[1][k] - pts[0][k])).abs() < 1e-13);
            assert!((d1[k] - n as f64 * (pts[n][k] - pts[n - 1][k])).abs() < 1e-13);
        }
        // Orders above the degree vanish.
        assert!(c.eval_derivative(0.4, n + 1).iter().all(|&x| x == 0.0));
        assert_eq!(c.eval_derivative(0.4, 0), c.eval(0.4));
    }
    let constant = Bezier::new(&[[2.0, 3.0]]).unwrap();
    assert_eq!(constant.degree(), 0);
    assert_eq!(constant.derivative().eval(0.3), vec![0.0, 0.0]);
}

#[test]
fn construction_errors() {
    assert!(matches!(
        Bezier::new::<[f64; 3]>(&[]),
        Err(TrajectoryError::EmptyPoints)
    ));
    assert!(matches!(
        Bezier::new(&[[0.0; 0]]),
        Err(TrajectoryError::ZeroDimension)
    ));
    assert!(matches!(
        Bezier::new(&[vec![0.0, 1.0], vec![f64::INFINITY, 0.0]]),
        Err(TrajectoryError::NonFinite { .. })
    ));
    let c = Bezier::new(&[[0.0, 1.0], [1.0, 1.0]]).unwrap();
    let mut out = [0.0; 3];
    assert!(c.eval_into(0.5, &mut out).is_err());
}
