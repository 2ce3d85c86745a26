//! No input, however degenerate (NaN, infinities, zero durations, coincident
//! points, decreasing or repeated knots, absurd degrees), makes a public
//! function panic or hang. Results are also checked for basic sanity where
//! the input was accepted.

use armgym_trajectory::*;
use nalgebra::{Quaternion, UnitQuaternion};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A fixed seed keeps CI reproducible; set `PROPTEST_RNG_SEED` (and
/// `PROPTEST_CASES`) to explore other inputs locally.
fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(0x7A11_0FA1);
    }
    c
}

/// Any `f64`, with nice values and the special ones well represented.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -2.0..2.0f64,
        2 => prop::num::f64::ANY,
        1 => Just(0.0),
        1 => Just(1.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => Just(1e-300),
    ]
}

fn degree() -> impl Strategy<Value = usize> {
    prop_oneof![8 => 0usize..7, 1 => Just(usize::MAX), 1 => Just(usize::MAX / 2)]
}

/// Points of 1..=3 dimensions (occasionally ragged or empty), often
/// coincident.
fn points() -> impl Strategy<Value = Vec<Vec<f64>>> {
    (1usize..4, 0usize..10).prop_flat_map(|(dim, n)| {
        prop_oneof![
            4 => prop::collection::vec(prop::collection::vec(any_f64(), dim), n),
            2 => prop::collection::vec(prop::collection::vec(-1.0..1.0f64, dim), n),
            1 => prop::collection::vec(Just(vec![0.5; dim]), n),
            1 => prop::collection::vec(prop::collection::vec(-1.0..1.0f64, 0..4), n),
            1 => prop::collection::vec(prop::collection::vec(prop_oneof![Just(0.0), Just(1.0)], dim), n),
        ]
    })
}

/// Knot vectors: random, sorted, with repeats, or constant.
fn knots() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(any_f64(), 0..16),
        prop::collection::vec(0.0..1.0f64, 0..16).prop_map(|mut v| {
            v.sort_by(|a: &f64, b: &f64| a.total_cmp(b));
            v
        }),
        prop::collection::vec(prop_oneof![Just(0.0), Just(0.5), Just(1.0)], 0..16).prop_map(
            |mut v| {
                v.sort_by(|a: &f64, b: &f64| a.total_cmp(b));
                v
            }
        ),
        (0usize..16).prop_map(|n| vec![0.3; n]),
    ]
}

fn quaternion() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (any_f64(), any_f64(), any_f64(), any_f64()).prop_map(|(w, i, j, k)| {
        let q = Quaternion::new(w, i, j, k);
        let n = q.norm();
        if n.is_finite() && n > 0.0 {
            UnitQuaternion::new_unchecked(q / n)
        } else {
            UnitQuaternion::new_unchecked(q)
        }
    })
}

