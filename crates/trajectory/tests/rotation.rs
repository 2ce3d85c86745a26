//! LERP (Eq. 4.4) and SLERP (Eq. 4.5).

mod common;

use armgym_trajectory::{lerp, lerp_into, lerp_point, lerp_slice, rotation_angle_between, slerp};
use common::Rng;
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

fn random_rotation(rng: &mut Rng) -> UnitQuaternion<f64> {
    loop {
        let q = Quaternion::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        if q.norm() > 0.1 {
            return UnitQuaternion::from_quaternion(q);
        }
    }
}

/// Rotation distance, insensitive to the sign of the quaternion.
fn dist(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b)
}

#[test]
fn lerp_endpoints_and_midpoints() {
    assert_eq!(lerp(0.1, 0.7, 0.0), 0.1);
    assert_eq!(lerp(0.1, 0.7, 1.0), 0.7);
    assert!((lerp(0.0, 2.0, 0.25) - 0.5).abs() < 1e-15);
    assert_eq!(lerp(0.0, 2.0, -1.0), 0.0);
    assert_eq!(lerp(0.0, 2.0, 5.0), 2.0);
    assert!(lerp(0.0, 1.0, f64::NAN).is_nan());
    let a = Vector3::new(0.1, -0.3, 0.7);
    let b = Vector3::new(1.3, 0.2, -0.4);
    assert_eq!(lerp_point(&a, &b, 0.0), a);
    assert_eq!(lerp_point(&a, &b, 1.0), b);
    assert!((lerp_point(&a, &b, 0.5) - (a + b) / 2.0).norm() < 1e-15);
    let q0 = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let q1 = [1.0, 1.0, 0.0, -3.0, 4.5, 6.0];
    assert_eq!(lerp_slice(&q0, &q1, 0.0).unwrap(), q0.to_vec());
    assert_eq!(lerp_slice(&q0, &q1, 1.0).unwrap(), q1.to_vec());
    let mut out = [0.0; 6];
    lerp_into(&q0, &q1, 0.5, &mut out).unwrap();
    assert_eq!(out, [0.5, 1.0, 1.0, 0.0, 4.25, 5.5]);
    assert!(lerp_slice(&q0, &q1[..5], 0.5).is_err());
    let mut short = [0.0; 2];
    assert!(lerp_into(&q0, &q1, 0.5, &mut short).is_err());
}

#[test]
fn slerp_endpoints_unit_norm_and_constant_speed() {
    let mut rng = Rng::new(51);
    for _ in 0..100 {
        let q0 = random_rotation(&mut rng);
        let q1 = random_rotation(&mut rng);
        assert_eq!(slerp(&q0, &q1, 0.0), q0);
        assert_eq!(slerp(&q0, &q1, 1.0), q1);
        let total = rotation_angle_between(&q0, &q1);
        assert!((total - dist(&q0, &q1)).abs() < 1e-9);
        let mut prev = q0;
        for k in 1..=10 {
            let t = k as f64 / 10.0;
            let q = slerp(&q0, &q1, t);
            assert!((q.quaternion().norm() - 1.0).abs() < 1e-14);
            // Constant angular speed: equal steps, and progress ∝ t.
            assert!((dist(&prev, &q) - total / 10.0).abs() < 1e-9);
            assert!((dist(&q0, &q) - t * total).abs() < 1e-9);
            prev = q;
        }
    }
}

#[test]
fn slerp_equals_equation_4_5_and_takes_the_short_way() {
    let mut rng = Rng::new(52);
    for _ in 0..100 {
        let q0 = random_rotation(&mut rng);
        let q1 = random_rotation(&mut rng);
        let t = rng.unit();
        // (Q1 Q0⁻¹)^t Q0, with the relative rotation taken as the short one.
        let eq = (q1 * q0.inverse()).powf(t) * q0;
        assert!(dist(&slerp(&q0, &q1, t), &eq) < 1e-9);
        // −q1 is the same rotation: same path.
        let neg = UnitQuaternion::new_unchecked(-q1.into_inner());
        assert!(dist(&slerp(&q0, &neg, t), &slerp(&q0, &q1, t)) < 1e-9);
        // The path turns by at most π in total.
        assert!(rotation_angle_between(&q0, &q1) <= std::f64::consts::PI + 1e-12);
    }
}

#[test]
fn slerp_nearly_parallel_and_degenerate_inputs() {
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
    let axis = Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0));
    for tiny in [1e-9, 1e-12, 1e-15, 0.0] {
        let q1 = UnitQuaternion::from_axis_angle(&axis, tiny) * q0;
        for t in [0.25, 0.5, 0.75] {
            let q = slerp(&q0, &q1, t);
            assert!(q.quaternion().coords.iter().all(|x| x.is_finite()));
            assert!((q.quaternion().norm() - 1.0).abs() < 1e-15);
            assert!(dist(&q, &q0) <= tiny + 1e-7);
        }
    }
    // Antipodal representation of the same rotation: stays put.
    let anti = UnitQuaternion::new_unchecked(-q0.into_inner());
    assert!(dist(&slerp(&q0, &anti, 0.5), &q0) < 1e-7);
    // Half-turn apart (q0·q1 = 0).
    let half = UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI) * q0;
    let mid = slerp(&q0, &half, 0.5);
    assert!((dist(&q0, &mid) - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    // Parameter clamping and NaN.
    let q1 = UnitQuaternion::from_euler_angles(1.0, 0.0, 0.0);
    assert_eq!(slerp(&q0, &q1, -0.5), q0);
    assert_eq!(slerp(&q0, &q1, 1.5), q1);
    assert!(slerp(&q0, &q1, f64::NAN)
        .quaternion()
        .coords
        .iter()
        .all(|x| x.is_nan()));
    let bad = UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    assert!(slerp(&q0, &bad, 0.5).quaternion().w.is_nan());
    assert!(rotation_angle_between(&q0, &bad).is_nan());
}
