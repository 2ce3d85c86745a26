//! The generated URDF, parsed back with `urdf-rs`, against armgym's own kinematics and
//! collision placement: FK through the parsed joint tree (origins, axes, joint values) equals
//! [`fk`] and every link frame equals [`link_frames_into`]'s to 1e-12 on random
//! configurations; joints, types, limits, boxes (link, size, placement against [`place_into`])
//! and inertials are as documented. For all six shipped robots in standard form and converted to
//! modified form, and for a synthetic robot with every joint kind, direction, collider frame and
//! a gimbal-locked tool.

use armgym_collision::urdf::{
    self as gen, BASE_LINK, BOX_MASS, DEFAULT_EFFORT, DEFAULT_VELOCITY, EE_JOINT, EE_LINK,
    PLACEHOLDER_INERTIA, PLACEHOLDER_MASS,
};
use armgym_collision::{place_into, Collider, ColliderFrame, CollisionModel, PlacedBoxes};
use armgym_kinematics::{
    fk, link_frames_into, pose_from_rpy, rpy_from_rotation, to_modified, Convention, Frames, Joint,
    JointKind, Pose, PrismaticAxis, Robot,
};
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

const TOL: f64 = 1e-12;
const SAMPLES: usize = 200;

const ROBOTS: [&str; 6] = [
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/ur3.toml"),
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/irb120.toml"),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/irb120_linear.toml"
    ),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/irb14000_left.toml"
    ),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/irb14000_right.toml"
    ),
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/epson_ls3.toml"),
];

fn load(path: &str) -> (Robot, CollisionModel) {
    CollisionModel::load(Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn parse(text: &str, what: &str) -> urdf_rs::Robot {
    urdf_rs::read_from_string(text).unwrap_or_else(|e| panic!("{what}: URDF does not parse: {e}"))
}

/// `Trans(xyz)·Rz(y)·Ry(p)·Rx(r)`, URDF's reading of an `<origin>`.
fn pose_of(o: &urdf_rs::Pose) -> Pose {
    Pose::from_parts(
        Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
        Rotation3::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    )
}

fn max_diff(a: &Pose, b: &Pose) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).abs().max();
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    dt.max(dr)
}

/// The serial chain of the parsed URDF from `base_link`: (joint, child link) in order.
fn chain(u: &urdf_rs::Robot) -> Vec<(&urdf_rs::Joint, &urdf_rs::Link)> {
    let mut out = Vec::new();
    let mut current = BASE_LINK.to_string();
    loop {
        let children: Vec<_> = u
            .joints
            .iter()
            .filter(|j| j.parent.link == current)
            .collect();
        match children.as_slice() {
            [] => break,
            [j] => {
                let link = u
                    .links
                    .iter()
                    .find(|l| l.name == j.child.link)
                    .unwrap_or_else(|| {
                        panic!("joint {} has no child link {}", j.name, j.child.link)
                    });
                out.push((*j, link));
                current = j.child.link.clone();
            }
            _ => panic!(
                "link {current} has {} child joints, expected a serial chain",
                children.len()
            ),
        }
    }
    assert_eq!(
        out.len(),
        u.joints.len(),
        "every joint is on the chain from base_link"
    );
    out
}

/// Pose (relative to `base_link`) of every link of the chain for joint values `q` (one per
/// movable joint, in chain order): `T_child = T_parent · origin · motion(axis, q)`.
fn chain_poses(chain: &[(&urdf_rs::Joint, &urdf_rs::Link)], q: &[f64]) -> Vec<Pose> {
    let mut t = Pose::identity();
    let mut qi = q.iter();
    let mut out = Vec::with_capacity(chain.len());
    for (j, _) in chain {
        t *= pose_of(&j.origin);
        let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        match j.joint_type {
            urdf_rs::JointType::Fixed => {}
            urdf_rs::JointType::Revolute => {
                let v = *qi.next().expect("a value per movable joint");
                t *= Pose::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&Unit::new_normalize(axis), v),
                );
            }
            urdf_rs::JointType::Prismatic => {
                let v = *qi.next().expect("a value per movable joint");
                t *= Pose::from_parts(Translation3::from(axis * v), Rotation3::identity());
            }
            ref other => panic!("unexpected joint type {other:?}"),
        }
        out.push(t);
    }
    assert!(qi.next().is_none(), "a movable joint per value");
    out
}

/// The link a collider must be in, by the documented mapping.
fn expected_link(c: &Collider) -> String {
    match c.frame {
        ColliderFrame::World | ColliderFrame::Base => BASE_LINK.into(),
        ColliderFrame::Joint(k) => format!("link{k}"),
        ColliderFrame::Tool => EE_LINK.into(),
    }
}

