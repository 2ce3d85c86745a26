//! The specialised box tests against parry3d and against sampled points.

use armgym_collision::parry::{parry_ball_intersects, parry_distance, parry_intersects};
use armgym_collision::{obb_aabb_intersects, obb_ball_intersects, obb_intersects, Aabb, Obb};
use armgym_kinematics::pose_from_rpy;
use nalgebra::Vector3;
use rand::{rngs::StdRng, Rng, SeedableRng};

fn random_box(rng: &mut StdRng, spread: f64) -> Obb {
    let c = [
        rng.random_range(-spread..spread),
        rng.random_range(-spread..spread),
        rng.random_range(-spread..spread),
    ];
    let rpy = [
        rng.random_range(-3.2..3.2),
        rng.random_range(-1.6..1.6),
        rng.random_range(-3.2..3.2),
    ];
    let size = Vector3::new(
        rng.random_range(0.01..0.4),
        rng.random_range(0.01..0.4),
        rng.random_range(0.01..0.4),
    );
    Obb::new(&pose_from_rpy(c, rpy), size)
}

/// On random box pairs (half of them overlapping), the SAT answer equals parry's wherever
/// parry's distance is clear of the f32 rounding band; the band is rare.
#[test]
fn sat_agrees_with_parry_on_random_boxes() {
    let mut rng = StdRng::seed_from_u64(3);
    let (mut hits, mut misses, mut band) = (0, 0, 0);
    for _ in 0..50_000 {
        let a = random_box(&mut rng, 0.3);
        let b = random_box(&mut rng, 0.3);
        let ours = obb_intersects(&a, &b);
        assert_eq!(ours, obb_intersects(&b, &a), "not symmetric: {a:?} {b:?}");
        let dist = parry_distance(&a, &b);
        if dist > 1e-5 {
            assert!(!ours, "parry: {dist} apart, SAT says overlap\n{a:?}\n{b:?}");
            misses += 1;
        } else if dist == 0.0 && parry_intersects(&a, &b) {
            // Overlapping in parry: overlapping for us unless only f32-touching; check by
            // shrinking ours slightly — a real overlap survives a 1e-5 shrink.
            let shrunk = |o: &Obb| Obb {
                half: o.half.map(|h| (h - 1e-5).max(0.0)),
                ..*o
            };
            if obb_intersects(&shrunk(&a), &shrunk(&b)) {
                assert!(ours);
                hits += 1;
            } else {
                band += 1;
            }
        } else {
            band += 1;
        }
    }
    assert!(
        hits > 10_000 && misses > 10_000,
        "hits {hits} misses {misses}"
    );
    assert!(band < 100, "{band} pairs in the rounding band");
}

/// Two boxes that share a point of a corner region overlap: a point sampled inside both
/// boxes proves overlap; SAT must agree.
#[test]
fn a_common_point_means_overlap() {
    let mut rng = StdRng::seed_from_u64(4);
    let mut proven = 0;
    for _ in 0..20_000 {
        let a = random_box(&mut rng, 0.2);
        let b = random_box(&mut rng, 0.2);
        // Sample points of `a` and test membership in `b`.
        for _ in 0..20 {
            let u = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let p = a.center + a.axes * a.half.component_mul(&u);
            let local = b.axes.tr_mul(&(p - b.center));
            if (0..3).all(|i| local[i].abs() <= b.half[i]) {
                assert!(obb_intersects(&a, &b), "{a:?} {b:?} share {p:?}");
                proven += 1;
                break;
            }
        }
    }
    assert!(proven > 1000);
}

/// Parallel boxes (cross products of equal axes vanish) are handled: separated along a face
/// normal by 1 mm, and touching.
#[test]
fn parallel_boxes() {
    let size = Vector3::new(0.2, 0.1, 0.3);
    let a = Obb::new(&pose_from_rpy([0.0, 0.0, 0.0], [0.0, 0.0, 0.7]), size);
    let shift = a.axes * Vector3::new(0.201, 0.0, 0.0);
    let b = Obb {
        center: a.center + shift,
        ..a
    };
    assert!(!obb_intersects(&a, &b));
    let c = Obb {
        center: a.center + a.axes * Vector3::new(0.2, 0.0, 0.0),
        ..a
    };
    assert!(obb_intersects(&a, &c), "touching faces count as contact");
    // Edge–edge separation: two boxes rotated 45° about z, diagonal apart.
    let r = Obb::new(
        &pose_from_rpy([0.0, 0.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_4]),
        Vector3::repeat(0.1),
    );
    let s = Obb::new(
        &pose_from_rpy([0.1415, 0.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_4]),
        Vector3::repeat(0.1),
    );
    assert!(!obb_intersects(&r, &s));
    assert!(!parry_intersects(&r, &s));
}

/// OBB–AABB and OBB–ball against parry and the OBB–OBB test.
#[test]
fn aabb_and_ball_tests() {
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..20_000 {
        let a = random_box(&mut rng, 0.3);
        let c = Vector3::new(
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
        );
        let size = Vector3::new(
            rng.random_range(0.01..0.3),
            rng.random_range(0.01..0.3),
            rng.random_range(0.01..0.3),
        );
        let bb = Aabb::from_center_size(c, size);
        assert_eq!(
            obb_aabb_intersects(&a, &bb),
            obb_intersects(&a, &Obb::from_aabb(&bb))
        );
        let radius = rng.random_range(0.01..0.2);
        let ours = obb_ball_intersects(&a, &c, radius);
        let d = (a.closest_point(&c) - c).norm() - radius;
        if d.abs() > 1e-5 {
            assert_eq!(
                ours,
                parry_ball_intersects(&a, &c, radius),
                "{a:?} {c:?} {radius}"
            );
        }
        // A ball is inside its AABB, so touching the ball implies touching the AABB.
        if ours {
            assert!(obb_aabb_intersects(
                &a,
                &Aabb::from_center_size(c, Vector3::repeat(2.0 * radius))
            ));
        }
    }
}
