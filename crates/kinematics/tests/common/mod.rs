//! Shared test helpers: robot files, thesis fixtures and comparisons.
#![allow(dead_code)]
// The text prints 1.5708 and 3.1415; the fixtures must keep those values, not π/2 and π.
#![allow(clippy::approx_constant)]

use armgym_kinematics::{load_robot, Convention, Joint, JointKind, Pose, PrismaticAxis, Robot};
use std::f64::consts::PI;
use std::path::PathBuf;

pub const ROBOTS: [&str; 6] = [
    "ur3",
    "irb120",
    "irb120_linear",
    "irb14000_left",
    "irb14000_right",
    "epson_ls3",
];

pub fn robot_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(format!("{name}.toml"))
}

pub fn robot(name: &str) -> Robot {
    load_robot(&robot_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Largest difference between two poses: translation [m] and rotation-matrix entries.
pub fn pose_diff(a: &Pose, b: &Pose) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).abs().max();
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    dt.max(dr)
}

/// Deterministic uniform configurations within the limits (xorshift, no rand dependency).
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn config(&mut self, robot: &Robot) -> Vec<f64> {
        robot
            .joints()
            .iter()
            .map(|j| j.limits[0] + (j.limits[1] - j.limits[0]) * self.next_f64())
            .collect()
    }
}

/// A DH row `(θ, a, d, α)` as written in the thesis.
pub type Row = (f64, f64, f64, f64);

/// Prismatic joints of a fixture: index, axis, direction, limits.
pub type Prismatic = Vec<(usize, PrismaticAxis, f64, [f64; 2])>;

/// A robot from rows with the given kinds, limits ±π for revolute joints.
pub fn table(
    name: &str,
    convention: Convention,
    rows: &[Row],
    prismatic: &[(usize, PrismaticAxis, f64, [f64; 2])],
    base: Pose,
) -> Robot {
    let joints = rows
        .iter()
        .enumerate()
        .map(|(i, &(theta, a, d, alpha))| {
            let mut j = Joint::revolute(theta, a, d, alpha, [-PI, PI]);
            if let Some(&(_, axis, dir, lim)) = prismatic.iter().find(|p| p.0 == i) {
                j.kind = JointKind::Prismatic;
                j.axis = axis;
                j.direction = dir;
                j.limits = lim;
            }
            j
        })
        .collect();
    Robot::new(name, convention, joints, base, Pose::identity()).unwrap()
}

const H: f64 = PI / 2.0;

