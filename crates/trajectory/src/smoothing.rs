//! The thesis's path smoothing: a cubic B-spline with four control points fitted by least
//! squares to an end-effector path (THESIS_CODE.md §2.4, §7.5), with fallbacks for paths too
//! short for that fit, and the samples' distance to the path.
//!
//! The fit is [`BSpline::optimize_control_points`] with degree n = [`DEGREE`], M =
//! [`CONTROL_POINTS`] control points and chord-length knots, sampled at N = [`SAMPLES`]
//! parameters over the domain; Q₀ := P₀ and Q_{M−1} := P_last. It needs M < N_P and M > n
//! (N_P: path points), so a path of 4 points is fitted with M = 3, n = 2, one of 3 points with
//! M = 2, n = 1, and a 2-point path is its own segment (degree 1, control points P₀ and P₁);
//! [`Smoothed::fallback`] says which.

use crate::{linspace, polyline::distance_to_polyline, BSpline, KnotMethod, TrajectoryError};

/// The thesis's smoothing degree.
pub const DEGREE: usize = 3;
/// Control points of the thesis's fit.
pub const CONTROL_POINTS: usize = 4;
/// Samples of the smoothed curve.
pub const SAMPLES: usize = 100;

/// A path smoothed by a B-spline.
#[derive(Clone, Debug)]
pub struct Smoothed {
    /// The curve.
    pub spline: BSpline,
    /// Its [`SAMPLES`] samples `(u, point)`, evenly spaced in u over the domain.
    pub samples: Vec<(f64, [f64; 3])>,
    /// Why the thesis's fit (n = 3, M = 4) could not be used; `None` when it was.
    pub fallback: Option<String>,
    /// Mean distance of the samples to the path polyline (m).
    pub mean_error: f64,
    /// Largest distance of a sample to the path polyline (m).
    pub max_error: f64,
}

/// Smooths a path as the thesis does (degree 3, 4 control points, chord-length knots, Q₀ := P₀,
/// Q_{M−1} := P_last, 100 samples), falling back to the most control points and the highest
/// degree that `M < N_P`, `M > n` allow for shorter paths (see the module docs). A path that
/// does not move is fitted on uniform knots (its chord lengths are all zero).
///
/// # Errors
/// Fewer than 2 points, or non-finite coordinates.
pub fn smooth_path(path: &[[f64; 3]]) -> Result<Smoothed, TrajectoryError> {
    let np = path.len();
    if np < 2 {
        return Err(TrajectoryError::TooFewPoints {
            what: "path",
            needed: 2,
            got: np,
        });
    }
    let mut fallback = None;
    let spline = if np > CONTROL_POINTS {
        fit(path, DEGREE, CONTROL_POINTS, &mut fallback)?
    } else if np >= 3 {
        let m = np - 1;
        let n = (m - 1).min(DEGREE);
        fallback = Some(format!(
            "{np}-point path: degree {n} with {m} control points (the fit needs M < N_P and \
             M > n; the thesis's is degree {DEGREE} with {CONTROL_POINTS})"
        ));
        fit(path, n, m, &mut fallback)?
    } else {
        fallback = Some(
            "2-point path: no least-squares fit (M < N_P leaves M = 1); the curve is the \
             segment P0-P1 (degree 1, 2 control points)"
                .into(),
        );
        BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], path)?
    };
    let (a, b) = spline.domain();
    let mut samples = Vec::with_capacity(SAMPLES);
    let mut buf = [0.0; 3];
    for u in linspace(a, b, SAMPLES)? {
        spline.eval_into(u, &mut buf)?;
        samples.push((u, buf));
    }
    let errors: Vec<f64> = samples
        .iter()
        .map(|(_, s)| distance_to_polyline(s, path))
        .collect();
    let mean_error = errors.iter().sum::<f64>() / errors.len() as f64;
    let max_error = errors.iter().copied().fold(0.0, f64::max);
    Ok(Smoothed {
        spline,
        samples,
        fallback,
        mean_error,
        max_error,
    })
}

