//! The shipped collision models: counts of thesis Table 5.2, placement by the link frames
//! (against the thesis code's own modified-DH tables), boxes following their frames, known
//! free and colliding configurations, and the reduced list against all candidates.

mod common;

use armgym_collision::{
    colliding_pairs, place_into, reduce_pairs, self_collision, Collider, ColliderFrame,
    CollisionModel, PairSource, PlacedBoxes,
};
use armgym_kinematics::{fk, link_frames_into, pose_from_rpy, random_configuration, Frames};
use common::{load, ROBOTS};
use nalgebra::Vector3;
use rand::{rngs::StdRng, SeedableRng};

#[path = "../../kinematics/tests/common/mod.rs"]
mod kin;

/// Thesis Table 5.2: (colliders, all pairs C(n,2), pairs kept) and THESIS_CODE.md §4.3–4.4.
/// The YuMi files hold 30 pairs: the thesis's 26 plus four a reduction finds (see the file).
#[test]
fn shipped_models_have_the_thesis_counts() {
    let expected = [
        ("ur3", 7, 21, 8, 1),
        ("irb120", 7, 21, 7, 1),
        ("irb120_linear", 9, 36, 14, 1),
        ("irb14000_left", 13, 78, 30, 6),
        ("irb14000_right", 13, 78, 30, 6),
        ("epson_ls3", 5, 10, 2, 1),
    ];
    for (name, n, all, kept, fixed) in expected {
        let (_, m) = load(name);
        assert_eq!(m.len(), n, "{name}");
        assert_eq!(m.all_pair_count(), all, "{name}");
        assert_eq!(m.pairs.len(), kept, "{name}");
        assert_eq!(m.pair_source, PairSource::Stored, "{name}");
        // Fixed = world or base frame. The thesis counts the IRB 120 base riding on the
        // carriage as a base collider too (2); here it moves with joint 1.
        assert_eq!(m.fixed_count(), fixed, "{name}");
    }
    // The thesis's YuMi lists (THESIS_CODE.md §4.4) are contained in the shipped ones.
    let thesis_left: [[u16; 2]; 26] = [
        [1, 10],
        [1, 12],
        [1, 11],
        [2, 11],
        [2, 10],
        [2, 12],
        [2, 9],
        [3, 10],
        [3, 12],
        [3, 11],
        [3, 9],
        [4, 10],
        [4, 9],
        [4, 11],
        [4, 12],
        [5, 11],
        [5, 9],
        [5, 8],
        [5, 10],
        [5, 12],
        [6, 10],
        [6, 11],
        [6, 12],
        [7, 11],
        [7, 10],
        [7, 12],
    ];
    for name in ["irb14000_left", "irb14000_right"] {
        let (_, m) = load(name);
        for p in thesis_left {
            assert!(m.pairs.contains(&p), "{name}: thesis pair {p:?} missing");
        }
    }
}

/// Every box centre, placed by armgym's link frames, equals the thesis code's placement: the
/// box centre (= −origin) transformed by the modified-DH frame of its joint computed from the
/// code's own modified tables (THESIS_CODE.md §3) and base transforms.
#[test]
fn boxes_sit_where_the_thesis_code_puts_them() {
    let mut rng = StdRng::seed_from_u64(11);
    for (name, rows, prismatic) in kin::code_modified_tables() {
        let (robot, model) = load(name);
        let code = kin::table(
            name,
            armgym_kinematics::Convention::Modified,
            &rows,
            &prismatic,
            *robot.base(),
        );
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        for _ in 0..200 {
            let q = random_configuration(&robot, &mut rng);
            link_frames_into(&robot, &q, &mut frames).unwrap();
            place_into(&robot, &model, &frames, &mut placed);
            // The code's frames: T_Base · Π modified A_i(q_i).
            let mut t = robot.base().to_homogeneous();
            let mut code_frames = Vec::new();
            for (j, &qi) in code.joints().iter().zip(q.iter()) {
                let (theta, a, d, alpha) = j.effective(qi);
                t *= armgym_kinematics::modified_matrix(theta, a, d, alpha);
                code_frames.push(t);
            }
            for (c, b) in model.colliders.iter().zip(placed.boxes()) {
                let f = match c.frame {
                    ColliderFrame::World => nalgebra::Matrix4::identity(),
                    ColliderFrame::Base => robot.base().to_homogeneous(),
                    ColliderFrame::Joint(k) => code_frames[k - 1],
                    ColliderFrame::Tool => unreachable!("no tool colliders shipped"),
                };
                let centre = f.transform_point(&c.offset.translation.vector.into());
                assert!(
                    (centre.coords - b.center).norm() < 1e-12,
                    "{name} {}: {centre:?} vs {:?}",
                    c.name,
                    b.center
                );
                let axes = f.fixed_view::<3, 3>(0, 0) * c.offset.rotation.matrix();
                assert!((axes - b.axes).norm() < 1e-12, "{name} {}", c.name);
            }
        }
    }
}