/// The text's tables (SPEC.md §2, thesis Appendix A), standard then modified, with the
/// prismatic joints of each robot. Values as printed (1.5708, 3.1415).
pub fn text_tables() -> Vec<(&'static str, Vec<Row>, Vec<Row>, Prismatic)> {
    let irb_std = vec![
        (0.0, 0.0, 0.290, -1.5708),
        (-1.5708, -0.270, 0.0, 0.0),
        (0.0, 0.07, 0.0, -1.5708),
        (0.0, 0.0, 0.302, 1.5708),
        (0.0, 0.0, 0.0, -1.5708),
        (0.0, 0.0, 0.072, 0.0),
    ];
    let irb_mod = vec![
        (0.0, 0.0, 0.290, 0.0),
        (-1.5708, 0.0, 0.0, -1.5708),
        (0.0, -0.270, 0.0, 0.0),
        (0.0, 0.07, 0.302, -1.5708),
        (0.0, 0.0, 0.0, 1.5708),
        (0.0, 0.0, 0.072, -1.5708),
    ];
    let mut irbl_std = vec![(0.0, 0.0, 0.113, 0.0)];
    irbl_std.extend(irb_std.iter().copied());
    let mut irbl_mod = vec![(0.0, 0.0, 0.113, 0.0)];
    irbl_mod.extend(irb_mod.iter().copied());
    let yumi_std = vec![
        (0.0, -0.030, 0.1, -1.5708),
        (0.0, 0.030, 0.0, 1.5708),
        (0.0, 0.0405, 0.2515, -1.5708),
        (-1.5708, 0.0405, 0.0, -1.5708),
        (3.1415, 0.027, 0.265, -1.5708),
        (0.0, -0.027, 0.0, 1.5708),
        (0.0, 0.0, 0.036, 0.0),
    ];
    let yumi_mod = vec![
        (0.0, 0.0, 0.1, 0.0),
        (0.0, -0.030, 0.0, -1.5708),
        (0.0, 0.030, 0.2515, 1.5708),
        (-1.5708, 0.0405, 0.0, -1.5708),
        (3.1415, 0.0405, 0.265, -1.5708),
        (0.0, 0.027, 0.0, -1.5708),
        (0.0, -0.027, 0.036, 1.5708),
    ];
    vec![
        (
            "ur3",
            vec![
                (0.0, 0.0, 0.1519, 1.5708),
                (0.0, -0.24365, 0.0, 0.0),
                (0.0, -0.21325, 0.0, 0.0),
                (0.0, 0.0, 0.11235, 1.5708),
                (0.0, 0.0, 0.08535, -1.5708),
                (0.0, 0.0, 0.0819, 0.0),
            ],
            vec![
                (0.0, 0.0, 0.1519, 0.0),
                (0.0, 0.0, 0.0, 1.5708),
                (0.0, -0.24365, 0.0, 0.0),
                (0.0, -0.21325, 0.11235, 0.0),
                (0.0, 0.0, 0.08535, 1.5708),
                (0.0, 0.0, 0.0819, -1.5708),
            ],
            vec![],
        ),
        ("irb120", irb_std, irb_mod, vec![]),
        (
            "irb120_linear",
            irbl_std,
            irbl_mod,
            vec![(0, PrismaticAxis::X, -1.0, [0.0, 0.8])],
        ),
        ("irb14000", yumi_std, yumi_mod, vec![]),
        (
            "epson_ls3",
            vec![
                (0.0, 0.225, 0.1731, 0.0),
                (0.0, 0.175, 0.0499, 3.1415),
                (0.0, 0.0, 0.0, 0.0),
                (0.0, 0.0, 0.0785, 0.0),
            ],
            vec![
                (0.0, 0.0, 0.1731, 0.0),
                (0.0, 0.225, 0.0499, 0.0),
                (0.0, 0.175, 0.0, 3.1415),
                (0.0, 0.0, 0.0785, 0.0),
            ],
            vec![(2, PrismaticAxis::Z, 1.0, [0.0, 0.15])],
        ),
    ]
}

/// The modified tables of the thesis's code (THESIS_CODE.md §3), per shipped robot file,
/// with its prismatic joints translated to this schema's sign convention.
pub fn code_modified_tables() -> Vec<(&'static str, Vec<Row>, Prismatic)> {
    let irb = vec![
        (0.0, 0.0, 0.290, 0.0),
        (-H, 0.0, 0.0, -H),
        (0.0, 0.270, 0.0, 0.0),
        (0.0, 0.07, 0.302, -H),
        (0.0, 0.0, 0.0, H),
        (PI, 0.0, 0.072, -H),
    ];
    let mut irbl = vec![(0.0, 0.0, 0.113, 0.0)];
    irbl.extend(irb.iter().copied());
    let yumi = vec![
        (0.0, 0.0, 0.1, 0.0),
        (0.0, -0.030, 0.0, -H),
        (0.0, 0.030, 0.2515, H),
        (-H, 0.0405, 0.0, -H),
        (PI, 0.0405, 0.265, -H),
        (0.0, 0.027, 0.0, -H),
        (0.0, -0.027, 0.036, H),
    ];
    vec![
        (
            "ur3",
            vec![
                (0.0, 0.0, 0.1519, 0.0),
                (0.0, 0.0, 0.0, H),
                (0.0, -0.24365, 0.0, 0.0),
                (0.0, -0.21325, 0.11235, 0.0),
                (0.0, 0.0, 0.08535, H),
                (0.0, 0.0, 0.0819, -H),
            ],
            vec![],
        ),
        ("irb120", irb, vec![]),
        (
            "irb120_linear",
            irbl,
            vec![(0, PrismaticAxis::X, -1.0, [0.0, 0.8])],
        ),
        ("irb14000_left", yumi.clone(), vec![]),
        ("irb14000_right", yumi, vec![]),
        (
            "epson_ls3",
            vec![
                (0.0, 0.0, 0.1731, 0.0),
                (0.0, 0.225, 0.0499, 0.0),
                (0.0, 0.175, 0.0, PI),
                (0.0, 0.0, 0.0785, 0.0),
            ],
            vec![(2, PrismaticAxis::Z, 1.0, [0.0, 0.15])],
        ),
    ]
}
