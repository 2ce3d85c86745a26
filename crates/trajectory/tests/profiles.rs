//! LSPB (trapezoidal) and quintic profiles.

use armgym_trajectory::{
    linspace, time_grid, BoundaryState, Lspb, Profile, Quintic, TrajectoryError,
};
use nalgebra::{DMatrix, DVector};

fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn lspb_default_cruise_velocity_and_blend_time() {
    let p = Lspb::new(0.5, 2.0, 0.0, 3.0).unwrap();
    assert_close(p.cruise_velocity(), 1.5 * 1.5 / 3.0, 1e-15, "v");
    assert_close(p.blend_time(), 1.0, 1e-15, "T_a = T/3");
    assert_close(p.blend_acceleration(), 0.75, 1e-15, "a = v/T_a");
}

#[test]
fn lspb_boundary_conditions_and_continuity() {
    for (s0, sf, t0, tf) in [
        (0.0, 1.0, 0.0, 1.0),
        (0.3, -1.2, 0.5, 2.5),
        (-2.0, 5.0, 10.0, 10.1),
    ] {
        let p = Lspb::new(s0, sf, t0, tf).unwrap();
        let start = p.state(t0);
        let end = p.state(tf);
        assert_eq!(start.position, s0);
        assert_eq!(end.position, sf);
        assert_eq!(start.velocity, 0.0);
        assert_eq!(end.velocity, 0.0);
        let ta = p.blend_time();
        let scale = (sf - s0).abs() / (tf - t0);
        // Position and velocity are continuous across both phase changes.
        for tb in [t0 + ta, tf - ta] {
            let eps = 1e-9 * (tf - t0);
            let (l, r) = (p.state(tb - eps), p.state(tb + eps));
            assert_close(l.position, r.position, 1e-7 * (sf - s0).abs(), "position");
            assert_close(l.velocity, r.velocity, 1e-6 * scale, "velocity");
        }
        // The velocity peaks at the cruise speed and never exceeds it.
        let samples = p.sample((tf - t0) / 1000.0).unwrap();
        let vmax = samples.iter().map(|s| s.velocity.abs()).fold(0.0, f64::max);
        assert_close(
            vmax,
            p.cruise_velocity().abs(),
            1e-12 * scale,
            "peak velocity",
        );
        assert_close(
            p.velocity(0.5 * (t0 + tf)),
            p.cruise_velocity(),
            1e-15,
            "mid velocity",
        );
        // Monotone position.
        assert!(samples
            .windows(2)
            .all(|w| (w[1].position - w[0].position) * (sf - s0) >= 0.0));
    }
}

#[test]
fn lspb_follows_equation_4_12() {
    let (ts, tf, th_s, th_f) = (1.0, 4.0, 0.2, 1.7);
    let p = Lspb::new(th_s, th_f, ts, tf).unwrap();
    let (v, tb) = (p.cruise_velocity(), p.blend_time());
    for t in linspace(ts, tf, 301).unwrap() {
        let want = if t < ts + tb {
            th_s + v / (2.0 * tb) * (t - ts).powi(2)
        } else if t < tf - tb {
            th_s + v * (t - ts - tb / 2.0)
        } else {
            th_f - v / (2.0 * tb) * (tf - t).powi(2)
        };
        assert_close(p.position(t), want, 1e-14, "Eq. 4.12");
    }
}

#[test]
fn lspb_derivatives_are_consistent() {
    let p = Lspb::new(-1.0, 2.0, 0.0, 2.0).unwrap();
    let h = 1e-6;
    for t in [0.2, 0.5, 1.0, 1.3, 1.8] {
        let fd_v = (p.position(t + h) - p.position(t - h)) / (2.0 * h);
        let fd_a = (p.velocity(t + h) - p.velocity(t - h)) / (2.0 * h);
        assert_close(p.velocity(t), fd_v, 1e-7, "velocity");
        assert_close(p.acceleration(t), fd_a, 1e-6, "acceleration");
    }
}

#[test]
fn lspb_admissible_velocities() {
    let (min, max) = Lspb::admissible_velocity(0.0, 3.0, 0.0, 2.0).unwrap();
    assert_eq!((min, max), (1.5, 3.0));
    // The upper end is the triangular profile.
    let tri = Lspb::with_velocity(0.0, 3.0, 0.0, 2.0, 3.0).unwrap();
    assert_close(tri.blend_time(), 1.0, 1e-15, "T_a = T/2");
    assert_close(tri.position(2.0), 3.0, 0.0, "end");
    assert_close(tri.position(1.0), 1.5, 1e-15, "middle");
    let mid = Lspb::with_velocity(0.0, 3.0, 0.0, 2.0, 2.0).unwrap();
    assert_close(mid.blend_time(), 0.5, 1e-15, "T_a");
    for v in [1.5, 1.0, 3.0001, -2.0, 0.0] {
        assert!(
            matches!(
                Lspb::with_velocity(0.0, 3.0, 0.0, 2.0, v),
                Err(TrajectoryError::CruiseVelocityOutOfRange { .. })
            ),
            "v = {v}"
        );
    }
    // Negative displacements need negative velocities.
    let down = Lspb::with_velocity(3.0, 0.0, 0.0, 2.0, -2.0).unwrap();
    assert_close(down.position(2.0), 0.0, 0.0, "end");
    assert!(Lspb::with_velocity(3.0, 0.0, 0.0, 2.0, 2.0).is_err());
    // No displacement: only v = 0.
    let still = Lspb::new(1.0, 1.0, 0.0, 1.0).unwrap();
    assert_eq!(still.cruise_velocity(), 0.0);
    assert_eq!(still.blend_time(), 0.0);
    assert_eq!(still.position(0.4), 1.0);
    assert!(Lspb::with_velocity(1.0, 1.0, 0.0, 1.0, 0.5).is_err());
}

