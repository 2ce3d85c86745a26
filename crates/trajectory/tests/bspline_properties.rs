//! Properties of B-spline bases, curves, knots, interpolation and fitting.

mod common;

use armgym_trajectory::{
    basis_function, bernstein, clamped_uniform_knots, find_span, generate_knot_vector,
    knot_vector_by_averaging, nonzero_basis_derivatives_into, nonzero_basis_into, parameters,
    validate_knots, BSpline, Bezier, KnotMethod, TrajectoryError,
};
use common::{max_abs_diff, Rng};
use nalgebra::DMatrix;

/// Random valid splines: degree 0..=5, dimension 1..=4, clamped or not.
fn random_splines(seed: u64, count: usize) -> Vec<BSpline> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let p = rng.int(0, 5);
        let n = rng.int(p + 1, p + 8);
        let dim = rng.int(1, 4);
        let clamped = rng.unit() < 0.6;
        let knots = rng.knots(n, p, clamped);
        if let Ok(s) = BSpline::new(p, knots, &rng.points(n, dim)) {
            out.push(s);
        }
    }
    out
}

/// Parameters in the domain: random ones, every knot inside it, both ends.
fn test_params(s: &BSpline, rng: &mut Rng) -> Vec<f64> {
    let (a, b) = s.domain();
    let mut ts: Vec<f64> = (0..12).map(|_| rng.range(a, b)).collect();
    ts.extend(s.knots().iter().copied().filter(|&k| k >= a && k <= b));
    ts.push(a);
    ts.push(b);
    ts
}

#[test]
fn basis_is_a_partition_of_unity() {
    let mut rng = Rng::new(1);
    for s in random_splines(11, 200) {
        let p = s.degree();
        let n = s.num_control_points();
        for t in test_params(&s, &mut rng) {
            let values: Vec<f64> = (0..n).map(|j| basis_function(s.knots(), j, p, t)).collect();
            assert!(values.iter().all(|&v| v >= -1e-15), "negative basis");
            let sum: f64 = values.iter().sum();
            assert!((sum - 1.0).abs() < 1e-13, "sum {sum} at t={t}, p={p}");
            // The fast path gives the same non-zero functions.
            let mut fast = vec![0.0; p + 1];
            let span = nonzero_basis_into(s.knots(), p, t, &mut fast).unwrap();
            assert_eq!(Some(span), find_span(s.knots(), p, t));
            assert!((fast.iter().sum::<f64>() - 1.0).abs() < 1e-13);
            for (j, v) in values.iter().enumerate() {
                let f = if j + p >= span && j <= span {
                    fast[j + p - span]
                } else {
                    0.0
                };
                assert!((v - f).abs() < 1e-13, "N_{j},{p}({t}): {v} vs {f}");
            }
        }
    }
}

#[test]
fn fast_evaluation_equals_cox_de_boor() {
    let mut rng = Rng::new(2);
    for s in random_splines(12, 200) {
        for t in test_params(&s, &mut rng) {
            let e = max_abs_diff(&s.eval(t), &s.eval_cox_de_boor(t));
            assert!(e < 1e-13, "t={t}: {e}");
        }
    }
}

#[test]
fn clamped_splines_interpolate_end_control_points() {
    let mut rng = Rng::new(3);
    for p in 1..=5 {
        for n in p + 1..p + 6 {
            let knots = rng.knots(n, p, true);
            let pts = rng.points(n, 3);
            let s = BSpline::new(p, knots, &pts).unwrap();
            assert!(s.is_clamped());
            assert!(max_abs_diff(&s.eval(0.0), &pts[0]) < 1e-15);
            assert!(max_abs_diff(&s.eval(1.0), &pts[n - 1]) < 1e-15);
            // Clamping outside the domain.
            assert_eq!(s.eval(-3.0), s.eval(0.0));
            assert_eq!(s.eval(7.0), s.eval(1.0));
        }
    }
}

