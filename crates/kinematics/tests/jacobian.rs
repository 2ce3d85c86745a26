//! The geometric Jacobian against central finite differences, and the singularity measures.

mod common;
use armgym_kinematics::{fk, jacobian, singularity, Pose};
use common::*;
use nalgebra::{DMatrix, Vector3};

/// Angular velocity ω with R(q+h)·R(q−h)ᵀ ≈ exp([ω]·2h).
fn angular(plus: &Pose, minus: &Pose, h: f64) -> Vector3<f64> {
    // The skew part of a small rotation is its angle-axis vector to O(angle³); acos-based
    // angle extraction would lose half the digits.
    let d = (plus.rotation * minus.rotation.inverse()).into_inner();
    Vector3::new(
        d[(2, 1)] - d[(1, 2)],
        d[(0, 2)] - d[(2, 0)],
        d[(1, 0)] - d[(0, 1)],
    ) / (4.0 * h)
}

#[test]
fn jacobian_matches_central_differences_on_every_robot() {
    let mut rng = Lcg(21);
    let h = 1e-6;
    for name in ROBOTS {
        let r = robot(name);
        for _ in 0..300 {
            let q = rng.config(&r);
            let jac = jacobian(&r, &q).unwrap();
            for i in 0..r.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[i] += h;
                qm[i] -= h;
                let (tp, tm) = (fk(&r, &qp).unwrap(), fk(&r, &qm).unwrap());
                let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let w = angular(&tp, &tm, h);
                for k in 0..3 {
                    assert!(
                        (jac[(k, i)] - v[k]).abs() < 1e-8,
                        "{name} J[{k},{i}] {} vs {}",
                        jac[(k, i)],
                        v[k]
                    );
                    assert!(
                        (jac[(k + 3, i)] - w[k]).abs() < 1e-8,
                        "{name} J[{},{i}]",
                        k + 3
                    );
                }
            }
            for i in r.dof()..armgym_kinematics::MAX_JOINTS {
                assert!(jac.column(i).iter().all(|v| *v == 0.0));
            }
        }
    }
}

#[test]
fn singularity_measures_match_dense_svd_and_detect_wrist_singularity() {
    let mut rng = Lcg(23);
    for name in ROBOTS {
        let r = robot(name);
        for _ in 0..200 {
            let q = rng.config(&r);
            let jac = jacobian(&r, &q).unwrap();
            let dense = DMatrix::from_fn(6, r.dof(), |i, j| jac[(i, j)]);
            let sv = dense.clone().svd(false, false).singular_values;
            let s = singularity(&r, &jac);
            assert!((s.min_singular_value - sv.min()).abs() < 1e-12, "{name}");
            // Product of the dense SVD's singular values, and Yoshikawa's determinant form
            // where it is well conditioned.
            let m: f64 = sv.iter().product();
            // Each factor carries an absolute error of ~1e-16·σ_max, so compare relatively only
            // away from singularities.
            let tol = if sv.min() > 1e-5 { 1e-9 * m } else { 1e-12 };
            assert!(
                (s.manipulability - m).abs() < tol,
                "{name}: {} vs {m}",
                s.manipulability
            );
            let gram = if r.dof() >= 6 {
                &dense * dense.transpose()
            } else {
                dense.transpose() * &dense
            };
            let md = gram.determinant().max(0.0).sqrt();
            assert!(
                m < 1e-3 || (s.manipulability - md).abs() < 1e-8 * md,
                "{name}: {} vs {m}",
                s.manipulability
            );
        }
    }
    // UR3 with q5 = 0: axes 4 and 6 are parallel, a wrist singularity.
    let r = robot("ur3");
    let jac = jacobian(&r, &[0.3, -1.0, 1.2, -0.5, 0.0, 0.7]).unwrap();
    assert!(singularity(&r, &jac).min_singular_value < 1e-12);
    let jac = jacobian(&r, &[0.3, -1.0, 1.2, -0.5, 0.4, 0.7]).unwrap();
    assert!(singularity(&r, &jac).min_singular_value > 1e-3);
}

/// The fast singularity test agrees with thresholding the SVD's smallest singular value, on
/// random configurations of every robot and near-singular ones (wrist aligned).
#[test]
fn is_singular_agrees_with_the_svd() {
    use armgym_kinematics::{is_singular, random_configuration, singularity};
    use rand::{rngs::StdRng, SeedableRng};
    let mut rng = StdRng::seed_from_u64(7);
    for name in [
        "ur3",
        "irb120",
        "irb120_linear",
        "irb14000_left",
        "irb14000_right",
        "epson_ls3",
    ] {
        let robot = armgym_kinematics::load_robot(&common::robot_path(name)).unwrap();
        for k in 0..2000 {
            let mut q = random_configuration(&robot, &mut rng);
            if k % 4 == 0 && robot.dof() >= 6 {
                // Push the wrist towards alignment to get small singular values.
                let n = robot.dof();
                q[n - 2] *= 10f64.powi(-(k % 12));
            }
            let jac = armgym_kinematics::jacobian(&robot, &q).unwrap();
            let s = singularity(&robot, &jac).min_singular_value;
            for thr in [1e-10, 1e-6, 1e-3, 1e-2, 0.05, 0.2] {
                assert_eq!(
                    is_singular(&robot, &jac, thr),
                    s < thr,
                    "{name} q={q:?} sigma_min={s} thr={thr}"
                );
            }
        }
    }
}