fn exercise_bspline(s: &BSpline, t: f64) {
    let (a, b) = s.domain();
    assert!(a < b);
    let mut out = vec![0.0; s.dim()];
    for x in [t, a, b, 0.5 * (a + b)] {
        s.eval_into(x, &mut out).unwrap();
        if x.is_finite() {
            assert!(out.iter().all(|v| !v.is_nan()), "NaN at finite t");
        }
        let _ = s.eval_cox_de_boor(x);
        for order in 0..=s.degree() + 1 {
            s.eval_derivative_into(x, order, &mut out).unwrap();
        }
    }
    let _ = s.derivative();
    let _ = s.derivative_of_order(usize::MAX);
    let _ = s.arc_length_with_tolerance(1e-6);
    assert_eq!(s.sample(7).unwrap().len(), 7);
    let _ = s.eval_vector::<3>(t);
    let _ = s.is_clamped();
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn lerp_never_panics(a in any_f64(), b in any_f64(), t in any_f64(),
                         p in prop::collection::vec(any_f64(), 0..5),
                         q in prop::collection::vec(any_f64(), 0..5)) {
        let _ = lerp(a, b, t);
        let _ = lerp_slice(&p, &q, t);
        let mut out = vec![0.0; p.len()];
        let _ = lerp_into(&p, &q, t, &mut out);
        let v = nalgebra::Vector3::new(a, b, t);
        let _ = lerp_point(&v, &v, t);
    }

    #[test]
    fn slerp_never_panics(q0 in quaternion(), q1 in quaternion(), t in any_f64()) {
        let q = slerp(&q0, &q1, t);
        let unit = |q: &UnitQuaternion<f64>| (q.quaternion().norm() - 1.0).abs() < 1e-12;
        if unit(&q0) && unit(&q1) && t.is_finite() {
            prop_assert!((q.quaternion().norm() - 1.0).abs() < 1e-12);
        }
        let _ = rotation_angle_between(&q0, &q1);
    }

    #[test]
    fn profiles_never_panic(s0 in any_f64(), sf in any_f64(), t0 in any_f64(), tf in any_f64(),
                            v in any_f64(), a0 in any_f64(), t in any_f64(), dt in any_f64()) {
        let grid_ok = t0.is_finite() && tf.is_finite() && dt.is_finite() && dt > 0.0
            && ((tf - t0) / dt).abs() < 1e4;
        if let Ok(p) = Lspb::new(s0, sf, t0, tf) {
            let st = p.state(t);
            if t.is_finite() {
                prop_assert!(st.position.is_finite() && st.velocity.is_finite());
            }
            prop_assert_eq!(p.position(tf), sf);
            if grid_ok { let _ = p.sample(dt); }
        }
        if let Ok(p) = Lspb::with_velocity(s0, sf, t0, tf, v) {
            let _ = p.state(t);
            prop_assert_eq!(p.position(t0), s0);
        }
        let _ = Lspb::admissible_velocity(s0, sf, t0, tf);
        let start = BoundaryState::new(s0, v, a0);
        if let Ok(q) = Quintic::new(t0, tf, start, BoundaryState::at_rest(sf)) {
            let _ = q.state(t);
            let _ = q.jerk(t);
            prop_assert_eq!(q.position(t0), s0);
            if grid_ok { let _ = q.sample(dt); }
        }
        let _ = Quintic::rest_to_rest(s0, sf, t0, tf);
        if grid_ok { let _ = time_grid(t0, tf, dt); }
        else if !(dt.is_finite() && dt > 0.0) { prop_assert!(time_grid(t0, tf, dt).is_err()); }
        let _ = linspace(t0, tf, 5);
    }

    #[test]
    fn integration_never_panics(a in any_f64(), b in any_f64(), tol in any_f64(), c in any_f64()) {
        let _ = integrate(|x| c / (x - 0.25), a, b, tol);
        let _ = integrate(|x| (x * c).sin().abs().sqrt(), a.clamp(-5.0, 5.0), b.clamp(-5.0, 5.0), tol);
    }

    #[test]
    fn bezier_never_panics(pts in points(), t in any_f64(), order in 0usize..12, n in 0usize..20) {
        let _ = polyline_length(&pts);
        if let Ok(c) = Bezier::new(&pts) {
            let p = c.eval(t);
            let q = c.eval_bernstein(t);
            if t.is_finite() && c.degree() < 20 && c.control_points_flat().iter().all(|x| x.abs() < 1e3) {
                let e = p.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                prop_assert!(e < 1e-9);
            }
            let _ = c.eval_derivative(t, order);
            let _ = c.arc_length_with_tolerance(1e-6);
            prop_assert_eq!(c.sample(n).unwrap().len(), n);
            let _ = c.to_bspline().eval(t);
            let _ = c.eval_vector::<2>(t);
        }
        let _ = bernstein(order, n, t);
        let _ = binomial(n * 100, order);
    }

    #[test]
    fn basis_functions_never_panic(k in knots(), p in degree(), i in 0usize..20, t in any_f64(),
                                   order in 0usize..8) {
        let b = basis_function(&k, i, p, t);
        if !t.is_nan() && k.iter().all(|x| x.is_finite()) {
            prop_assert!(!b.is_nan() || k.windows(2).any(|w| w[1] < w[0]));
        }
        let _ = find_span(&k, p, t);
        let len = p.min(30).saturating_add(1);
        let mut out = vec![0.0; len];
        if let Ok(span) = nonzero_basis_into(&k, p, t, &mut out) {
            prop_assert!(span >= p && span + p + 1 < k.len());
            prop_assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        }
        let _ = nonzero_basis_derivatives_into(&k, p, t, order, &mut out);
        let _ = validate_knots(&k, p, i);
        let _ = knot_vector_by_averaging(&k, p);
        let _ = clamped_uniform_knots(i, p);
    }
}

