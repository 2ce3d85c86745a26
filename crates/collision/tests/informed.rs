//! Informed IK: never accepts a colliding, obstructed or singular solution, and says why.

mod common;

use armgym_collision::{
    check_configuration, colliding_pairs, informed_ik, place_into, CollisionScratch, IkFailure,
    InformedIkOptions, Obstacle, Obstacles, PlacedBoxes, SphereMode,
};
use armgym_kinematics::{
    fk, link_frames, link_frames_into, random_configuration, singularity, Frames,
};
use common::{load, ROBOTS};
use nalgebra::Vector3;
use rand::{rngs::StdRng, Rng, SeedableRng};

/// Targets from random configurations (many of them self-colliding), solved from a random
/// nearby start: every accepted solution is free of self-collision on *all* candidate pairs
/// (checked independently of the reduced list) and non-singular; every self-collision
/// rejection names a pair that really overlaps.
#[test]
fn never_accepts_a_self_colliding_solution() {
    let opts = InformedIkOptions {
        singular_threshold: 1e-3,
        ..InformedIkOptions::default()
    };
    for (k, name) in ROBOTS.iter().enumerate() {
        let (robot, model) = load(name);
        let candidates = model.candidate_pairs();
        let always =
            armgym_collision::reduce_pairs(&robot, &model, 5_000, &mut StdRng::seed_from_u64(9))
                .always;
        let mut rng = StdRng::seed_from_u64(40 + k as u64);
        let mut scratch = CollisionScratch::default();
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        let (mut accepted, mut rejected_self) = (0, 0);
        for _ in 0..400 {
            let goal = random_configuration(&robot, &mut rng);
            let target = fk(&robot, &goal).unwrap();
            let mut q0 = goal;
            for (v, j) in q0.iter_mut().zip(robot.joints()) {
                *v = (*v + rng.random_range(-0.2..0.2)).clamp(j.limits[0], j.limits[1]);
            }
            let r = informed_ik(
                &robot,
                &model,
                &Obstacles::default(),
                &target,
                &q0,
                &opts,
                &mut scratch,
            )
            .unwrap();
            link_frames_into(&robot, &r.ik.q, &mut frames).unwrap();
            place_into(&robot, &model, &frames, &mut placed);
            let mut hits = Vec::new();
            colliding_pairs(&placed, &candidates, &mut hits);
            hits.retain(|p| !always.contains(p));
            match r.failure {
                None => {
                    assert!(r.ik.converged, "{name}");
                    assert!(
                        hits.is_empty(),
                        "{name}: accepted with {hits:?} overlapping"
                    );
                    let jac = armgym_kinematics::jacobian(&robot, &r.ik.q).unwrap();
                    assert!(singularity(&robot, &jac).min_singular_value >= 1e-3);
                    accepted += 1;
                }
                Some(IkFailure::SelfCollision { pair }) => {
                    assert!(hits.contains(&pair), "{name}: {pair:?} not overlapping");
                    rejected_self += 1;
                }
                Some(_) => {}
            }
        }
        assert!(
            accepted > 50 && rejected_self > 5,
            "{name}: {accepted} accepted, {rejected_self} self-collision"
        );
    }
}

/// A target inside an obstacle is reached but rejected as an obstacle hit; the same target
/// with the obstacle elsewhere is accepted. Non-finite targets come back as numerical
/// failures, not panics.
#[test]
fn obstacles_and_bad_input() {
    let (robot, model) = load("ur3");
    let home = robot.home("e1").unwrap();
    let mut target = fk(&robot, home).unwrap();
    target.translation.vector += Vector3::new(0.03, -0.02, 0.01);
    let p = target.translation.vector;
    let mut scratch = CollisionScratch::default();
    let opts = InformedIkOptions::default();
    let near = Obstacles {
        items: vec![Obstacle::Sphere {
            center: p,
            radius: 0.02,
        }],
        sphere_mode: SphereMode::Ball,
        margin: 0.0,
    };
    let r = informed_ik(&robot, &model, &near, &target, home, &opts, &mut scratch).unwrap();
    assert!(r.ik.converged);
    assert!(
        matches!(r.failure, Some(IkFailure::Obstacle { obstacle: 0, .. })),
        "{:?}",
        r.failure
    );
    let far = Obstacles {
        items: vec![Obstacle::Sphere {
            center: p + Vector3::new(0.0, 0.0, 2.0),
            radius: 0.02,
        }],
        sphere_mode: SphereMode::Ball,
        margin: 0.0,
    };
    let r = informed_ik(&robot, &model, &far, &target, home, &opts, &mut scratch).unwrap();
    assert!(r.success(), "{:?}", r.failure);

    let mut bad = target;
    bad.translation.vector.x = f64::NAN;
    let r = informed_ik(&robot, &model, &far, &bad, home, &opts, &mut scratch).unwrap();
    assert_eq!(r.failure, Some(IkFailure::Numerical));
    assert!(informed_ik(
        &robot,
        &model,
        &far,
        &target,
        &home[..3],
        &opts,
        &mut scratch
    )
    .is_err());
}

/// The singularity test rejects a converged solution at a wrist singularity (UR3, q5 = 0).
#[test]
fn singular_solutions_are_rejected() {
    let (robot, model) = load("ur3");
    let mut q = robot.home("e1").unwrap().to_vec();
    q[4] = 0.0;
    let target = fk(&robot, &q).unwrap();
    let mut scratch = CollisionScratch::default();
    let opts = InformedIkOptions::default();
    let r = informed_ik(
        &robot,
        &model,
        &Obstacles::default(),
        &target,
        &q,
        &opts,
        &mut scratch,
    )
    .unwrap();
    assert!(r.ik.converged);
    assert_eq!(r.failure, Some(IkFailure::Singular));
    assert_eq!(r.failure.map(|f| f.name()), Some("singular"));
}

/// A solution both self-colliding and singular is rejected for the self-collision: the thesis
/// tests self-collision before the singularity (THESIS_CODE.md §1.3). UR3 with q5 = 0 (wrist
/// singularity, σ_min ≈ 1e-17) folded into itself; the configuration is its own target, so the
/// solver converges at once and the checks decide.
#[test]
fn self_collision_is_reported_before_singularity() {
    let (robot, model) = load("ur3");
    let opts = InformedIkOptions {
        ik: armgym_kinematics::IkOptions {
            waypoints: 1,
            ..InformedIkOptions::default().ik
        },
        ..InformedIkOptions::default()
    };
    let mut rng = StdRng::seed_from_u64(7);
    let mut scratch = CollisionScratch::default();
    let q = (0..100_000)
        .map(|_| {
            let mut q = random_configuration(&robot, &mut rng);
            q[4] = 0.0;
            q
        })
        .find(|q| {
            let c = check_configuration(
                &robot,
                &model,
                &Obstacles::default(),
                q,
                &opts,
                &mut scratch,
            )
            .unwrap();
            c.singular && c.self_collision.is_some()
        })
        .expect("a singular, self-colliding UR3 configuration");
    let target = *link_frames(&robot, &q).unwrap().ee();
    let r = informed_ik(
        &robot,
        &model,
        &Obstacles::default(),
        &target,
        &q,
        &opts,
        &mut scratch,
    )
    .unwrap();
    assert!(r.ik.converged, "{:?}", r.ik.status);
    assert_eq!(r.ik.q, q);
    assert!(r.check.singular);
    let pair = r.check.self_collision.expect("self-collision");
    assert_eq!(r.failure, Some(IkFailure::SelfCollision { pair }));
    assert_eq!(r.failure.map(|f| f.name()), Some("self_collision"));
}
