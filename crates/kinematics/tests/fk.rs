//! Forward kinematics against independent reference poses and against the plain DH product.

mod common;
use armgym_kinematics::{
    fk, fk_dh, link_frames, modified_matrix, quaternion_wxyz, to_modified, Pose, Robot,
};
use common::*;
use nalgebra::{Matrix4, Quaternion, Rotation3, Translation3, UnitQuaternion};

fn reference(file: &str) -> Vec<(Vec<f64>, Pose)> {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let n = header
        .iter()
        .filter(|h| h.starts_with('q') && h[1..].parse::<usize>().is_ok())
        .count();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let q = v[..n].to_vec();
            let t = Translation3::new(v[n], v[n + 1], v[n + 2]);
            let quat = UnitQuaternion::from_quaternion(Quaternion::new(
                v[n + 3],
                v[n + 4],
                v[n + 5],
                v[n + 6],
            ));
            (q, Pose::from_parts(t, quat.to_rotation_matrix()))
        })
        .collect()
}

fn check_reference(r: &Robot, name: &str, file: &str) {
    let rows = reference(file);
    assert_eq!(rows.len(), 1000);
    for (q, want) in rows {
        for got in [
            fk(r, &q).unwrap(),
            fk_dh(r, &q).unwrap(),
            *link_frames(r, &q).unwrap().ee(),
        ] {
            let d = pose_diff(&got, &want);
            assert!(
                d <= 1e-12,
                "{name} q={q:?}: differs from Robotics Toolbox by {d:e}"
            );
        }
    }
}

#[test]
fn ur3_matches_robotics_toolbox() {
    // The reference uses the text's table as printed (α = ±1.5708), so build it from that;
    // the shipped file has α = ±π/2 exactly and differs by ~1e-6 m.
    let (_, rows, _, _) = text_tables().into_iter().find(|t| t.0 == "ur3").unwrap();
    let r = table(
        "ur3",
        armgym_kinematics::Convention::Standard,
        &rows,
        &[],
        Pose::identity(),
    );
    check_reference(&r, "ur3", "ur3_fk.csv");
}

#[test]
fn irb120_matches_robotics_toolbox() {
    // The shipped file itself (the code's table), with the base set to identity.
    let r = robot("irb120").with_base(Pose::identity()).unwrap();
    check_reference(&r, "irb120", "irb120_fk.csv");
}

#[test]
fn fast_path_equals_dh_product_on_every_robot() {
    let mut rng = Lcg(3);
    for name in ROBOTS {
        let r = robot(name);
        for _ in 0..2000 {
            // Also outside the limits: FK must not care.
            let q: Vec<f64> = rng.config(&r).iter().map(|v| v * 1.7).collect();
            let slow = fk_dh(&r, &q).unwrap();
            assert!(pose_diff(&fk(&r, &q).unwrap(), &slow) < 1e-14, "{name}");
            assert!(
                pose_diff(link_frames(&r, &q).unwrap().ee(), &slow) < 1e-14,
                "{name}"
            );
        }
    }
}

/// Link frame i must be the modified-DH frame of joint i: base · Π_{k≤i} A_k^mod.
#[test]
fn link_frames_are_the_modified_dh_frames() {
    let mut rng = Lcg(5);
    for name in ROBOTS {
        let r = robot(name);
        let m = to_modified(&r).unwrap();
        for _ in 0..500 {
            let q = rng.config(&r);
            let frames = link_frames(&r, &q).unwrap();
            let mut t: Matrix4<f64> = r.base().to_homogeneous();
            for (i, (j, &qi)) in m.joints().iter().zip(&q).enumerate() {
                let (th, a, d, al) = j.effective(qi);
                t *= modified_matrix(th, a, d, al);
                let want = Pose::from_parts(
                    Translation3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
                    Rotation3::from_matrix_unchecked(t.fixed_view::<3, 3>(0, 0).into_owned()),
                );
                let diff = pose_diff(&frames.links()[i], &want);
                assert!(diff < 1e-14, "{name} frame {i}: {diff:e}");
            }
        }
    }
}

#[test]
fn quaternion_has_nonnegative_w_and_matches_rotation() {
    let r = robot("ur3");
    let mut rng = Lcg(9);
    for _ in 0..1000 {
        let p = fk(&r, &rng.config(&r)).unwrap();
        let [w, x, y, z] = quaternion_wxyz(&p);
        assert!(w >= 0.0);
        assert!(((w * w + x * x + y * y + z * z) - 1.0).abs() < 1e-14);
        let back =
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix();
        assert!((back.matrix() - p.rotation.matrix()).abs().max() < 1e-14);
    }
}

#[test]
fn wrong_length_is_an_error_not_a_panic() {
    let r: Robot = robot("ur3");
    assert!(fk(&r, &[0.0; 5]).is_err());
    assert!(link_frames(&r, &[0.0; 7]).is_err());
    assert!(fk_dh(&r, &[]).is_err());
}

#[test]
fn epson_closed_form() {
    // THESIS_CODE.md §3.6: before the base, x = 0.225 c1 + 0.175 c12, y = 0.225 s1 + 0.175 s12,
    // z = 0.1445 − d3.
    let r = robot("epson_ls3").with_base(Pose::identity()).unwrap();
    let mut rng = Lcg(11);
    for _ in 0..1000 {
        let q = rng.config(&r);
        let p = fk(&r, &q).unwrap().translation.vector;
        let x = 0.225 * q[0].cos() + 0.175 * (q[0] + q[1]).cos();
        let y = 0.225 * q[0].sin() + 0.175 * (q[0] + q[1]).sin();
        let z = 0.1445 - q[2];
        assert!((p.x - x).abs() < 1e-15 && (p.y - y).abs() < 1e-15 && (p.z - z).abs() < 1e-15);
    }
}
