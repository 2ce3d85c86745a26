//! Motion through via points with parabolic and quintic blends.

mod common;

use armgym_trajectory::{BlendKind, MultiSegment, TrajectoryError};
use common::{max_abs_diff, norm, Rng};

const KINDS: [BlendKind; 2] = [BlendKind::Parabolic, BlendKind::Quintic];

fn example(kind: BlendKind) -> (Vec<[f64; 3]>, MultiSegment) {
    let pts = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.5, 0.2],
        [1.5, 2.0, 0.1],
        [3.0, 2.0, -0.5],
        [3.5, 1.0, 0.0],
    ];
    let m = MultiSegment::new(
        &pts,
        &[1.0, 1.5, 1.0, 2.0],
        &[0.3, 0.2, 0.4, 0.25, 0.5],
        kind,
    )
    .unwrap();
    (pts, m)
}

#[test]
fn starts_and_ends_at_rest_on_the_end_points() {
    for kind in KINDS {
        let (pts, m) = example(kind);
        assert!((m.duration() - (0.3 + 5.5 + 0.5)).abs() < 1e-15);
        let s0 = m.state(0.0);
        let s1 = m.state(m.duration());
        assert_eq!(s0.position, pts[0].to_vec());
        assert_eq!(s1.position, pts[4].to_vec());
        assert!(s0.velocity.iter().all(|&v| v == 0.0));
        assert!(s1.velocity.iter().all(|&v| v == 0.0));
        // The polynomial pieces themselves tend to the rest states.
        let e = 1e-9;
        assert!(max_abs_diff(&m.state(e).position, &pts[0]) < 1e-8);
        assert!(norm(&m.state(m.duration() - e).velocity) < 1e-7);
        assert!(max_abs_diff(&m.state(m.duration() - e).position, &pts[4]) < 1e-8);
        // Clamped outside.
        assert_eq!(m.state(-1.0).position, pts[0].to_vec());
        assert_eq!(m.state(100.0).position, pts[4].to_vec());
    }
}