fn box_size(g: &urdf_rs::Geometry) -> Vector3<f64> {
    match g {
        urdf_rs::Geometry::Box { size } => Vector3::new(size[0], size[1], size[2]),
        other => panic!("expected a box, got {other:?}"),
    }
}

fn inertia_matrix(i: &urdf_rs::Inertia) -> Matrix3<f64> {
    Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    )
}

/// Inertia tensor about the link origin, in link axes, of mass `m` with centre and axes `p` and
/// tensor `i` about its centre in those axes.
fn about_link_origin(p: &Pose, m: f64, i: &Matrix3<f64>) -> Matrix3<f64> {
    let r = p.rotation.matrix();
    let c = p.translation.vector;
    r * i * r.transpose() + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m
}

/// Everything the URDF of `robot` must satisfy; `label` names the case in messages.
fn check(robot: &Robot, model: &CollisionModel, label: &str, seed: u64) {
    let text = gen::urdf(robot, model);
    let u = parse(&text, label);
    let n = robot.dof();
    assert_eq!(u.name, robot.name(), "{label}: robot name");

    // Structure: N movable joints then the fixed ee joint; links base_link, link1..N, ee_link.
    let chain = chain(&u);
    assert_eq!(chain.len(), n + 1, "{label}: joint count");
    assert_eq!(u.links.len(), n + 2, "{label}: link count");
    for (i, (j, link)) in chain.iter().enumerate() {
        if i == n {
            assert_eq!(j.name, EE_JOINT, "{label}");
            assert_eq!(j.joint_type, urdf_rs::JointType::Fixed, "{label}");
            assert_eq!(link.name, EE_LINK, "{label}");
            continue;
        }
        let rj = &robot.joints()[i];
        assert_eq!(j.name, format!("joint{}", i + 1), "{label}");
        assert_eq!(link.name, format!("link{}", i + 1), "{label}");
        let ty = match rj.kind {
            JointKind::Revolute => urdf_rs::JointType::Revolute,
            JointKind::Prismatic => urdf_rs::JointType::Prismatic,
        };
        assert_eq!(j.joint_type, ty, "{label}: joint {} type", i + 1);
        assert_eq!(
            [j.limit.lower, j.limit.upper],
            rj.limits,
            "{label}: joint {} limits",
            i + 1
        );
        assert_eq!(j.limit.effort, DEFAULT_EFFORT, "{label}");
        assert_eq!(j.limit.velocity, DEFAULT_VELOCITY, "{label}");
        // Axes: ±z, or ±x for x-prismatic joints with a zero θ offset (all convertible tables).
        let axis = *j.axis.xyz;
        let d = rj.direction;
        match (rj.kind, rj.axis) {
            (JointKind::Prismatic, PrismaticAxis::X) if rj.theta == 0.0 => {
                assert_eq!(axis, [d, 0.0, 0.0], "{label}: joint {} axis", i + 1)
            }
            (JointKind::Prismatic, PrismaticAxis::X) => {
                assert_eq!(axis[2], 0.0, "{label}: joint {} axis", i + 1)
            }
            _ => assert_eq!(axis, [0.0, 0.0, d], "{label}: joint {} axis", i + 1),
        }
    }

    // Colliders: each one a box of its size in its link, in model order, visual and collision.
    let mut seen = 0;
    for link in &u.links {
        let mine: Vec<&Collider> = model
            .colliders
            .iter()
            .filter(|c| expected_link(c) == link.name)
            .collect();
        assert_eq!(
            link.collision.len(),
            mine.len(),
            "{label}: boxes in {}",
            link.name
        );
        assert_eq!(
            link.visual.len(),
            mine.len(),
            "{label}: visuals in {}",
            link.name
        );
        for ((col, vis), c) in link.collision.iter().zip(&link.visual).zip(&mine) {
            assert_eq!(col.name.as_deref(), Some(c.name.as_str()), "{label}");
            assert_eq!(vis.name.as_deref(), Some(c.name.as_str()), "{label}");
            assert_eq!(
                box_size(&col.geometry),
                c.size,
                "{label}: size of {}",
                c.name
            );
            assert_eq!(
                box_size(&vis.geometry),
                c.size,
                "{label}: size of {}",
                c.name
            );
            assert_eq!(col.origin.xyz, vis.origin.xyz, "{label}");
            assert_eq!(col.origin.rpy, vis.origin.rpy, "{label}");
        }
        seen += mine.len();

        // Inertial: one box → its centre and the exact cuboid formula; several → the summed
        // tensor about the link origin; none → the placeholder.
        let inertial = &link.inertial;
        let tensor = inertia_matrix(&inertial.inertia);
        match mine.as_slice() {
            [] => {
                assert_eq!(inertial.mass.value, PLACEHOLDER_MASS, "{label}");
                assert_eq!(
                    tensor,
                    Matrix3::from_diagonal_element(PLACEHOLDER_INERTIA),
                    "{label}"
                );
            }
            [c] => {
                assert_eq!(inertial.mass.value, BOX_MASS, "{label}");
                assert_eq!(inertial.origin.xyz, link.collision[0].origin.xyz, "{label}");
                assert_eq!(inertial.origin.rpy, link.collision[0].origin.rpy, "{label}");
                let [x, y, z] = [c.size.x, c.size.y, c.size.z];
                let m = BOX_MASS;
                let want = Matrix3::from_diagonal(&Vector3::new(
                    m * (y * y + z * z) / 12.0,
                    m * (x * x + z * z) / 12.0,
                    m * (x * x + y * y) / 12.0,
                ));
                assert_eq!(tensor, want, "{label}: inertia of {}", link.name);
            }
            many => {
                let m = BOX_MASS * many.len() as f64;
                assert_eq!(inertial.mass.value, m, "{label}");
                let mut want = Matrix3::zeros();
                for col in &link.collision {
                    let s = box_size(&col.geometry);
                    let i = Matrix3::from_diagonal(&Vector3::new(
                        BOX_MASS * (s.y * s.y + s.z * s.z) / 12.0,
                        BOX_MASS * (s.x * s.x + s.z * s.z) / 12.0,
                        BOX_MASS * (s.x * s.x + s.y * s.y) / 12.0,
                    ));
                    want += about_link_origin(&pose_of(&col.origin), BOX_MASS, &i);
                }
                let got = about_link_origin(&pose_of(&inertial.origin), m, &tensor);
                assert!(
                    (got - want).abs().max() < TOL,
                    "{label}: inertia of {}: {got} vs {want}",
                    link.name
                );
            }
        }
    }
    assert_eq!(seen, model.len(), "{label}: every collider in some link");

    // FK, link frames and box placement on random configurations.
    let link_index = |name: &str| chain.iter().position(|(_, l)| l.name == name);
    let mut rng = StdRng::seed_from_u64(seed);
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    let base = *robot.base();
    for s in 0..SAMPLES {
        let q: Vec<f64> = robot
            .joints()
            .iter()
            .map(|j| rng.random_range(j.limits[0]..=j.limits[1]))
            .collect();
        let poses = chain_poses(&chain, &q);
        let world = |i: usize| base * poses[i];
        let ee = fk(robot, &q).unwrap_or_else(|e| panic!("{e}"));
        let e = max_diff(&world(n), &ee);
        assert!(
            e < TOL,
            "{label}: sample {s}: FK differs by {e:e} at q = {q:?}"
        );
        link_frames_into(robot, &q, &mut frames).unwrap_or_else(|e| panic!("{e}"));
        for (k, f) in frames.links().iter().enumerate() {
            let e = max_diff(&world(k), f);
            assert!(
                e < TOL,
                "{label}: sample {s}: link {} differs by {e:e}",
                k + 1
            );
        }
        place_into(robot, model, &frames, &mut placed);
        for (c, b) in model.colliders.iter().zip(placed.boxes()) {
            let name = expected_link(c);
            let link_pose = match link_index(&name) {
                Some(i) => world(i),
                None => base,
            };
            let link = u
                .links
                .iter()
                .find(|l| l.name == name)
                .expect("link exists");
            let col = link
                .collision
                .iter()
                .find(|col| col.name.as_deref() == Some(c.name.as_str()))
                .expect("collider present");
            let p = link_pose * pose_of(&col.origin);
            let dc = (p.translation.vector - b.center).abs().max();
            let da = (p.rotation.matrix() - b.axes).abs().max();
            assert!(
                dc < TOL && da < TOL,
                "{label}: sample {s}: box {} placed {dc:e} / {da:e} away",
                c.name
            );
        }
    }
}