/// A box fixed to the tool (any offset and orientation) follows FK exactly.
#[test]
fn a_box_on_the_tool_follows_fk() {
    let mut rng = StdRng::seed_from_u64(5);
    for name in ROBOTS {
        let (robot, _) = load(name);
        let offset = pose_from_rpy([0.01, -0.02, 0.05], [0.3, -0.2, 1.1]);
        let c = Collider {
            name: "probe".into(),
            frame: ColliderFrame::Tool,
            offset,
            size: Vector3::new(0.02, 0.03, 0.04),
        };
        let model = CollisionModel::with_all_candidates(vec![c], 2);
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        for _ in 0..100 {
            let q = random_configuration(&robot, &mut rng);
            link_frames_into(&robot, &q, &mut frames).unwrap();
            place_into(&robot, &model, &frames, &mut placed);
            let want = fk(&robot, &q).unwrap() * offset;
            let b = placed.boxes()[0];
            assert!(
                (b.center - want.translation.vector).norm() < 1e-14,
                "{name}"
            );
            assert!((b.axes - want.rotation.matrix()).norm() < 1e-14, "{name}");
            assert_eq!(b.half, Vector3::new(0.01, 0.015, 0.02));
        }
    }
}

fn collides(name: &str, q: &[f64]) -> Option<[u16; 2]> {
    let (robot, model) = load(name);
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    link_frames_into(&robot, q, &mut frames).unwrap();
    place_into(&robot, &model, &frames, &mut placed);
    self_collision(&placed, &model.pairs)
}

/// The environment homes (THESIS_CODE.md §1.5) are free of self-collision: the episodes start
/// there.
#[test]
fn homes_are_free() {
    for name in ROBOTS {
        let (robot, _) = load(name);
        for home in ["e1", "e2"] {
            let q = robot.home(home).unwrap();
            assert_eq!(collides(name, q), None, "{name} {home}");
        }
    }
}

/// Configurations folded onto the robot itself collide, on the expected pairs: each is the
/// `e1` home with one joint moved to a limit (or, for the SCARA, the arm folded back over its
/// base with the quill lowered).
#[test]
fn folded_configurations_collide() {
    let d = f64::to_radians;
    // (robot, joint index 0-based, value, expected overlapping pairs of the stored list)
    let cases: [(&str, usize, f64, &[[u16; 2]]); 5] = [
        // Elbow folded fully back: the wrist comes down on the base and onto the upper arm.
        ("ur3", 2, std::f64::consts::PI, &[[0, 5], [2, 5], [2, 6]]),
        // Leaning back to the J2 limit: the forearm (J3) hits the base.
        ("irb120", 1, d(-110.0), &[[0, 3]]),
        // On the linear axis, J2 at its forward limit: the wrist comes down onto the rail.
        ("irb120_linear", 2, d(110.0), &[[0, 6], [0, 7], [0, 8]]),
        // J7 at its limit swings the elbow into the lower body box ID_5.
        (
            "irb14000_left",
            2,
            d(-168.5),
            &[[5, 9], [5, 10], [5, 11], [5, 12], [6, 9]],
        ),
        // J3 at its upper limit folds the forearm onto the upper arm (J1/J2 boxes).
        ("irb14000_right", 3, d(80.0), &[[6, 10], [7, 10], [7, 11]]),
    ];
    for (name, joint, value, want) in cases {
        let (robot, model) = load(name);
        let mut q = robot.home("e1").unwrap().to_vec();
        q[joint] = value;
        assert!(robot.within_limits(&q), "{name}: {q:?} outside the limits");
        assert_eq!(hits(&robot, &model, &q), want, "{name} q={q:?}");
    }
    let (robot, model) = load("epson_ls3");
    let q = [d(-20.0), d(-141.0), 0.15, 0.0];
    assert_eq!(hits(&robot, &model, &q), [[0, 3], [0, 4]]);
}

fn hits(robot: &armgym_kinematics::Robot, model: &CollisionModel, q: &[f64]) -> Vec<[u16; 2]> {
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    link_frames_into(robot, q, &mut frames).unwrap();
    place_into(robot, model, &frames, &mut placed);
    let mut out = Vec::new();
    colliding_pairs(&placed, &model.pairs, &mut out);
    out
}

/// On 100 000 fresh random configurations per robot, the shipped reduced list finds every
/// self-collision that the full candidate list (all pairs with j − i > 2) finds — leaving out
/// the pairs that touch by construction, which a reduction on other samples identifies and
/// which must then overlap in every one of the fresh samples too.
#[test]
fn reduced_list_misses_nothing_on_fresh_samples() {
    for (k, name) in ROBOTS.iter().enumerate() {
        let (robot, model) = load(name);
        let always = reduce_pairs(&robot, &model, 20_000, &mut StdRng::seed_from_u64(77)).always;
        let all: Vec<[u16; 2]> = model
            .candidate_pairs()
            .into_iter()
            .filter(|p| !always.contains(p))
            .collect();
        let mut rng = StdRng::seed_from_u64(1000 + k as u64);
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        let mut found = Vec::new();
        let mut touching = Vec::new();
        let mut colliding = 0;
        for _ in 0..100_000 {
            let q = random_configuration(&robot, &mut rng);
            link_frames_into(&robot, &q, &mut frames).unwrap();
            place_into(&robot, &model, &frames, &mut placed);
            colliding_pairs(&placed, &all, &mut found);
            let reduced = self_collision(&placed, &model.pairs);
            assert_eq!(
                reduced.is_some(),
                !found.is_empty(),
                "{name} q={q:?}: all candidates {found:?}, reduced {reduced:?}"
            );
            colliding_pairs(&placed, &always, &mut touching);
            assert_eq!(
                touching, always,
                "{name} q={q:?}: a by-construction pair separated"
            );
            colliding += usize::from(!found.is_empty());
        }
        assert!(colliding > 0, "{name}: no sample collided at all");
    }
}