#[test]
fn passes_near_via_points_by_the_blend_offset() {
    for kind in KINDS {
        let (pts, m) = example(kind);
        let factor = match kind {
            BlendKind::Parabolic => 0.25,
            BlendKind::Quintic => 3.0 / 16.0,
        };
        for (i, via) in pts.iter().enumerate().take(pts.len() - 1).skip(1) {
            let vin = m.segment_velocity(i - 1).unwrap();
            let vout = m.segment_velocity(i).unwrap();
            let dv: Vec<f64> = vout.iter().zip(vin).map(|(a, b)| a - b).collect();
            let tb = m.blend_times()[i];
            let at = m.state(m.via_times()[i]).position;
            let miss = max_abs_diff(&at, via);
            let want = dv
                .iter()
                .map(|x| (x * tb * factor).abs())
                .fold(0.0, f64::max);
            assert!((miss - want).abs() < 1e-12, "via {i}: {miss} vs {want}");
            // The deviation is along the velocity change.
            for k in 0..3 {
                assert!((at[k] - via[k] - dv[k] * tb * factor).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn linear_sections_move_at_segment_velocity_through_the_via_lines() {
    for kind in KINDS {
        let (pts, m) = example(kind);
        for i in 0..pts.len() - 1 {
            let v = m.segment_velocity(i).unwrap();
            let dt = [1.0, 1.5, 1.0, 2.0][i];
            for k in 0..3 {
                assert!((v[k] - (pts[i + 1][k] - pts[i][k]) / dt).abs() < 1e-15);
            }
            // Middle of the linear section: on the line through P_i at T_i.
            let (ti, tj) = (m.via_times()[i], m.via_times()[i + 1]);
            let t = 0.5 * (ti + m.blend_times()[i] + tj - m.blend_times()[i + 1]);
            let s = m.state(t);
            assert!(max_abs_diff(&s.velocity, v) < 1e-15);
            assert!(s.acceleration.iter().all(|&a| a == 0.0));
            for k in 0..3 {
                assert!((s.position[k] - (pts[i][k] + v[k] * (t - ti))).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn continuity_at_blend_boundaries() {
    for kind in KINDS {
        let (_, m) = example(kind);
        let eps = 1e-9;
        for (t, b) in m.via_times().iter().zip(m.blend_times()) {
            for edge in [t - b, t + b] {
                if edge <= 0.0 || edge >= m.duration() {
                    continue;
                }
                let (l, r) = (m.state(edge - eps), m.state(edge + eps));
                assert!(max_abs_diff(&l.position, &r.position) < 1e-8);
                assert!(max_abs_diff(&l.velocity, &r.velocity) < 1e-7);
                if kind == BlendKind::Quintic {
                    assert!(max_abs_diff(&l.acceleration, &r.acceleration) < 1e-6);
                }
            }
        }
    }
}

#[test]
fn derivatives_are_consistent() {
    let mut rng = Rng::new(41);
    for kind in KINDS {
        let (_, m) = example(kind);
        let h = 1e-6;
        let mut checked = 0;
        for _ in 0..200 {
            let t = rng.range(h, m.duration() - h);
            let near_edge = m
                .via_times()
                .iter()
                .zip(m.blend_times())
                .any(|(v, b)| (t - (v - b)).abs() < 2.0 * h || (t - (v + b)).abs() < 2.0 * h);
            if near_edge {
                continue;
            }
            let s = m.state(t);
            let (u, l) = (m.state(t + h), m.state(t - h));
            for k in 0..3 {
                let fd_v = (u.position[k] - l.position[k]) / (2.0 * h);
                let fd_a = (u.velocity[k] - l.velocity[k]) / (2.0 * h);
                assert!((s.velocity[k] - fd_v).abs() < 1e-6);
                assert!((s.acceleration[k] - fd_a).abs() < 1e-5);
            }
            checked += 1;
        }
        assert!(checked > 150);
    }
}

#[test]
fn parabolic_blend_acceleration_is_constant() {
    let (_, m) = example(BlendKind::Parabolic);
    let i = 2;
    let v_in = m.segment_velocity(i - 1).unwrap().to_vec();
    let v_out = m.segment_velocity(i).unwrap().to_vec();
    let tb = m.blend_times()[i];
    let want: Vec<f64> = (0..3).map(|k| (v_out[k] - v_in[k]) / (2.0 * tb)).collect();
    let t = m.via_times()[i];
    for dt in [-0.9 * tb, 0.0, 0.5 * tb] {
        assert!(max_abs_diff(&m.state(t + dt).acceleration, &want) < 1e-14);
    }
}

#[test]
fn works_in_one_and_six_dimensions() {
    let m = MultiSegment::new(
        &[[0.0], [1.0], [0.5]],
        &[1.0, 1.0],
        &[0.2, 0.2, 0.2],
        BlendKind::Parabolic,
    )
    .unwrap();
    assert_eq!(m.dim(), 1);
    assert_eq!(m.state(m.duration()).position, vec![0.5]);
    let mut rng = Rng::new(42);
    let joints = rng.points(6, 6);
    let m = MultiSegment::new(&joints, &[0.5; 5], &[0.1; 6], BlendKind::Quintic).unwrap();
    assert_eq!(m.dim(), 6);
    assert_eq!(m.state(m.duration()).position, joints[5]);
    let mut p = [0.0; 6];
    let mut v = [0.0; 6];
    let mut a = [0.0; 6];
    m.eval_into(0.3, &mut p, &mut v, &mut a).unwrap();
    assert_eq!(p.to_vec(), m.state(0.3).position);
    let mut short = [0.0; 5];
    assert!(m.eval_into(0.3, &mut short, &mut v, &mut a).is_err());
    m.eval_into(f64::NAN, &mut p, &mut v, &mut a).unwrap();
    assert!(p.iter().chain(&v).chain(&a).all(|x| x.is_nan()));
}

#[test]
fn samples_cover_the_motion() {
    let (pts, m) = example(BlendKind::Parabolic);
    let s = m.sample(0.01).unwrap();
    assert_eq!(s.time.len(), s.position.len());
    assert_eq!(s.time[0], 0.0);
    assert!(*s.time.last().unwrap() >= m.duration() - 1e-12);
    assert_eq!(s.position[0], pts[0].to_vec());
    assert_eq!(s.position.last().unwrap(), &pts[4].to_vec());
    assert!((s.arc_length - m.arc_length()).abs() < 0.02 * m.arc_length());
    assert!(m.sample(0.0).is_err());
}

#[test]
fn input_errors() {
    let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
    let k = BlendKind::Parabolic;
    assert!(matches!(
        MultiSegment::new(&pts[..1], &[], &[0.1], k),
        Err(TrajectoryError::TooFewPoints { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0], &[0.1, 0.1, 0.1], k),
        Err(TrajectoryError::CountMismatch { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0, 1.0], &[0.1, 0.1], k),
        Err(TrajectoryError::CountMismatch { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0, 0.0], &[0.1, 0.1, 0.1], k),
        Err(TrajectoryError::NonPositiveDuration { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0, 1.0], &[0.1, 0.0, 0.1], k),
        Err(TrajectoryError::NonPositiveDuration { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0, 1.0], &[0.1, f64::NAN, 0.1], k),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(matches!(
        MultiSegment::new(&pts, &[1.0, 0.5], &[0.1, 0.3, 0.3], k),
        Err(TrajectoryError::OverlappingBlends { segment: 1, .. })
    ));
    // Blends that exactly fill a segment are allowed (no linear section).
    assert!(MultiSegment::new(&pts, &[1.0, 0.6], &[0.1, 0.3, 0.3], k).is_ok());
    // Coincident via points are fine (zero velocity segment).
    assert!(MultiSegment::new(&[[0.0], [0.0], [1.0]], &[1.0, 1.0], &[0.1; 3], k).is_ok());
}
