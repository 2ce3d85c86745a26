//! B-spline evaluation and interpolation against independent libraries
//! (SciPy and geomdl); see `tests/data/README.md`.

use armgym_trajectory::{generate_knot_vector, BSpline, KnotMethod};
use serde::Deserialize;

#[derive(Deserialize)]
struct Reference {
    evaluation: Vec<EvaluationCase>,
    interpolation: Vec<InterpolationCase>,
}

#[derive(Deserialize)]
struct EvaluationCase {
    degree: usize,
    knots: Vec<f64>,
    control_points: Vec<Vec<f64>>,
    t: Vec<f64>,
    points: Vec<Vec<f64>>,
    first_derivative: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct InterpolationCase {
    degree: usize,
    parameterisation: String,
    points: Vec<Vec<f64>>,
    knots: Vec<f64>,
    control_points: Vec<Vec<f64>>,
}

fn reference() -> Reference {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/bspline_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("reference JSON is shipped with the crate");
    serde_json::from_str(&text).expect("reference JSON parses")
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn method(name: &str) -> KnotMethod {
    match name {
        "chord_length" => KnotMethod::ChordLength,
        "centripetal" => KnotMethod::Centripetal,
        other => panic!("unknown parameterisation {other}"),
    }
}

#[test]
fn reference_has_expected_shape() {
    let r = reference();
    assert_eq!(r.evaluation.len(), 15);
    assert_eq!(r.interpolation.len(), 12);
}

#[test]
fn evaluation_matches_scipy() {
    for (c, case) in reference().evaluation.iter().enumerate() {
        let curve = BSpline::new(case.degree, case.knots.clone(), &case.control_points).unwrap();
        let mut out = [0.0; 3];
        for (k, &t) in case.t.iter().enumerate() {
            curve.eval_into(t, &mut out).unwrap();
            let e = max_abs_diff(&out, &case.points[k]);
            assert!(e <= 1e-12, "case {c} t={t}: point error {e}");
            let slow = curve.eval_cox_de_boor(t);
            let e = max_abs_diff(&slow, &case.points[k]);
            assert!(e <= 1e-12, "case {c} t={t}: Cox-de Boor point error {e}");
        }
    }
}

#[test]
fn first_derivative_matches_scipy() {
    for (c, case) in reference().evaluation.iter().enumerate() {
        let curve = BSpline::new(case.degree, case.knots.clone(), &case.control_points).unwrap();
        let hodograph = curve.derivative();
        for (k, &t) in case.t.iter().enumerate() {
            let want = &case.first_derivative[k];
            let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            let direct = curve.eval_derivative(t, 1);
            let e = max_abs_diff(&direct, want) / scale;
            assert!(e <= 1e-12, "case {c} t={t}: derivative error {e}");
            let via_curve = hodograph.eval(t);
            let e = max_abs_diff(&via_curve, want) / scale;
            assert!(e <= 1e-12, "case {c} t={t}: derivative-curve error {e}");
        }
    }
}

#[test]
fn interpolation_matches_geomdl() {
    for (c, case) in reference().interpolation.iter().enumerate() {
        let m = method(&case.parameterisation);
        let curve = BSpline::interpolate(&case.points, case.degree, m).unwrap();
        assert_eq!(curve.degree(), case.degree);
        let e = max_abs_diff(curve.knots(), &case.knots);
        assert!(e <= 1e-10, "case {c}: knot error {e}");
        assert_eq!(curve.num_control_points(), case.control_points.len());
        for (i, want) in case.control_points.iter().enumerate() {
            let e = max_abs_diff(curve.control_point(i).unwrap(), want);
            assert!(e <= 1e-10, "case {c}: control point {i} error {e}");
        }
        // The knot vector alone is the thesis's Generate_Knot_Vector.
        let knots = generate_knot_vector(&case.points, case.degree, m).unwrap();
        let e = max_abs_diff(&knots, &case.knots);
        assert!(e <= 1e-12, "case {c}: generated knot error {e}");
    }
}

#[test]
fn interpolating_curve_passes_through_points() {
    for (c, case) in reference().interpolation.iter().enumerate() {
        let m = method(&case.parameterisation);
        let curve = BSpline::interpolate(&case.points, case.degree, m).unwrap();
        let u = armgym_trajectory::parameters(&case.points, m).unwrap();
        for (k, p) in case.points.iter().enumerate() {
            let e = max_abs_diff(&curve.eval(u[k]), p);
            assert!(e <= 1e-12, "case {c}: point {k} missed by {e}");
        }
    }
}
