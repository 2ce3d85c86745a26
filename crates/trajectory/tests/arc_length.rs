//! Arc length (Eq. 4.6) of lines, circles and known integrals.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use armgym_trajectory::{
    integrate, polyline_length, BSpline, Bezier, BlendKind, KnotMethod, MultiSegment,
};
use common::Rng;

#[test]
fn integrator_on_known_integrals() {
    assert!((integrate(f64::sin, 0.0, PI, 1e-12) - 2.0).abs() < 1e-12);
    assert!((integrate(f64::exp, 0.0, 1.0, 1e-12) - (1f64.exp() - 1.0)).abs() < 1e-12);
    // A kink and a singular derivative need refinement.
    assert!((integrate(f64::abs, -1.0, 2.0, 1e-10) - 2.5).abs() < 1e-9);
    assert!((integrate(f64::sqrt, 0.0, 1.0, 1e-10) - 2.0 / 3.0).abs() < 1e-8);
    // Reversed and empty intervals.
    assert!((integrate(|x| x * x, 1.0, 0.0, 1e-12) + 1.0 / 3.0).abs() < 1e-14);
    assert_eq!(integrate(|x| x, 2.0, 2.0, 1e-12), 0.0);
    // NaN cases terminate and say NaN.
    assert!(integrate(|x| x, 0.0, f64::NAN, 1e-9).is_nan());
    assert!(integrate(|x| x, 0.0, 1.0, f64::NAN).is_nan());
    assert!(integrate(|x| if x > 0.5 { f64::NAN } else { x }, 0.0, 1.0, 1e-9).is_nan());
    // Zero tolerance still terminates (at rounding level).
    assert!((integrate(f64::cos, 0.0, 1.0, 0.0) - 1f64.sin()).abs() < 1e-15);
}

#[test]
fn straight_lines_have_their_chord_length() {
    let mut rng = Rng::new(31);
    for _ in 0..20 {
        let a = rng.point(3);
        let b = rng.point(3);
        let len = common::norm(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
        // Collinear, ordered, unevenly spaced control points: the parameter
        // speed varies but the length is the chord.
        let mut fr: Vec<f64> = (0..6).map(|_| rng.unit()).collect();
        fr.push(0.0);
        fr.push(1.0);
        fr.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let pts: Vec<Vec<f64>> = fr
            .iter()
            .map(|&s| (0..3).map(|k| a[k] + s * (b[k] - a[k])).collect())
            .collect();
        let bez = Bezier::new(&pts).unwrap();
        assert!((bez.arc_length() - len).abs() < 1e-9 * len.max(1.0));
        let spline = BSpline::with_knot_method(3, &pts, KnotMethod::Centripetal).unwrap();
        assert!((spline.arc_length() - len).abs() < 1e-9 * len.max(1.0));
        assert!((polyline_length(&pts) - len).abs() < 1e-12);
    }
}

#[test]
fn quadratic_bezier_matches_closed_form() {
    let p0 = [0.0, 0.0];
    let p1 = [1.0, 2.0];
    let p2 = [3.0, 0.5];
    let c = Bezier::new(&[p0, p1, p2]).unwrap();
    // |B'(t)| = 2·sqrt(A t² + B t + C) with a = P1 − P0, b = P2 − 2P1 + P0.
    let a = [p1[0] - p0[0], p1[1] - p0[1]];
    let b = [p2[0] - 2.0 * p1[0] + p0[0], p2[1] - 2.0 * p1[1] + p0[1]];
    let qa = b[0] * b[0] + b[1] * b[1];
    let qb = 2.0 * (a[0] * b[0] + a[1] * b[1]);
    let qc = a[0] * a[0] + a[1] * a[1];
    let antiderivative = |t: f64| {
        let q = qa * t * t + qb * t + qc;
        let s = q.sqrt();
        (2.0 * qa * t + qb) * s / (4.0 * qa)
            + (4.0 * qa * qc - qb * qb) / (8.0 * qa.powf(1.5))
                * (2.0 * qa * t + qb + 2.0 * (qa * q).sqrt()).ln()
    };
    let exact = 2.0 * (antiderivative(1.0) - antiderivative(0.0));
    assert!(
        (c.arc_length() - exact).abs() < 1e-10,
        "{} vs {exact}",
        c.arc_length()
    );
}

#[test]
fn quarter_circle_lengths() {
    // Interpolating B-spline through 40 points of the unit quarter circle.
    let pts: Vec<[f64; 2]> = (0..40)
        .map(|k| {
            let a = FRAC_PI_2 * k as f64 / 39.0;
            [a.cos(), a.sin()]
        })
        .collect();
    let s = BSpline::interpolate(&pts, 3, KnotMethod::ChordLength).unwrap();
    assert!((s.arc_length() - FRAC_PI_2).abs() < 1e-6);

    // The classic cubic Bézier approximation (k = 4(√2 − 1)/3): within its
    // radial error of the circle, and equal to a fine polyline's length.
    let k = 4.0 * (2f64.sqrt() - 1.0) / 3.0;
    let c = Bezier::new(&[[1.0, 0.0], [1.0, k], [k, 1.0], [0.0, 1.0]]).unwrap();
    let len = c.arc_length();
    assert!((len - FRAC_PI_2).abs() < 3e-4 * FRAC_PI_2);
    let fine = c.sample(20_001).unwrap();
    assert!((polyline_length(&fine) - len).abs() < 1e-8);
}

#[test]
fn multi_segment_straight_line_length() {
    let pts = [[0.0, 0.0], [1.0, 1.0], [3.0, 3.0], [4.0, 4.0]];
    for kind in [BlendKind::Parabolic, BlendKind::Quintic] {
        let m = MultiSegment::new(&pts, &[1.0, 2.0, 1.0], &[0.2, 0.3, 0.3, 0.2], kind).unwrap();
        let exact = 4.0 * 2f64.sqrt();
        assert!((m.arc_length() - exact).abs() < 1e-9);
        let samples = m.sample(1e-3).unwrap();
        assert!((samples.arc_length - exact).abs() < 1e-2);
    }
}

#[test]
fn polyline_length_edge_cases() {
    assert_eq!(polyline_length::<[f64; 2]>(&[]), 0.0);
    assert_eq!(polyline_length(&[[1.0, 2.0]]), 0.0);
    assert_eq!(polyline_length(&[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0]]), 5.0);
    assert!(polyline_length(&[[0.0], [f64::NAN]]).is_nan());
}