#[test]
fn shipped_robots_in_both_conventions() {
    for (i, path) in ROBOTS.iter().enumerate() {
        let (robot, model) = load(path);
        assert_eq!(robot.convention(), Convention::Standard, "{path}");
        check(&robot, &model, &format!("{path} (standard)"), i as u64);
        let modified = to_modified(&robot).unwrap_or_else(|e| panic!("{path}: {e}"));
        check(
            &modified,
            &model,
            &format!("{path} (modified)"),
            100 + i as u64,
        );
    }
}

/// Every joint kind and direction, x-prismatic with a θ offset in modified form, non-trivial
/// base and tool (the tool at pitch π/2 exactly), boxes on every kind of frame, rotated boxes,
/// and two boxes on one link.
fn synthetic() -> (Robot, CollisionModel) {
    let prismatic_x = |theta, a, d, alpha, limits| Joint {
        axis: PrismaticAxis::X,
        direction: -1.0,
        ..Joint::prismatic(theta, a, d, alpha, limits)
    };
    let joints = vec![
        Joint {
            direction: -1.0,
            ..Joint::revolute(0.4, 0.0, 0.2, 0.0, [-2.0, 2.0])
        },
        prismatic_x(0.3, 0.1, 0.05, -FRAC_PI_2, [0.0, 0.5]),
        Joint::prismatic(-0.7, 0.2, 0.1, FRAC_PI_2, [-0.1, 0.3]),
        Joint::revolute(PI, 0.05, 0.0, FRAC_PI_2, [-PI, PI]),
        Joint {
            direction: -1.0,
            ..Joint::revolute(-FRAC_PI_2, 0.0, 0.07, -FRAC_PI_2, [-1.0, 3.0])
        },
    ];
    let base = pose_from_rpy([0.1, -0.2, 0.3], [0.2, -0.4, 1.1]);
    let tool = pose_from_rpy([0.0, 0.01, 0.12], [0.0, FRAC_PI_2, 0.3]);
    let robot = Robot::new(
        "synthetic <test> & \"arm\"",
        Convention::Modified,
        joints,
        base,
        tool,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let rotated = |name: &str, frame, c: [f64; 3], rpy: [f64; 3], s: [f64; 3]| Collider {
        name: name.into(),
        frame,
        offset: pose_from_rpy(c, rpy),
        size: Vector3::from(s),
    };
    let colliders = vec![
        rotated(
            "table",
            ColliderFrame::World,
            [0.3, 0.1, -0.05],
            [0.0, 0.0, 0.5],
            [1.0, 0.6, 0.1],
        ),
        rotated(
            "pedestal",
            ColliderFrame::Base,
            [0.0, 0.0, 0.05],
            [0.1, 0.0, 0.0],
            [0.2, 0.2, 0.1],
        ),
        rotated(
            "J1 a",
            ColliderFrame::Joint(1),
            [0.0, 0.0, 0.1],
            [0.0; 3],
            [0.1, 0.1, 0.2],
        ),
        rotated(
            "J1 b",
            ColliderFrame::Joint(1),
            [0.05, 0.02, 0.0],
            [0.3, -0.2, 0.1],
            [0.04, 0.3, 0.05],
        ),
        rotated(
            "J2",
            ColliderFrame::Joint(2),
            [0.1, 0.0, 0.0],
            [0.0, FRAC_PI_2, 0.0],
            [0.2, 0.05, 0.05],
        ),
        rotated(
            "J3",
            ColliderFrame::Joint(3),
            [0.0, 0.0, -0.05],
            [0.0; 3],
            [0.05, 0.05, 0.1],
        ),
        rotated(
            "J5",
            ColliderFrame::Joint(5),
            [0.0, 0.01, 0.0],
            [0.0, -FRAC_PI_2, 0.2],
            [0.03, 0.03, 0.03],
        ),
        rotated(
            "gripper",
            ColliderFrame::Tool,
            [0.0, 0.0, 0.02],
            [0.0; 3],
            [0.08, 0.02, 0.04],
        ),
    ];
    (robot, CollisionModel::with_all_candidates(colliders, 2))
}

#[test]
fn synthetic_robot_with_every_feature() {
    let (robot, model) = synthetic();
    check(&robot, &model, "synthetic", 7);
    // The name is escaped, not written raw.
    let text = gen::urdf(&robot, &model);
    assert!(text.contains("name=\"synthetic &lt;test&gt; &amp; &quot;arm&quot;\""));
    // Joint 4 has no box: placeholder inertial, and the comment saying so.
    assert!(text.contains("placeholder inertial"));
}

#[test]
fn rpy_rebuilds_rotations_near_gimbal_lock() {
    let mut rng = StdRng::seed_from_u64(11);
    for k in 0..2000 {
        let roll = rng.random_range(-PI..PI);
        let yaw = rng.random_range(-PI..PI);
        let pitch = match k % 4 {
            0 => FRAC_PI_2 - rng.random_range(0.0..1e-7),
            1 => -FRAC_PI_2 + rng.random_range(0.0..1e-7),
            2 => [FRAC_PI_2, -FRAC_PI_2][k % 8 / 4],
            _ => rng.random_range(-FRAC_PI_2..FRAC_PI_2),
        };
        // A product of rotations, as the generator meets them, not a clean Euler matrix.
        let r = Rotation3::from_euler_angles(0.3, -1.1, 0.7)
            * Rotation3::from_euler_angles(0.3, -1.1, 0.7).inverse()
            * Rotation3::from_euler_angles(roll, pitch, yaw);
        let [a, b, c] = rpy_from_rotation(&r);
        assert!((-FRAC_PI_2..=FRAC_PI_2).contains(&b));
        let e = (Rotation3::from_euler_angles(a, b, c).matrix() - r.matrix())
            .abs()
            .max();
        assert!(
            e < 1e-15,
            "rpy of {:?} rebuilds to {e:e}",
            (roll, pitch, yaw)
        );
    }
}