#[test]
fn derivatives_match_central_differences() {
    let mut rng = Rng::new(4);
    let mut checked = 0;
    for s in random_splines(13, 200) {
        let (a, b) = s.domain();
        let h = 1e-6 * (b - a);
        for _ in 0..10 {
            let t = rng.range(a, b);
            // Central differences need both sides in one smooth span.
            let near_knot = s.knots().iter().any(|&k| (k - t).abs() < 10.0 * h);
            if near_knot || t - h < a || t + h > b {
                continue;
            }
            for order in 1..=2 {
                let lower = |x| s.eval_derivative(x, order - 1);
                let fd: Vec<f64> = lower(t + h)
                    .iter()
                    .zip(lower(t - h))
                    .map(|(u, l)| (u - l) / (2.0 * h))
                    .collect();
                let d = s.eval_derivative(t, order);
                let scale = d.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                let e = max_abs_diff(&d, &fd) / scale;
                assert!(e < 1e-5, "order {order}, p={}, t={t}: {e}", s.degree());
                checked += 1;
            }
        }
    }
    assert!(
        checked > 1000,
        "only {checked} finite-difference checks ran"
    );
}

#[test]
fn derivative_curves_match_direct_derivatives() {
    let mut rng = Rng::new(5);
    for s in random_splines(14, 150) {
        for order in 0..=s.degree() + 1 {
            let curve = s.derivative_of_order(order);
            assert_eq!(curve.degree(), s.degree().saturating_sub(order));
            for t in test_params(&s, &mut rng) {
                let direct = s.eval_derivative(t, order);
                let via = curve.eval(t);
                let scale = direct.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                let e = max_abs_diff(&direct, &via) / scale;
                assert!(e < 1e-10, "order {order}, p={}, t={t}: {e}", s.degree());
            }
        }
        // Above the degree everything vanishes.
        assert!(s
            .eval_derivative(0.5, s.degree() + 1)
            .iter()
            .all(|&x| x == 0.0));
    }
}

#[test]
fn basis_derivatives_sum_to_zero_and_match_curve() {
    let mut rng = Rng::new(6);
    for s in random_splines(15, 100) {
        let p = s.degree();
        for t in test_params(&s, &mut rng) {
            for order in 1..=p {
                let mut d = vec![0.0; p + 1];
                let span = nonzero_basis_derivatives_into(s.knots(), p, t, order, &mut d).unwrap();
                let sum: f64 = d.iter().sum();
                let scale = d.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                assert!(sum.abs() / scale < 1e-10, "derivative basis sum {sum}");
                let mut c = vec![0.0; s.dim()];
                for (j, w) in d.iter().enumerate() {
                    for (k, x) in c.iter_mut().enumerate() {
                        *x += w * s.control_point(span - p + j).unwrap()[k];
                    }
                }
                let want = s.eval_derivative(t, order);
                let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                assert!(max_abs_diff(&c, &want) / scale < 1e-12);
            }
        }
    }
}

#[test]
fn basis_at_domain_end_is_left_limit() {
    // Repeated interior knot right before the end: [t_4, t_5] would be empty.
    let knots = vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0];
    // n = 5 control points, p = 2: the domain end t_5 = 1 with t_4 = 1.
    assert_eq!(find_span(&knots, 2, 1.0), Some(3));
    let mut b = [0.0; 3];
    nonzero_basis_into(&knots, 2, 1.0, &mut b).unwrap();
    let mut near = [0.0; 3];
    nonzero_basis_into(&knots, 2, 1.0 - 1e-12, &mut near).unwrap();
    assert!(max_abs_diff(&b, &near) < 1e-10);
    // Degree 0: half-open intervals, the last one closed.
    let k0 = [0.0, 0.5, 1.0];
    assert_eq!(basis_function(&k0, 0, 0, 0.5), 0.0);
    assert_eq!(basis_function(&k0, 1, 0, 0.5), 1.0);
    assert_eq!(basis_function(&k0, 1, 0, 1.0), 1.0);
    assert_eq!(basis_function(&k0, 0, 0, 0.0), 1.0);
    assert_eq!(basis_function(&k0, 0, 0, -0.1), 0.0);
    // Functions that do not exist are 0; NaN gives NaN.
    assert_eq!(basis_function(&k0, 5, 0, 0.5), 0.0);
    assert!(basis_function(&k0, 0, 0, f64::NAN).is_nan());
}

