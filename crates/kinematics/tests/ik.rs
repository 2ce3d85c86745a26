//! Inverse kinematics: round trips on every robot and method, limits, waypoints, bad input.

mod common;
use armgym_kinematics::{
    fk, ik, ik_into, jacobian, link_frames, singularity, Frames, IkMethod, IkOptions, IkStatus,
    JointKind, Pose, Robot,
};
use common::*;
use nalgebra::{Translation3, Vector3};

/// A configuration well inside the limits and a start near it.
fn near_pair(r: &Robot, rng: &mut Lcg, spread: f64) -> (Vec<f64>, Vec<f64>) {
    let goal: Vec<f64> = r
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits[0], j.limits[1]);
            let m = 0.1 * (hi - lo);
            lo + m + (hi - lo - 2.0 * m) * rng.next_f64()
        })
        .collect();
    let start = goal
        .iter()
        .zip(r.joints())
        .map(|(&g, j)| {
            let s = if j.kind == JointKind::Prismatic {
                spread * 0.1
            } else {
                spread
            };
            (g + s * (2.0 * rng.next_f64() - 1.0)).clamp(j.limits[0], j.limits[1])
        })
        .collect();
    (goal, start)
}

/// Round trips from starts 0.1 rad (0.01 m) away. The convergence rate is counted over goals
/// away from singularities (σ_min ≥ 1e-2): near them Sugihara's fixed bias w̃ = 1e-4 ≫ σ² makes
/// damped steps tiny, which is the method's documented trade of speed for stability.
fn round_trip(method: IkMethod, opts: IkOptions, cases: usize, min_rate: f64) {
    let mut rng = Lcg(31);
    for name in ROBOTS {
        let r = robot(name);
        let mut ok = 0;
        let mut counted = 0;
        while counted < cases {
            let (goal, start) = near_pair(&r, &mut rng, 0.1);
            let well_conditioned =
                singularity(&r, &jacobian(&r, &goal).unwrap()).min_singular_value >= 1e-2;
            let target = fk(&r, &goal).unwrap();
            let res = ik(&r, &target, &start, &IkOptions { method, ..opts }).unwrap();
            assert!(
                r.within_limits(&res.q),
                "{name} {method:?}: left the limits"
            );
            assert!(res.iterations <= opts.max_iterations * opts.waypoints);
            counted += usize::from(well_conditioned);
            if res.converged {
                ok += usize::from(well_conditioned);
                // Check independently of the solver's own bookkeeping.
                let got = fk(&r, &res.q).unwrap();
                let dp = (got.translation.vector - target.translation.vector).norm();
                // E < tol bounds every weighted error component by sqrt(2·tol).
                let bound = (2.0 * opts.tolerance).sqrt() * 1.01 + 1e-15;
                assert!(dp < bound, "{name} {method:?}: converged but dp = {dp:e}");
                if opts.weights[3] > 0.0 {
                    let dr = (got.rotation.matrix() - target.rotation.matrix())
                        .abs()
                        .max();
                    assert!(
                        dr < 2.0 * bound,
                        "{name} {method:?}: converged but dR = {dr:e}"
                    );
                }
                assert!(res.error < opts.tolerance && res.position_error < bound);
            }
        }
        let rate = ok as f64 / cases as f64;
        assert!(
            rate >= min_rate,
            "{name} {method:?}: {ok}/{cases} converged"
        );
    }
}

#[test]
fn lm_round_trips_to_machine_precision() {
    // Near singularities (σ_min ~ 1e-3, σ² ≪ w̃ = 1e-4) Sugihara's damping converges slowly:
    // 500 iterations as in the thesis's IK test scripts.
    let opts = IkOptions {
        tolerance: 1e-28,
        max_iterations: 500,
        ..IkOptions::default()
    };
    round_trip(IkMethod::LevenbergMarquardt, opts, 300, 0.99);
}

#[test]
fn newton_raphson_round_trips() {
    let opts = IkOptions {
        tolerance: 1e-26,
        max_iterations: 100,
        ..IkOptions::default()
    };
    round_trip(IkMethod::NewtonRaphson, opts, 100, 0.95);
}

#[test]
fn gauss_newton_round_trips() {
    let opts = IkOptions {
        tolerance: 1e-26,
        max_iterations: 100,
        ..IkOptions::default()
    };
    // The normal equations square the condition number: expect a few misses near singularities.
    round_trip(IkMethod::GaussNewton, opts, 100, 0.9);
}

#[test]
fn jacobian_transpose_round_trips_position_only() {
    // Gradient descent converges linearly: loose tolerance, many iterations, position only.
    let opts = IkOptions {
        tolerance: 1e-14,
        max_iterations: 5000,
        ..IkOptions::default()
    }
    .position_only();
    round_trip(IkMethod::JacobianTranspose, opts, 20, 0.8);
}

#[test]
fn position_only_ignores_orientation() {
    let r = robot("ur3");
    let q0 = r.home("e1").unwrap().to_vec();
    let home = fk(&r, &q0).unwrap();
    // Same position shift with a wildly different (unreachable together) orientation.
    let target = Pose::from_parts(
        Translation3::from(home.translation.vector + Vector3::new(0.03, -0.02, 0.01)),
        nalgebra::Rotation3::from_euler_angles(2.0, 1.0, -2.5),
    );
    let res = ik(
        &r,
        &target,
        &q0,
        &IkOptions {
            tolerance: 1e-28,
            ..IkOptions::default()
        }
        .position_only(),
    )
    .unwrap();
    assert!(res.converged, "{res:?}");
    assert!(res.position_error < 1e-13);
    assert!(res.orientation_error > 0.1);
}