#[test]
fn lspb_input_errors_and_clamping() {
    assert!(matches!(
        Lspb::new(0.0, 1.0, 1.0, 1.0),
        Err(TrajectoryError::NonPositiveDuration { .. })
    ));
    assert!(matches!(
        Lspb::new(0.0, 1.0, 2.0, 1.0),
        Err(TrajectoryError::NonPositiveDuration { .. })
    ));
    assert!(matches!(
        Lspb::new(f64::NAN, 1.0, 0.0, 1.0),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(Lspb::new(0.0, 1.0, 0.0, f64::INFINITY).is_err());
    assert!(Lspb::with_velocity(0.0, 1.0, 0.0, 1.0, f64::NAN).is_err());
    let p = Lspb::new(0.0, 1.0, 0.0, 1.0).unwrap();
    assert_eq!(p.state(-1.0).position, 0.0);
    assert_eq!(p.state(2.0).position, 1.0);
    assert_eq!(p.state(2.0).velocity, 0.0);
    let s = p.state(f64::NAN);
    assert!(s.position.is_nan() && s.velocity.is_nan() && s.acceleration.is_nan());
}

#[test]
fn thesis_time_grid() {
    // The gym's per-step motion: arange(0, 0.1 + 0.001, 0.001) has 101 samples.
    let g = time_grid(0.0, 0.1, 0.001).unwrap();
    assert_eq!(g.len(), 101);
    assert_eq!(g[0], 0.0);
    assert!((g[100] - 0.1).abs() < 1e-15);
    assert_eq!(time_grid(0.0, 1.0, 0.01).unwrap().len(), 101);
    assert_eq!(time_grid(0.0, 0.0, 0.1).unwrap(), vec![0.0]);
    // Faithful to NumPy's rounding too: arange(2, 2.1, 0.1) = [2.0, 2.1].
    assert_eq!(time_grid(2.0, 2.0, 0.1).unwrap().len(), 2);
    // arange(0, 1 + 0.3, 0.3) = [0, 0.3, 0.6, 0.9, 1.2]: one past the end.
    assert_eq!(time_grid(0.0, 1.0, 0.3).unwrap().len(), 5);
    assert!(time_grid(0.0, 1.0, 0.0).is_err());
    assert!(time_grid(0.0, 1.0, -0.1).is_err());
    assert!(time_grid(1.0, 0.0, 0.1).is_err());
    assert!(matches!(
        time_grid(0.0, 1.0, 1e-12),
        Err(TrajectoryError::TooManySamples { .. })
    ));
    let p = Lspb::new(0.0, 1.0, 0.0, 0.1).unwrap();
    let s = p.sample(0.001).unwrap();
    assert_eq!(s.len(), 101);
    assert_eq!(s[100].position, 1.0);
    // Samples past the end hold the final state.
    let s = p.sample(0.03).unwrap();
    assert_eq!(s.last().unwrap().position, 1.0);
    assert_eq!(
        linspace(0.0, 1.0, 5).unwrap(),
        vec![0.0, 0.25, 0.5, 0.75, 1.0]
    );
    assert_eq!(linspace(3.0, 4.0, 1).unwrap(), vec![3.0]);
    assert!(linspace(0.0, 1.0, 0).unwrap().is_empty());
}

/// The thesis's 6×6 boundary matrix in powers of `t`, solved by LU.
fn six_by_six(t0: f64, tf: f64, a: BoundaryState, b: BoundaryState) -> Vec<f64> {
    let row = |t: f64| {
        [
            [1.0, t, t * t, t.powi(3), t.powi(4), t.powi(5)],
            [
                0.0,
                1.0,
                2.0 * t,
                3.0 * t * t,
                4.0 * t.powi(3),
                5.0 * t.powi(4),
            ],
            [0.0, 0.0, 2.0, 6.0 * t, 12.0 * t * t, 20.0 * t.powi(3)],
        ]
    };
    let (r0, r1) = (row(t0), row(tf));
    let x = DMatrix::from_fn(6, 6, |i, j| if i < 3 { r0[i][j] } else { r1[i - 3][j] });
    let rhs = DVector::from_vec(vec![
        a.position,
        a.velocity,
        a.acceleration,
        b.position,
        b.velocity,
        b.acceleration,
    ]);
    x.lu().solve(&rhs).unwrap().iter().copied().collect()
}

fn poly(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * t + k)
}

#[test]
fn quintic_equals_six_by_six_solve() {
    let cases = [
        (
            0.0,
            1.0,
            BoundaryState::new(0.0, 0.0, 0.0),
            BoundaryState::new(1.0, 0.0, 0.0),
        ),
        (
            0.0,
            2.5,
            BoundaryState::new(0.3, -0.2, 1.1),
            BoundaryState::new(2.5, 0.4, -0.7),
        ),
        (
            0.0,
            0.1,
            BoundaryState::new(-1.0, 2.0, 0.0),
            BoundaryState::new(0.5, 0.0, 3.0),
        ),
    ];
    for (t0, tf, a, b) in cases {
        let q = Quintic::new(t0, tf, a, b).unwrap();
        let want = six_by_six(t0, tf, a, b);
        for (k, (got, w)) in q.coefficients().iter().zip(&want).enumerate() {
            let tol = 1e-9 * w.abs().max(1.0);
            assert!((got - w).abs() <= tol, "c{k}: {got} vs {w}");
        }
    }
    // With t0 ≠ 0 the thesis's matrix is in absolute time; compare values.
    let (t0, tf) = (1.0, 3.0);
    let (a, b) = (
        BoundaryState::new(0.5, 0.1, 0.0),
        BoundaryState::new(-0.5, 0.3, 0.2),
    );
    let q = Quintic::new(t0, tf, a, b).unwrap();
    let c = six_by_six(t0, tf, a, b);
    for t in linspace(t0, tf, 41).unwrap() {
        assert_close(q.position(t), poly(&c, t), 1e-9, "absolute-time solve");
    }
}

#[test]
fn quintic_boundary_conditions() {
    let (a, b) = (
        BoundaryState::new(0.3, -0.2, 1.1),
        BoundaryState::new(2.5, 0.4, -0.7),
    );
    let (t0, tf) = (0.5, 2.0);
    let q = Quintic::new(t0, tf, a, b).unwrap();
    assert_eq!(q.start_state(), a);
    assert_eq!(q.end_state(), b);
    let s0 = q.state(t0);
    let s1 = q.state(tf);
    assert_eq!(
        (s0.position, s0.velocity, s0.acceleration),
        (0.3, -0.2, 1.1)
    );
    assert_eq!(
        (s1.position, s1.velocity, s1.acceleration),
        (2.5, 0.4, -0.7)
    );
    // The polynomial itself meets them (just inside the ends).
    let e = 1e-9;
    assert_close(q.position(tf - e), 2.5, 1e-8, "s(tf)");
    assert_close(q.velocity(tf - e), 0.4, 1e-7, "v(tf)");
    assert_close(q.acceleration(tf - e), -0.7, 1e-6, "a(tf)");
    assert_close(q.position(t0 + e), 0.3, 1e-8, "s(t0)");
    assert_close(q.acceleration(t0 + e), 1.1, 1e-6, "a(t0)");
    // Derivatives are consistent.
    let h = 1e-6;
    for t in [0.7, 1.0, 1.6] {
        assert_close(
            q.velocity(t),
            (q.position(t + h) - q.position(t - h)) / (2.0 * h),
            1e-7,
            "v",
        );
        assert_close(
            q.acceleration(t),
            (q.velocity(t + h) - q.velocity(t - h)) / (2.0 * h),
            1e-6,
            "a",
        );
        assert_close(
            q.jerk(t),
            (q.acceleration(t + h) - q.acceleration(t - h)) / (2.0 * h),
            1e-5,
            "j",
        );
    }
}

#[test]
fn rest_to_rest_quintic() {
    // The gym's training profile: θ0 → θ1 over [0, 0.1] s, 101 samples.
    let q = Quintic::rest_to_rest(0.2, 1.0, 0.0, 0.1).unwrap();
    let s = q.sample(0.001).unwrap();
    assert_eq!(s.len(), 101);
    assert_eq!(s[0].position, 0.2);
    assert_eq!(s[100].position, 1.0);
    assert_eq!(s[100].velocity, 0.0);
    // Peak velocity 15/8 Δs/T at the middle, where the acceleration is 0.
    assert_close(q.velocity(0.05), 15.0 / 8.0 * 0.8 / 0.1, 1e-12, "peak");
    assert_close(q.acceleration(0.05), 0.0, 1e-10, "a(mid)");
    assert_close(q.position(0.05), 0.6, 1e-15, "symmetry");
    assert!(matches!(
        Quintic::rest_to_rest(0.0, 1.0, 0.0, 0.0),
        Err(TrajectoryError::NonPositiveDuration { .. })
    ));
    assert!(Quintic::new(
        0.0,
        1.0,
        BoundaryState::new(0.0, f64::NAN, 0.0),
        BoundaryState::at_rest(1.0)
    )
    .is_err());
    // Extreme but finite input whose coefficients overflow is refused.
    assert!(Quintic::rest_to_rest(-1e308, 1e308, 0.0, 1e-300).is_err());
}