#[test]
fn bezier_knots_give_bernstein_basis() {
    let mut rng = Rng::new(7);
    for p in 0..=6 {
        let mut knots = vec![0.0; p + 1];
        knots.extend(vec![1.0; p + 1]);
        for _ in 0..20 {
            let t = rng.unit();
            for i in 0..=p {
                let b = basis_function(&knots, i, p, t);
                assert!((b - bernstein(p, i, t)).abs() < 1e-14);
            }
        }
        let pts = rng.points(p + 1, 3);
        let spline = BSpline::new(p, knots, &pts).unwrap();
        let bez = Bezier::new(&pts).unwrap();
        assert_eq!(bez.to_bspline(), spline);
        for _ in 0..10 {
            let t = rng.unit();
            assert!(max_abs_diff(&spline.eval(t), &bez.eval(t)) < 1e-14);
        }
    }
}

#[test]
fn thesis_knot_vector_formula() {
    let pts: Vec<[f64; 2]> = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [4.0, 6.0], [4.0, 7.0]];
    // Chord lengths 1, 2, 5, 1 → u = [0, 1/9, 3/9, 8/9, 1].
    let u = parameters(&pts, KnotMethod::ChordLength).unwrap();
    let want = [0.0, 1.0 / 9.0, 3.0 / 9.0, 8.0 / 9.0, 1.0];
    assert!(max_abs_diff(&u, &want) < 1e-15);
    let uc = parameters(&pts, KnotMethod::Centripetal).unwrap();
    let s = 1.0 + 2f64.sqrt() + 5f64.sqrt() + 1.0;
    let wc = [
        0.0,
        1.0 / s,
        (1.0 + 2f64.sqrt()) / s,
        (1.0 + 2f64.sqrt() + 5f64.sqrt()) / s,
        1.0,
    ];
    assert!(max_abs_diff(&uc, &wc) < 1e-15);
    assert_eq!(
        parameters(&pts, KnotMethod::UniformlySpaced).unwrap(),
        vec![0.0, 0.25, 0.5, 0.75, 1.0]
    );
    // Degree 2: length N_P + n + 1 = 8, t[3] = mean(u1, u2), t[4] = mean(u2, u3).
    let k = generate_knot_vector(&pts, 2, KnotMethod::ChordLength).unwrap();
    let want = [
        0.0,
        0.0,
        0.0,
        (want[1] + want[2]) / 2.0,
        (want[2] + want[3]) / 2.0,
        1.0,
        1.0,
        1.0,
    ];
    assert!(max_abs_diff(&k, &want) < 1e-15);
    // Uniformly spaced averaging is not the equally spaced clamped vector.
    let ku = knot_vector_by_averaging(&[0.0, 0.25, 0.5, 0.75, 1.0], 2).unwrap();
    assert!(max_abs_diff(&ku, &[0.0, 0.0, 0.0, 0.375, 0.625, 1.0, 1.0, 1.0]) < 1e-15);
    assert_eq!(
        clamped_uniform_knots(5, 2).unwrap(),
        vec![0.0, 0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 1.0]
    );
    // N_P = n + 1: the Bézier knot vector.
    let kb = generate_knot_vector(&pts[..3], 2, KnotMethod::ChordLength).unwrap();
    assert_eq!(kb, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
}

