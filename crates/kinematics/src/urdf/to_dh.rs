//! A URDF chain as a modified-DH table with base and tool frames, exactly.
//!
//! Each joint's frame is first turned so that its axis is z (`R_i`, exact for axes along ±x,
//! ±y, ±z), which writes the chain as `C_1·Z(q_1)·C_2·Z(q_2) ⋯ C_n·Z(q_n)·T` with `Z` a
//! rotation about or a translation along z and `C_i` constant. Every `C_i` (i ≥ 2) is then
//! split as `Rz(φ)·Tz(δ) · Rx(α)·Tx(a) · Rz(θ)·Tz(d)`: the first two factors commute with
//! `Z(q_{i−1})` and join the previous row's θ and d, the rest is modified-DH row i
//! (SPEC Eq. 3.17). `C_1` becomes the base frame and row 1's d; `T` the tool.

use super::{chain_fk, UrdfChain, UrdfProblem};
use crate::dh::{rot_x, rot_z};
use crate::{fk, Convention, Joint, Pose, PrismaticAxis, Robot};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use rand::{rngs::StdRng, Rng, SeedableRng};
use std::f64::consts::{FRAC_PI_2, PI};

/// Largest difference the import accepts between the DH robot's FK and the URDF's, in metres
/// for positions and in rotation-matrix entries: joints that cannot be written within it are
/// errors, not approximations.
pub const IMPORT_TOLERANCE: f64 = 1e-12;

/// Seeded random configurations (within the limits) the conversion is checked on.
const CHECK_CONFIGURATIONS: usize = 64;

/// A rotation taking z to `axis` (unit), and the joint direction: `-1` when the axis's largest
/// component is negative, so that frames turn towards positive axes. Exact (entries 0 and ±1)
/// for axes along x, y or z.
fn align(axis: &Vector3<f64>) -> (Rotation3<f64>, f64) {
    let big = axis.iamax();
    let (u, direction) = if axis[big] < 0.0 {
        (-axis, -1.0)
    } else {
        (*axis, 1.0)
    };
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let x = (helper - u * u.dot(&helper)).normalize();
    let y = u.cross(&x);
    (
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, u])),
        direction,
    )
}

/// `v` wrapped into (−π, π].
fn wrap(v: f64) -> f64 {
    let w = v.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// Values below this are written as 0: far under [`IMPORT_TOLERANCE`], they are rounding
/// residue of the frame products, and zeros keep the table readable.
const SNAP: f64 = 1e-15;

fn snap(v: f64) -> f64 {
    if v.abs() < SNAP {
        0.0
    } else {
        v
    }
}

/// `C = Rz(φ)·Tz(δ)·Rx(α)·Tx(a)·Rz(θ)·Tz(d)`.
struct Split {
    phi: f64,
    delta: f64,
    alpha: f64,
    a: f64,
    theta: f64,
    d: f64,
}

/// Splits `c`; `lever` bounds the distance from this joint to the end-effector, which a
/// rotation error multiplies. Errors (with the reason) when neither the exact split nor the
/// parallel-axes one is within [`IMPORT_TOLERANCE`].
fn split(c: &Pose, lever: f64) -> Result<Split, String> {
    let r = c.rotation.matrix();
    let t = c.translation.vector;
    let z = r.column(2);
    let s = z.x.hypot(z.y);
    // Parallel form: α ∈ {0, π}, the x axis towards the next axis, d = 0. Its rotation is off
    // by the angle s between the axes.
    let parallel_error = s * lever.max(1.0);
    let parallel = || {
        let mut phi = if t.x.hypot(t.y) > 0.0 {
            t.y.atan2(t.x)
        } else {
            0.0
        };
        if phi.abs() > FRAC_PI_2 {
            phi = wrap(phi + PI);
        }
        let alpha = if z.z > 0.0 { 0.0 } else { PI };
        (phi, alpha)
    };
    // Exact form: x along the common normal z × z'.
    let skew = if s > 0.0 {
        let mut phi = z.x.atan2(-z.y);
        let mut alpha = s.atan2(z.z);
        if phi.abs() > FRAC_PI_2 {
            phi = wrap(phi + PI);
            alpha = -alpha;
        }
        let tp = rot_z(-phi).rotation * t;
        let d = -tp.y / alpha.sin();
        let delta = tp.z - d * alpha.cos();
        let error = 8.0 * f64::EPSILON * (tp.x.abs() + d.abs() + delta.abs() + lever);
        Some((phi, alpha, tp.x, d, delta, error))
    } else {
        None
    };
    let (phi, alpha, a, d, delta) = match skew {
        Some((phi, alpha, a, d, delta, error)) if error <= parallel_error => {
            if error > IMPORT_TOLERANCE {
                return Err(format!(
                    "its axis is {s:e} rad from parallel to the previous joint's, so their \
                     common normal lies {:.3e} m away and the row would be off by about \
                     {error:.1e} (tolerance {:e})",
                    d.abs().max(delta.abs()),
                    IMPORT_TOLERANCE
                ));
            }
            (phi, alpha, a, d, delta)
        }
        _ => {
            if parallel_error > IMPORT_TOLERANCE {
                return Err(format!(
                    "its axis is {s:e} rad from parallel to the previous joint's: too far to \
                     treat as parallel (error {parallel_error:.1e}), too close for the common \
                     normal to be computed exactly (tolerance {:e})",
                    IMPORT_TOLERANCE
                ));
            }
            let (phi, alpha) = parallel();
            let tp = rot_z(-phi).rotation * t;
            (phi, alpha, tp.x, 0.0, tp.z)
        }
    };
    let m = rot_x(-alpha).rotation * rot_z(-phi).rotation * c.rotation;
    let theta = m[(1, 0)].atan2(m[(0, 0)]);
    Ok(Split {
        phi,
        delta,
        alpha,
        a,
        theta,
        d,
    })
}

/// Largest difference between two poses: translation distance and rotation-matrix entries.
fn pose_distance(a: &Pose, b: &Pose) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    dt.max(dr)
}