/// The thesis's `Optimize_Control_Points` (chord-length knots rebuilt from the fitted points);
/// when those coincide (a path that did not move), the fit on its own uniform knots, which is
/// the same curve for M = n + 1.
fn fit(
    path: &[[f64; 3]],
    degree: usize,
    m: usize,
    fallback: &mut Option<String>,
) -> Result<BSpline, TrajectoryError> {
    match BSpline::optimize_control_points(path, degree, m, KnotMethod::ChordLength) {
        Ok(s) => Ok(s),
        Err(TrajectoryError::CoincidentPoints) => {
            let note = "control points coincide (the path did not move): uniform knots";
            *fallback = Some(match fallback.take() {
                Some(f) => format!("{f}; {note}"),
                None => note.into(),
            });
            BSpline::least_squares_fit(path, degree, m)
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<[f64; 3]> {
        // Unevenly spaced points on one line.
        (0..n)
            .map(|i| {
                let t = (i as f64 / (n - 1) as f64).powf(1.7);
                [0.3 + 0.05 * t, -0.1 + 0.02 * t, 0.1 - 0.03 * t]
            })
            .collect()
    }

    #[test]
    fn straight_paths_give_straight_curves_at_every_length() {
        for n in 2..=8 {
            let path = line(n);
            let s = smooth_path(&path).unwrap();
            assert_eq!(s.samples.len(), SAMPLES);
            assert_eq!(s.fallback.is_none(), n > CONTROL_POINTS, "{n} points");
            let expect = if n == 2 {
                2
            } else {
                (n - 1).min(CONTROL_POINTS)
            };
            assert_eq!(s.spline.num_control_points(), expect);
            assert_eq!(s.spline.degree(), (expect - 1).min(DEGREE));
            assert!(s.max_error < 1e-9, "{n} points: {}", s.max_error);
            assert_eq!(s.samples[0].1, path[0]);
            assert_eq!(s.samples[SAMPLES - 1].1, path[n - 1]);
        }
    }

    #[test]
    fn a_path_that_does_not_move_still_smooths() {
        let p = [0.3, -0.1, 0.1];
        for n in 2..=6 {
            let s = smooth_path(&vec![p; n]).unwrap();
            assert!(s.max_error < 1e-12, "{n} points: {}", s.max_error);
            assert!(s
                .samples
                .iter()
                .all(|(_, p)| p.iter().all(|x| x.is_finite())));
        }
        assert!(smooth_path(&[p]).is_err());
        assert!(smooth_path(&[p, [f64::NAN, 0.0, 0.0]]).is_err());
    }

    /// Analytic: a 2-point path is the segment itself, sampled evenly.
    #[test]
    fn a_two_point_path_is_its_segment_sampled_evenly() {
        let (a, b) = ([0.0, 1.0, 2.0], [0.99, 0.01, 2.99]);
        let s = smooth_path(&[a, b]).unwrap();
        for (i, (u, p)) in s.samples.iter().enumerate() {
            let t = i as f64 / (SAMPLES - 1) as f64;
            assert!((u - t).abs() < 1e-15);
            for k in 0..3 {
                assert!((p[k] - (a[k] + t * (b[k] - a[k]))).abs() < 1e-15);
            }
        }
        assert!(s.mean_error < 1e-15 && s.max_error < 1e-15);
    }

    /// Property: the chord-length fit does not depend on the path's direction, so the reversed
    /// path gives the same curve traversed backwards.
    #[test]
    fn reversing_the_path_reverses_the_curve() {
        let path: Vec<[f64; 3]> = (0..9)
            .map(|i| {
                let t = f64::from(i) / 8.0;
                [0.3 + 0.1 * t, 0.05 * (3.0 * t).sin(), 0.2 - 0.1 * t * t]
            })
            .collect();
        let reversed: Vec<[f64; 3]> = path.iter().rev().copied().collect();
        let (f, r) = (smooth_path(&path).unwrap(), smooth_path(&reversed).unwrap());
        for (i, (_, p)) in f.samples.iter().enumerate() {
            let q = r.samples[SAMPLES - 1 - i].1;
            for k in 0..3 {
                assert!((p[k] - q[k]).abs() < 1e-12, "sample {i}: {p:?} vs {q:?}");
            }
        }
        assert!((f.mean_error - r.mean_error).abs() < 1e-12);
        assert!(f.max_error >= f.mean_error && f.mean_error > 0.0);
    }

    /// Pinned: the committed UR3 TD3 E1 run's static-target path (results/ur3-td3-e1,
    /// `armgym predict` of main 65da24e) and the fit that command reported.
    #[test]
    fn the_committed_runs_path_smooths_as_before() {
        let path = [
            [
                0.3500000280639802,
                -0.000000023338490188768834,
                0.2800000171903874,
            ],
            [0.3471315584084665, -0.03999992081850122, 0.2400000171903875],
            [
                0.34768638306620403,
                -0.06111587712495853,
                0.2000000171903871,
            ],
            [
                0.352038156924274,
                -0.060255159977369604,
                0.16000001719038687,
            ],
            [0.3533825221038121, -0.06128787735431681, 0.1200000171903867],
            [
                0.35471399003031423,
                -0.06262290025084497,
                0.0972982411627072,
            ],
        ];
        let control = [
            [
                0.3500000280639802,
                -2.3338490188768834e-08,
                0.2800000171903874,
            ],
            [
                0.34065334965648586,
                -0.09379313296207106,
                0.2223180541566105,
            ],
            [
                0.3566836280906357,
                -0.050168166772896816,
                0.12800321204917467,
            ],
            [
                0.35471399003031423,
                -0.06262290025084497,
                0.0972982411627072,
            ],
        ];
        let s = smooth_path(&path).unwrap();
        assert_eq!(s.fallback, None);
        assert_eq!(s.spline.degree(), 3);
        assert_eq!(s.spline.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
        for (got, want) in s.spline.control_points().zip(control) {
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
            }
        }
        assert!((s.mean_error - 0.0017296635170525592).abs() < 1e-12);
        assert!((s.max_error - 0.004274158913417438).abs() < 1e-12);
    }
}
