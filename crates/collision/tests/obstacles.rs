//! Obstacle files, sphere modes and the distance query.

use armgym_collision::{Aabb, Obb, Obstacle, Obstacles, PlacedBoxes, SphereMode};
use nalgebra::Vector3;
use std::path::Path;

const FILE: &str = r#"
sphere_mode = "ball"
[[obstacles]]
kind = "sphere"
center = [0.5, 0.0, 0.2]
radius = 0.1
[[obstacles]]
kind = "box"
center = [0.0, 0.5, 0.1]
size = [0.2, 0.2, 0.2]
"#;

#[test]
fn parses_and_measures_signed_distance() {
    let o = Obstacles::parse(FILE, Path::new("obs.toml")).unwrap();
    assert_eq!(o.sphere_mode, SphereMode::Ball);
    assert_eq!(o.items.len(), 2);
    // Outside both: nearest is the sphere surface 0.1 from its centre.
    let p = Vector3::new(0.8, 0.0, 0.2);
    assert!((o.distance(&p) - 0.2).abs() < 1e-15);
    // Inside the box, 0.03 from its nearest face.
    let p = Vector3::new(0.0, 0.57, 0.1);
    assert!((o.distance(&p) + 0.03).abs() < 1e-15);
    assert!(o.contains(&p));
    // Corner region of the box: Euclidean distance to the corner.
    let p = Vector3::new(0.13, 0.64, 0.24);
    let want = (0.03f64 * 0.03 + 0.04 * 0.04 + 0.04 * 0.04).sqrt();
    assert!((o.distance(&p) - want).abs() < 1e-15);
    // No obstacles: +inf.
    assert_eq!(Obstacles::default().distance(&p), f64::INFINITY);
}

/// A box touching the sphere's AABB corner but not the ball: a hit in AABB mode (the thesis)
/// and not in ball mode.
#[test]
fn sphere_modes_differ_at_the_corners() {
    let sphere = Obstacle::Sphere {
        center: Vector3::zeros(),
        radius: 0.1,
    };
    let probe = Obb::from_aabb(&Aabb::from_center_size(
        Vector3::new(0.12, 0.12, 0.12),
        Vector3::repeat(0.05),
    ));
    let mut placed = PlacedBoxes::new();
    fill(&mut placed, probe);
    let mut o = Obstacles {
        items: vec![sphere],
        sphere_mode: SphereMode::Aabb,
        margin: 0.0,
    };
    assert_eq!(o.collides(&placed), Some((0, 0)));
    o.sphere_mode = SphereMode::Ball;
    assert_eq!(o.collides(&placed), None);
    // Distance is consistent with the mode.
    let p = Vector3::new(0.1, 0.1, 0.1);
    assert!(o.distance(&p) > 0.0);
    o.sphere_mode = SphereMode::Aabb;
    assert!(o.distance(&p).abs() < 1e-15);
}

fn fill(placed: &mut PlacedBoxes, b: Obb) {
    // Place through a one-collider model on a robot-free path: build from the public API.
    use armgym_collision::{place_into, Collider, ColliderFrame, CollisionModel};
    let robot = armgym_kinematics::Robot::new(
        "one",
        armgym_kinematics::Convention::Standard,
        vec![armgym_kinematics::Joint::revolute(
            0.0,
            0.0,
            0.0,
            0.0,
            [-1.0, 1.0],
        )],
        armgym_kinematics::Pose::identity(),
        armgym_kinematics::Pose::identity(),
    )
    .unwrap();
    let model = CollisionModel::with_all_candidates(
        vec![Collider::new(
            "probe",
            ColliderFrame::World,
            b.center,
            b.half * 2.0,
        )],
        2,
    );
    let frames = armgym_kinematics::link_frames(&robot, &[0.0]).unwrap();
    place_into(&robot, &model, &frames, placed);
}

#[test]
fn bad_files_name_the_key() {
    let cases = [
        ("[[obstacles]]\nkind = \"cone\"\ncenter = [0,0,0]\n", "cone"),
        (
            "[[obstacles]]\nkind = \"sphere\"\ncenter = [0.0,0.0,0.0]\nradius = -1.0\n",
            "obstacles[0].radius",
        ),
        (
            "[[obstacles]]\nkind = \"box\"\ncenter = [0.0,0.0,0.0]\nsize = [0.1,-0.1,0.1]\n",
            "obstacles[0].size",
        ),
        (
            "[[obstacles]]\nkind = \"box\"\ncenter = [0.0,0.0,0.0]\nsize = [0.1,0.1,0.1]\ncolour = 1\n",
            "colour",
        ),
        ("sphere_mode = \"exact\"\n", "sphere_mode"),
        ("margin = -0.002\n", "margin"),
        ("obstacle = []\n", "obstacle"),
    ];
    for (text, needle) in cases {
        let e = Obstacles::parse(text, Path::new("obs.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("obs.toml") && e.contains(needle), "{e}");
    }
}

/// A margin grows boxes (and spheres checked as boxes) per side, still boxes, and balls in
/// radius, in `collides` and `distance` alike.
#[test]
fn the_margin_grows_every_obstacle() {
    let text = "margin = 0.002\n[[obstacles]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.015\n";
    let mut o = Obstacles::parse(text, Path::new("obs.toml")).unwrap();
    assert_eq!(o.margin, 0.002);
    assert_eq!(o.sphere_mode, SphereMode::Aabb);
    // A 2 mm cube whose inner face is 16 mm out along x: outside the bare 15 mm box, inside
    // the grown 17 mm one.
    let probe = Obb::from_aabb(&Aabb::from_center_size(
        Vector3::new(0.017, 0.0, 0.0),
        Vector3::repeat(0.002),
    ));
    let mut placed = PlacedBoxes::new();
    fill(&mut placed, probe);
    assert_eq!(o.collides(&placed), Some((0, 0)));
    let p = Vector3::new(0.018, 0.0, 0.0);
    assert!((o.distance(&p) - 0.001).abs() < 1e-15);
    // The grown box keeps its corners: 17 mm out on every axis is on its surface.
    assert!(o.distance(&Vector3::repeat(0.017)).abs() < 1e-15);
    o.sphere_mode = SphereMode::Ball;
    assert_eq!(o.collides(&placed), Some((0, 0)));
    assert!((o.distance(&Vector3::repeat(0.017)) - (0.017 * 3f64.sqrt() - 0.017)).abs() < 1e-15);
    o.margin = 0.0;
    assert_eq!(o.collides(&placed), None);
    assert!((o.distance(&p) - 0.003).abs() < 1e-15);
    o.sphere_mode = SphereMode::Aabb;
    assert_eq!(o.collides(&placed), None);
    // Boxes grow too.
    let boxed = Obstacles {
        items: vec![Obstacle::Box(Aabb::from_center_size(
            Vector3::zeros(),
            Vector3::repeat(0.03),
        ))],
        sphere_mode: SphereMode::Aabb,
        margin: 0.002,
    };
    assert_eq!(boxed.collides(&placed), Some((0, 0)));
    assert!((boxed.distance(&p) - 0.001).abs() < 1e-15);
}