/// The chain as a robot named `name`: modified DH, one row per joint, the URDF's limits,
/// direction −1 where an axis points along a negative coordinate axis, base and tool frames
/// as needed. Returns it with the largest FK difference to [`chain_fk`] found on 64 seeded
/// random configurations within the limits, the zero configuration and the limits' corners
/// along each joint.
///
/// # Errors
/// [`UrdfProblem::NotDh`] naming the joint whose axis is too close to parallel to the
/// previous one's (but not parallel) for an exact row, or (naming the tip link) when the FK
/// check finds a difference above [`IMPORT_TOLERANCE`]; [`UrdfProblem::Model`] when the
/// robot cannot be built (it names the key).
pub fn chain_to_robot(chain: &UrdfChain, name: &str) -> Result<(Robot, f64), UrdfProblem> {
    let n = chain.joints.len();
    let aligned: Vec<(Rotation3<f64>, f64)> = chain.joints.iter().map(|j| align(&j.axis)).collect();
    let frame = |r: &Rotation3<f64>| Pose::from_parts(Translation3::identity(), *r);
    // C_1 = origin_1·R_1, C_i = R_{i−1}ᵀ·origin_i·R_i, T = R_nᵀ·tip.
    let mut c: Vec<Pose> = Vec::with_capacity(n);
    for (i, j) in chain.joints.iter().enumerate() {
        let before = if i == 0 {
            Pose::identity()
        } else {
            frame(&aligned[i - 1].0.inverse())
        };
        c.push(before * j.origin * frame(&aligned[i].0));
    }
    let tool = frame(&aligned[n - 1].0.inverse()) * chain.tip_pose;
    // lever[i]: sum of the offsets after C_i, a bound on the distance to the end-effector.
    let mut lever = vec![0.0; n];
    let mut acc = tool.translation.vector.norm();
    for i in (0..n).rev() {
        lever[i] = acc;
        acc += c[i].translation.vector.norm();
    }

    // Row i: (θ_i, a_{i−1}, d_i, α_{i−1}).
    let mut rows = vec![[0.0f64; 4]; n];
    let z1 = c[0].rotation * Vector3::z();
    let d1 = c[0].translation.vector.dot(&z1);
    let base = Pose::from_parts(
        Translation3::from(c[0].translation.vector - z1 * d1),
        c[0].rotation,
    );
    rows[0][2] = d1;
    for i in 1..n {
        let s = split(&c[i], lever[i]).map_err(|why| UrdfProblem::NotDh {
            joint: chain.joints[i].name.clone(),
            why,
        })?;
        rows[i - 1][0] += s.phi;
        rows[i - 1][2] += s.delta;
        rows[i] = [s.theta, s.a, s.d, s.alpha];
    }
    let joints: Vec<Joint> = chain
        .joints
        .iter()
        .zip(&rows)
        .zip(&aligned)
        .map(|((cj, row), (_, direction))| Joint {
            kind: cj.kind,
            theta: snap(wrap(row[0])),
            a: snap(row[1]),
            d: snap(row[2]),
            alpha: snap(wrap(row[3])),
            limits: cj.limits,
            direction: *direction,
            axis: PrismaticAxis::Z,
        })
        .collect();
    let robot = Robot::new(name, Convention::Modified, joints, base, tool)
        .map_err(|e| UrdfProblem::Model(e.to_string()))?;

    let mut worst = 0.0f64;
    let mut check = |q: &[f64]| -> Result<(), UrdfProblem> {
        let ours = fk(&robot, q).map_err(|e| UrdfProblem::Model(e.to_string()))?;
        worst = worst.max(pose_distance(&ours, &chain_fk(chain, q)));
        Ok(())
    };
    check(&vec![0.0; n])?;
    for i in 0..n {
        for &v in &chain.joints[i].limits {
            let mut q = vec![0.0; n];
            q[i] = v;
            check(&q)?;
        }
    }
    let mut rng = StdRng::seed_from_u64(0);
    for _ in 0..CHECK_CONFIGURATIONS {
        let q: Vec<f64> = chain
            .joints
            .iter()
            .map(|j| rng.random_range(j.limits[0]..=j.limits[1]))
            .collect();
        check(&q)?;
    }
    if worst > IMPORT_TOLERANCE {
        return Err(UrdfProblem::NotDh {
            joint: chain
                .joints
                .last()
                .map(|j| j.name.clone())
                .unwrap_or_default(),
            why: format!(
                "the DH table's FK differs from the URDF's by {worst:.1e} (tolerance {:e})",
                IMPORT_TOLERANCE
            ),
        });
    }
    Ok((robot, worst))
}