#[test]
fn waypoints_reach_distant_targets() {
    // THESIS_CODE.md §5 IK test pairs for the UR3 (degrees): initial → final.
    let r = robot("ur3");
    let q0: Vec<f64> = [-110.0f64, -55.0, -85.0, -105.0, 80.0, 45.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let q1: Vec<f64> = [-60.0f64, -95.0, -115.0, -10.0, 40.0, -45.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let target = fk(&r, &q1).unwrap();
    let opts = IkOptions {
        waypoints: 10,
        max_iterations: 500,
        ..IkOptions::default()
    };
    let res = ik(&r, &target, &q0, &opts).unwrap();
    assert!(res.converged, "{res:?}");
    assert_eq!(res.waypoints_done, 10);
    assert!(
        res.position_error < 1e-14 && res.orientation_error < 1e-13,
        "{res:?}"
    );
}

#[test]
fn unreachable_target_fails_cleanly() {
    let r = robot("ur3");
    let q0 = r.home("e1").unwrap().to_vec();
    let target = Pose::from_parts(
        Translation3::new(2.0, 0.0, 0.5),
        nalgebra::Rotation3::identity(),
    );
    let opts = IkOptions {
        max_iterations: 50,
        ..IkOptions::default()
    };
    let res = ik(&r, &target, &q0, &opts).unwrap();
    assert!(!res.converged);
    assert!(matches!(
        res.status,
        IkStatus::NotConverged | IkStatus::JointLimit
    ));
    assert_eq!(res.iterations, 50);
    assert!(res.position_error > 1.0);
    assert!(r.within_limits(&res.q));
}

#[test]
fn joint_limits_hold_joints_at_last_valid_value() {
    // Epson joint 3 (the quill) cannot go below 0: a target above the top of its stroke.
    let r = robot("epson_ls3");
    let q0 = r.home("e1").unwrap().to_vec();
    let home = fk(&r, &q0).unwrap();
    let target = Pose::from_parts(
        Translation3::from(home.translation.vector + Vector3::new(0.0, 0.0, 0.05)),
        home.rotation,
    );
    let res = ik(
        &r,
        &target,
        &q0,
        &IkOptions {
            max_iterations: 30,
            ..IkOptions::default()
        },
    )
    .unwrap();
    assert!(!res.converged);
    assert_eq!(res.status, IkStatus::JointLimit);
    assert!(res.limit_hits > 0);
    assert!(r.within_limits(&res.q));
}

#[test]
fn non_finite_inputs_are_reported_not_iterated() {
    let r = robot("irb120");
    let q0 = r.home("e1").unwrap().to_vec();
    let nan_target = Pose::from_parts(
        Translation3::new(f64::NAN, 0.0, 0.3),
        nalgebra::Rotation3::identity(),
    );
    let res = ik(&r, &nan_target, &q0, &IkOptions::default()).unwrap();
    assert_eq!(res.status, IkStatus::NonFiniteTarget);
    assert_eq!(res.iterations, 0);
    assert_eq!(res.q.as_slice(), q0.as_slice());
    let target = fk(&r, &q0).unwrap();
    let mut bad = q0.clone();
    bad[2] = f64::INFINITY;
    assert_eq!(
        ik(&r, &target, &bad, &IkOptions::default()).unwrap().status,
        IkStatus::NonFiniteStart
    );
    assert!(ik(&r, &target, &q0[..3], &IkOptions::default()).is_err());
    assert!(ik(
        &r,
        &target,
        &q0,
        &IkOptions {
            waypoints: 0,
            ..IkOptions::default()
        }
    )
    .is_err());
    assert!(ik(
        &r,
        &target,
        &q0,
        &IkOptions {
            weights: [0.0; 6],
            ..IkOptions::default()
        }
    )
    .is_err());
    assert!(ik(
        &r,
        &target,
        &q0,
        &IkOptions {
            tolerance: f64::NAN,
            ..IkOptions::default()
        }
    )
    .is_err());
}

#[test]
fn undamped_lm_at_singularity_reports_numerical_failure_or_converges() {
    // With w̃ = 0 and E = 0 the damped system may be singular; the solver must not panic.
    let r = robot("ur3");
    let q = [0.3, -1.0, 1.2, -0.5, 0.0, 0.7];
    let target = fk(&r, &q).unwrap();
    let res = ik(
        &r,
        &target,
        &q,
        &IkOptions {
            damping_bias: 0.0,
            ..IkOptions::default()
        },
    )
    .unwrap();
    assert!(res.converged, "start equals target: zero iterations");
    assert_eq!(res.iterations, 0);
}

/// `ik_into` returns what `ik` returns and leaves the link frames of the configuration it
/// reached (bit for bit what `link_frames` gives for `result.q`), converged or not, with and
/// without waypoints, and on a non-finite target (the start's frames).
#[test]
fn ik_into_leaves_the_frames_of_the_result() {
    let mut rng = Lcg(5);
    for name in ROBOTS {
        let r = robot(name);
        for k in 0..40 {
            let (goal, start) = near_pair(&r, &mut rng, if k % 2 == 0 { 0.1 } else { 1.5 });
            let mut target = fk(&r, &goal).unwrap();
            if k == 39 {
                target.translation.vector.x = f64::NAN;
            }
            let opts = IkOptions {
                waypoints: 1 + k % 5,
                max_iterations: 20 + k,
                ..IkOptions::default()
            };
            let mut frames = Frames::new();
            let got = ik_into(&r, &target, &start, &opts, &mut frames).unwrap();
            let want = ik(&r, &target, &start, &opts).unwrap();
            assert_eq!(format!("{got:?}"), format!("{want:?}"), "{name}");
            let f = link_frames(&r, &got.q).unwrap();
            assert_eq!(frames.ee(), f.ee(), "{name}");
            assert_eq!(frames.links(), f.links(), "{name}");
        }
    }
}