#[test]
fn knot_and_construction_errors() {
    let pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]];
    assert!(matches!(
        validate_knots(&[0.0, 0.0, 1.0, 0.5, 1.0, 1.0], 2, 3),
        Err(TrajectoryError::NonMonotoneKnots { index: 3 })
    ));
    assert!(matches!(
        validate_knots(&[0.0, 0.0, 1.0, 1.0], 2, 3),
        Err(TrajectoryError::KnotCount {
            expected: 6,
            got: 4
        })
    ));
    assert!(matches!(
        validate_knots(&[0.0; 6], 2, 3),
        Err(TrajectoryError::EmptyKnotDomain)
    ));
    assert!(matches!(
        validate_knots(&[0.0, 0.0, 0.0, f64::NAN, 1.0, 1.0], 2, 3),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(matches!(
        BSpline::new(3, vec![0.0; 7], &pts),
        Err(TrajectoryError::DegreeTooHigh { .. })
    ));
    assert!(matches!(
        BSpline::new(
            1,
            vec![0.0, 0.0, 0.5, 1.0, 1.0],
            &[[0.0], [1.0], [f64::NAN]]
        ),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(matches!(
        BSpline::new::<[f64; 2]>(1, vec![0.0, 1.0], &[]),
        Err(TrajectoryError::EmptyPoints)
    ));
    assert!(matches!(
        BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], &[vec![0.0, 1.0], vec![1.0]]),
        Err(TrajectoryError::LengthMismatch { .. })
    ));
    assert!(matches!(
        generate_knot_vector(&[[1.0, 1.0]; 4], 2, KnotMethod::ChordLength),
        Err(TrajectoryError::CoincidentPoints)
    ));
    assert!(matches!(
        generate_knot_vector(&pts, 0, KnotMethod::ChordLength),
        Err(TrajectoryError::DegreeTooLow { .. })
    ));
    assert!(matches!(
        BSpline::with_knot_method(3, &pts, KnotMethod::Centripetal),
        Err(TrajectoryError::DegreeTooHigh {
            degree: 3,
            needed: 4,
            points: 3
        })
    ));
    // Uniform parameters do not care about coincident points.
    assert!(generate_knot_vector(&[[1.0, 1.0]; 4], 2, KnotMethod::UniformlySpaced).is_ok());
    let mut out = [0.0; 3];
    let s = BSpline::with_knot_method(2, &pts, KnotMethod::ChordLength).unwrap();
    assert!(matches!(
        s.eval_into(0.5, &mut out),
        Err(TrajectoryError::LengthMismatch { .. })
    ));
    let mut out = [0.0; 2];
    s.eval_into(f64::NAN, &mut out).unwrap();
    assert!(out.iter().all(|x| x.is_nan()));
}

#[test]
fn interpolation_special_cases() {
    // N = p + 1: the interpolating Bézier curve.
    let pts = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]];
    let s = BSpline::interpolate(&pts, 3, KnotMethod::ChordLength).unwrap();
    assert_eq!(s.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
    let u = parameters(&pts, KnotMethod::ChordLength).unwrap();
    for (k, p) in pts.iter().enumerate() {
        assert!(max_abs_diff(&s.eval(u[k]), p) < 1e-13);
    }
    // Works in one and in seven dimensions (a joint path).
    let mut rng = Rng::new(8);
    let joints = rng.points(9, 7);
    let s = BSpline::interpolate(&joints, 3, KnotMethod::Centripetal).unwrap();
    let u = parameters(&joints, KnotMethod::Centripetal).unwrap();
    for (k, p) in joints.iter().enumerate() {
        assert!(max_abs_diff(&s.eval(u[k]), p) < 1e-12);
    }
    let line = [[0.0], [1.0], [3.0], [6.0]];
    let s = BSpline::interpolate(&line, 2, KnotMethod::UniformlySpaced).unwrap();
    assert!((s.eval(1.0 / 3.0)[0] - 1.0).abs() < 1e-13);
    // Consecutive duplicates cannot be interpolated with chord lengths.
    assert!(matches!(
        BSpline::interpolate(
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 1.0]],
            2,
            KnotMethod::ChordLength
        ),
        Err(TrajectoryError::CoincidentPoints)
    ));
    assert!(matches!(
        BSpline::interpolate(&pts, 0, KnotMethod::ChordLength),
        Err(TrajectoryError::DegreeTooLow { .. })
    ));
    assert!(matches!(
        BSpline::interpolate(&pts, 4, KnotMethod::ChordLength),
        Err(TrajectoryError::DegreeTooHigh { .. })
    ));
}