proptest! {
    #![proptest_config(config(192))]

    #[test]
    fn bspline_construction_never_panics(p in degree(), k in knots(), pts in points(), t in any_f64()) {
        if let Ok(s) = BSpline::new(p, k.clone(), &pts) {
            exercise_bspline(&s, t);
        }
        let flat: Vec<f64> = pts.iter().flatten().copied().collect();
        let dim = pts.first().map_or(0, |q| q.len());
        if let Ok(s) = BSpline::from_flat(p, k, dim, flat) {
            exercise_bspline(&s, t);
        }
        for method in [KnotMethod::UniformlySpaced, KnotMethod::ChordLength, KnotMethod::Centripetal] {
            let _ = parameters(&pts, method);
            if let Ok(knots) = generate_knot_vector(&pts, p, method) {
                prop_assert_eq!(knots.len(), pts.len() + p + 1);
                prop_assert!(knots.windows(2).all(|w| w[0] <= w[1]));
            }
            if let Ok(s) = BSpline::with_knot_method(p, &pts, method) {
                exercise_bspline(&s, t);
            }
        }
    }

    #[test]
    fn fitting_never_panics(p in degree(), pts in points(), m in 0usize..12, t in any_f64()) {
        for method in [KnotMethod::UniformlySpaced, KnotMethod::ChordLength, KnotMethod::Centripetal] {
            if let Ok(s) = BSpline::interpolate(&pts, p, method) {
                exercise_bspline(&s, t);
                prop_assert_eq!(s.num_control_points(), pts.len());
            }
            if let Ok(s) = BSpline::optimize_control_points(&pts, p, m, method) {
                exercise_bspline(&s, t);
            }
        }
        if let Ok(s) = BSpline::least_squares_fit(&pts, p, m) {
            prop_assert_eq!(s.num_control_points(), m);
            prop_assert!(m < pts.len() && m > p);
            exercise_bspline(&s, t);
        }
    }

    #[test]
    fn multi_segment_never_panics(pts in points(),
                                  durations in prop::collection::vec(any_f64(), 0..10),
                                  blends in prop::collection::vec(any_f64(), 0..10),
                                  t in any_f64(), dt in any_f64(), quintic in any::<bool>()) {
        let kind = if quintic { BlendKind::Quintic } else { BlendKind::Parabolic };
        // Also try inputs that fit together, so that construction succeeds.
        let n = pts.len();
        let fitted_d = vec![1.0; n.saturating_sub(1)];
        let fitted_b = vec![0.25; n];
        for (d, b) in [(&durations, &blends), (&fitted_d, &fitted_b), (&durations, &fitted_b)] {
            if let Ok(m) = MultiSegment::new(&pts, d, b, kind) {
                let s = m.state(t);
                let moderate = pts.iter().flatten().all(|x| x.abs() < 1e150)
                    && d.iter().chain(b.iter()).all(|x| x.abs() < 1e150 && x.abs() > 1e-150);
                if t.is_finite() && moderate {
                    prop_assert!(s.position.iter().all(|x| x.is_finite()));
                }
                let _ = m.arc_length();
                if dt.is_finite() && dt > 0.0 && m.duration() / dt < 1e4 {
                    let _ = m.sample(dt);
                }
                let _ = m.segment_velocity(usize::MAX);
            }
        }
    }
}

/// Found by the properties above: a knot span of subnormal width made the
/// basis recurrence divide by it and overflow to NaN.
#[test]
fn regression_subnormal_knot_span() {
    let pts = [[0.0], [0.7021899494587636], [f64::MAX]];
    let s = BSpline::with_knot_method(1, &pts, KnotMethod::ChordLength).unwrap();
    assert!(s.knots()[2] > 0.0 && s.knots()[2] < 1e-300);
    for t in [0.0, 1e-310, 0.5, 1.0] {
        assert!(s.eval(t).iter().all(|x| !x.is_nan()), "NaN at {t}");
    }
    assert_eq!(s.eval(0.0), vec![0.0]);
}

/// Found by the properties above: T_a = (s0 − sf + v·T)/v overflowed for
/// huge displacements and gave an infinite acceleration (NaN positions).
#[test]
fn regression_lspb_overflowing_blend_time() {
    let p = Lspb::with_velocity(0.0, f64::MAX, 1e-300, 1.292800952782978, f64::MAX);
    if let Ok(p) = p {
        assert!(p.blend_acceleration().is_finite());
        assert_eq!(p.position(1e-300), 0.0);
    }
    let ok = Lspb::new(0.0, 1e300, 0.0, 1.0).unwrap();
    assert!(ok.position(0.5).is_finite());
    assert_eq!(ok.position(1.0), 1e300);
}
