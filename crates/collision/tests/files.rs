//! Collision sections of robot files: errors name the file and key; generated colliders when
//! a file has none.

mod common;

use armgym_collision::{
    generate_colliders, place_into, ColliderSource, CollisionModel, PairSource, PlacedBoxes,
};
use armgym_kinematics::{link_frames_into, parse_robot, random_configuration, Frames};
use rand::{rngs::StdRng, SeedableRng};
use std::path::Path;

fn ur3_text() -> String {
    std::fs::read_to_string(common::robot_path("ur3")).unwrap()
}

/// The UR3 file without its collision sections.
fn bare_ur3() -> String {
    let t = ur3_text();
    t[..t.find("[[colliders]]").unwrap()].to_string()
}

fn err(text: &str) -> String {
    let doc = parse_robot(text, Path::new("robots/x.toml")).unwrap();
    CollisionModel::from_document(&doc).unwrap_err().to_string()
}

#[test]
fn bad_collision_sections_name_file_and_key() {
    let base = bare_ur3();
    let col = |extra: &str| {
        format!("{base}\n[[colliders]]\nname = \"b\"\nframe = \"base\"\ncenter = [0.0, 0.0, 0.0]\nsize = [0.1, 0.1, 0.1]\n{extra}")
    };
    let cases = [
        (col("colour = 1\n"), "colour"),
        (
            format!("{base}\n[[colliders]]\nname = \"b\"\nframe = 7\ncenter = [0.0, 0.0, 0.0]\nsize = [0.1, 0.1, 0.1]\n"),
            "colliders[0].frame",
        ),
        (
            format!("{base}\n[[colliders]]\nname = \"b\"\nframe = \"link\"\ncenter = [0.0, 0.0, 0.0]\nsize = [0.1, 0.1, 0.1]\n"),
            "colliders[0].frame",
        ),
        (
            format!("{base}\n[[colliders]]\nname = \"b\"\nframe = 1\ncenter = [0.0, 0.0, 0.0]\nsize = [0.1, -0.1, 0.1]\n"),
            "colliders[0].size",
        ),
        (col("[collision]\npairs = [[0, 5]]\n"), "collision.pairs[0]"),
        (
            format!("{}\n[collision]\npairs = [[0, 1]]\n", ur3_text().replace("\n[collision]\n", "\n[ignored]\n").split("[ignored]").next().unwrap()),
            "collision.pairs[0]",
        ),
        (col("[collision]\nthickness = 0.1\n"), "collision.thickness"),
        (format!("{base}\n[collision]\nthickness = -0.1\n"), "collision.thickness"),
        (format!("{base}\n[collision]\nofset = 2\n"), "ofset"),
    ];
    for (text, needle) in cases {
        let e = err(&text);
        assert!(
            e.contains("robots/x.toml") && e.contains(needle),
            "{needle}: {e}"
        );
    }
}

#[test]
fn unknown_top_level_keys_are_rejected_by_the_full_loader() {
    let dir = std::env::temp_dir().join(format!("armgym-col-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("ur3.toml");
    std::fs::write(&p, format!("{}\n[colider]\nx = 1\n", ur3_text())).unwrap();
    let e = CollisionModel::load(&p).unwrap_err().to_string();
    assert!(e.contains("colider") && e.contains("ur3.toml"), "{e}");
    std::fs::write(&p, ur3_text()).unwrap();
    assert!(CollisionModel::load(&p).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Without `[[colliders]]`, one box per segment is generated and every pair with j − i > 2
/// is checked; the boxes contain the link frame origins they join, in every configuration.
#[test]
fn generated_colliders_cover_the_chain() {
    let mut rng = StdRng::seed_from_u64(2);
    for name in common::ROBOTS {
        let text = std::fs::read_to_string(common::robot_path(name)).unwrap();
        let bare = &text[..text.find("\n# Collision model").unwrap_or(text.len())];
        let doc = parse_robot(bare, Path::new("bare.toml")).unwrap();
        let m = CollisionModel::from_document(&doc).unwrap();
        let robot = &doc.robot;
        assert_eq!(
            m.collider_source,
            ColliderSource::Generated { thickness: 0.05 }
        );
        assert_eq!(m.pair_source, PairSource::AllCandidates);
        assert_eq!(m.len(), robot.dof() + 1);
        assert_eq!(m.colliders, generate_colliders(robot, 0.05));
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        for _ in 0..200 {
            let q = random_configuration(robot, &mut rng);
            link_frames_into(robot, &q, &mut frames).unwrap();
            place_into(robot, &m, &frames, &mut placed);
            let b = placed.boxes();
            let origins: Vec<_> = std::iter::once(robot.base().translation.vector)
                .chain(frames.links().iter().map(|f| f.translation.vector))
                .chain(std::iter::once(frames.ee().translation.vector))
                .collect();
            for (k, bx) in b.iter().enumerate() {
                for p in [origins[k], origins[k + 1]] {
                    let local = bx.axes.tr_mul(&(p - bx.center));
                    assert!(
                        (0..3).all(|i| local[i].abs() <= bx.half[i] + 1e-12),
                        "{name} box {k} misses {p:?}"
                    );
                }
            }
        }
    }
}

/// The arms added for issue 16 (three imported from URDF, three from published DH tables):
/// each loads with its collision model (generated boxes, a stored reduced pair list), and
/// together they cover 4 to 7 joints and prismatic joints.
#[test]
fn added_arms_load_with_generated_colliders_and_stored_pairs() {
    let arms = [
        ("kuka_iiwa", 7, 0),
        ("franka_panda", 7, 0),
        ("xarm6", 6, 0),
        ("stanford_arm", 6, 1),
        ("cobra600", 4, 1),
        ("kuka_kr5", 6, 0),
    ];
    for (name, dof, prismatic) in arms {
        let path = common::robot_path(name);
        let (robot, model) =
            CollisionModel::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(robot.dof(), dof, "{name}");
        let p = robot
            .joints()
            .iter()
            .filter(|j| j.kind == armgym_kinematics::JointKind::Prismatic)
            .count();
        assert_eq!(p, prismatic, "{name}");
        assert!(
            matches!(model.collider_source, ColliderSource::Generated { .. }),
            "{name}"
        );
        assert_eq!(model.colliders.len(), dof + 1, "{name}");
        assert_eq!(model.pair_source, PairSource::Stored, "{name}");
    }
}