/// Least squares solved independently: Bernstein design matrix, normal
/// equations by explicit inverse (as the thesis's code does).
#[test]
fn least_squares_with_four_control_points_is_a_cubic_bezier() {
    let mut rng = Rng::new(9);
    let path = rng.points(7, 3);
    let fit = BSpline::least_squares_fit(&path, 3, 4).unwrap();
    assert_eq!(fit.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);

    let np = path.len();
    let a = DMatrix::from_fn(np, 4, |i, j| bernstein(3, j, i as f64 / (np - 1) as f64));
    let p = DMatrix::from_fn(np, 3, |i, k| path[i][k]);
    let ata_inv = (a.transpose() * &a).try_inverse().unwrap();
    let q = ata_inv * a.transpose() * p;
    // Q0 and Q3 are replaced by the data's end points; Q1, Q2 are the solve.
    assert_eq!(fit.control_point(0).unwrap(), path[0].as_slice());
    assert_eq!(fit.control_point(3).unwrap(), path[np - 1].as_slice());
    for i in 1..3 {
        let want: Vec<f64> = q.row(i).iter().copied().collect();
        assert!(max_abs_diff(fit.control_point(i).unwrap(), &want) < 1e-12);
    }
    let bez = Bezier::new(&fit.control_points().collect::<Vec<_>>()).unwrap();
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        assert!(max_abs_diff(&fit.eval(t), &bez.eval(t)) < 1e-14);
    }
    // The thesis variant with chord-length knots is the same curve for M = 4.
    let thesis = BSpline::optimize_control_points(&path, 3, 4, KnotMethod::ChordLength).unwrap();
    assert_eq!(thesis, fit);
}

#[test]
fn least_squares_recovers_a_spline_sampled_at_its_fit_parameters() {
    let mut rng = Rng::new(10);
    for (p, m) in [(2, 5), (3, 6), (3, 4), (4, 8), (1, 3)] {
        let control = rng.points(m, 2);
        let u = (0..m)
            .map(|i| i as f64 / (m - 1) as f64)
            .collect::<Vec<_>>();
        let knots = knot_vector_by_averaging(&u, p).unwrap();
        let truth = BSpline::new(p, knots, &control).unwrap();
        let data = truth.sample(3 * m).unwrap();
        let fit = BSpline::least_squares_fit(&data, p, m).unwrap();
        assert!(max_abs_diff(fit.knots(), truth.knots()) < 1e-15);
        for (i, want) in control.iter().enumerate() {
            let e = max_abs_diff(fit.control_point(i).unwrap(), want);
            assert!(e < 1e-12, "p={p} m={m} control point {i}: {e}");
        }
    }
}

#[test]
fn optimize_control_points_rebuilds_knots_with_the_method() {
    let mut rng = Rng::new(11);
    let path = rng.points(10, 3);
    let fit = BSpline::least_squares_fit(&path, 3, 6).unwrap();
    let thesis = BSpline::optimize_control_points(&path, 3, 6, KnotMethod::ChordLength).unwrap();
    assert_eq!(fit.control_points_flat(), thesis.control_points_flat());
    let q: Vec<&[f64]> = fit.control_points().collect();
    let want = generate_knot_vector(&q, 3, KnotMethod::ChordLength).unwrap();
    assert_eq!(thesis.knots(), want.as_slice());
    let uniform =
        BSpline::optimize_control_points(&path, 3, 6, KnotMethod::UniformlySpaced).unwrap();
    assert_eq!(uniform, fit);
}

#[test]
fn least_squares_conditions() {
    let path = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0], [3.0, 1.0], [4.0, 0.0]];
    for m in [0, 1, 2, 3, 5, 6] {
        assert!(
            matches!(
                BSpline::least_squares_fit(&path, 3, m),
                Err(TrajectoryError::ControlPointCountOutOfRange { .. })
            ),
            "M = {m}"
        );
    }
    assert!(BSpline::least_squares_fit(&path, 3, 4).is_ok());
    assert!(BSpline::least_squares_fit(&path, 1, 2).is_ok());
    assert!(matches!(
        BSpline::least_squares_fit(&path, 0, 2),
        Err(TrajectoryError::DegreeTooLow { .. })
    ));
}
