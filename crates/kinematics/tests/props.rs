//! Properties: no input, however bad, makes a public function panic or loop without bound.

mod common;
use armgym_kinematics::{
    fk, fk_dh, ik, jacobian, link_frames, parse_robot, pose_from_rpy, singularity, to_modified,
    IkMethod, IkOptions,
};
use common::*;
use proptest::prelude::*;
use std::path::Path;

fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0f64..10.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e-300),
    ]
}

fn method() -> impl Strategy<Value = IkMethod> {
    prop_oneof![
        Just(IkMethod::LevenbergMarquardt),
        Just(IkMethod::NewtonRaphson),
        Just(IkMethod::GaussNewton),
        Just(IkMethod::JacobianTranspose),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn kinematics_never_panics(robot_idx in 0usize..6, q in prop::collection::vec(any_value(), 0..9)) {
        let r = robot(ROBOTS[robot_idx]);
        let ok_len = q.len() == r.dof();
        prop_assert_eq!(fk(&r, &q).is_ok(), ok_len);
        prop_assert_eq!(fk_dh(&r, &q).is_ok(), ok_len);
        prop_assert_eq!(link_frames(&r, &q).is_ok(), ok_len);
        if let Ok(j) = jacobian(&r, &q) {
            let s = singularity(&r, &j);
            prop_assert!(s.min_singular_value.is_nan() || s.min_singular_value >= 0.0);
        }
    }

    #[test]
    fn ik_never_panics_and_stays_bounded(
        robot_idx in 0usize..6,
        m in method(),
        t in prop::array::uniform3(any_value()),
        rpy in prop::array::uniform3(any_value()),
        at_limit in any::<bool>(),
        waypoints in 1usize..4,
    ) {
        let r = robot(ROBOTS[robot_idx]);
        // Start at the edge of the limits or at home.
        let q0: Vec<f64> = if at_limit {
            r.joints().iter().map(|j| j.limits[1]).collect()
        } else {
            r.home("e1").unwrap().to_vec()
        };
        let target = pose_from_rpy(t, rpy);
        let opts = IkOptions { method: m, max_iterations: 20, waypoints, ..IkOptions::default() };
        let res = ik(&r, &target, &q0, &opts).unwrap();
        prop_assert!(res.iterations <= 20 * waypoints);
        prop_assert!(r.within_limits(&res.q));
        prop_assert_eq!(res.converged, res.status == armgym_kinematics::IkStatus::Converged);
    }

    #[test]
    fn parser_never_panics(text in "\\PC{0,400}") {
        let _ = parse_robot(&text, Path::new("fuzz.toml"));
    }

    #[test]
    fn parser_rejects_or_accepts_mutated_files_without_panic(
        robot_idx in 0usize..6,
        cut in 0usize..4000,
        insert in "[a-z =\\[\\]0-9.\"\\n-]{0,12}",
    ) {
        let text = std::fs::read_to_string(robot_path(ROBOTS[robot_idx])).unwrap();
        let mut cut = cut.min(text.len());
        while !text.is_char_boundary(cut) { cut -= 1; }
        let mutated = format!("{}{}{}", &text[..cut], insert, &text[cut..]);
        if let Ok(doc) = parse_robot(&mutated, Path::new("fuzz.toml")) {
            // Whatever loads is a valid robot the rest of the crate can use.
            let r = doc.robot;
            let q: Vec<f64> = r.joints().iter().map(|j| 0.5 * (j.limits[0] + j.limits[1])).collect();
            prop_assert!(fk(&r, &q).is_ok());
            let _ = to_modified(&r);
        }
    }
}
