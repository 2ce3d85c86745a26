//! One recorded episode as a view shows it: the joint values of every frame, the end-effector
//! trail, its B-spline smoothing, the target and how the episode ended.

use crate::ViewError;
use armgym_kinematics::{fk, Robot};
use armgym_trajectory::smoothing::smooth_path;
use serde::Serialize;

/// An episode (or a plain joint trajectory) to animate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewEpisode {
    /// Shown in the episode picker (`episode 3`, `Q.csv`).
    pub label: String,
    /// The joint values of every frame (after reset, then after every step), in the robot's
    /// units; the page computes the link poses from them and the DH table.
    pub joints: Vec<Vec<f64>>,
    /// The end-effector position of every frame (m): the trail. For a trained run's episode it
    /// is the environment's achieved goal; for a trajectory, armgym's FK of `joints`.
    pub path: Vec<[f64; 3]>,
    /// The path smoothed as `armgym predict` smooths it (cubic B-spline, 4 control points, 100
    /// samples, [`armgym_trajectory::smoothing`]); empty when the path has fewer than 2 points.
    pub smoothed: Vec<[f64; 3]>,
    /// The target (m), if the episode had one.
    pub target: Option<[f64; 3]>,
    /// Whether the episode succeeded, if it was an environment's.
    pub success: Option<bool>,
    /// Why it ended (`EndReason::name`), when the environment says.
    pub end_reason: Option<String>,
    /// Distance to the target at the last frame (m), if there was a target.
    pub final_distance: Option<f64>,
    /// Σ reward, if it was an environment's.
    pub reward: Option<f64>,
}

impl ViewEpisode {
    /// An episode from its frames and trail, smoothed with [`smoothed_path`]; no target and no
    /// outcome (set the public fields for those).
    pub fn new(label: &str, joints: Vec<Vec<f64>>, path: Vec<[f64; 3]>) -> ViewEpisode {
        let smoothed = smoothed_path(&path);
        ViewEpisode {
            label: label.to_string(),
            joints,
            path,
            smoothed,
            target: None,
            success: None,
            end_reason: None,
            final_distance: None,
            reward: None,
        }
    }

    /// A joint trajectory of `robot` (one configuration is a trajectory of one frame): the
    /// trail is armgym's FK of every frame.
    ///
    /// # Errors
    /// [`ViewError::JointCount`] for a frame of the wrong length, [`ViewError::NotFinite`] for
    /// a NaN or infinite value, [`ViewError::Shape`] without frames.
    pub fn trajectory(
        robot: &Robot,
        label: &str,
        joints: Vec<Vec<f64>>,
    ) -> Result<ViewEpisode, ViewError> {
        check_joints(robot, 0, label, &joints)?;
        let path = joints
            .iter()
            .map(|q| fk(robot, q).map(|p| p.translation.vector.into()))
            .collect::<Result<Vec<[f64; 3]>, _>>()
            .map_err(|e| ViewError::Shape {
                episode: 0,
                label: label.to_string(),
                reason: e.to_string(),
            })?;
        Ok(ViewEpisode::new(label, joints, path))
    }
}

/// The path's smoothing as `armgym predict` computes it ([`smooth_path`]'s 100 samples);
/// empty for a path of fewer than 2 points or with non-finite values (nothing to smooth).
pub fn smoothed_path(path: &[[f64; 3]]) -> Vec<[f64; 3]> {
    match smooth_path(path) {
        Ok(s) => s.samples.into_iter().map(|(_, p)| p).collect(),
        Err(_) => Vec::new(),
    }
}

/// Checks every frame of episode `episode`: at least one, each of the robot's length, all
/// finite.
pub(crate) fn check_joints(
    robot: &Robot,
    episode: usize,
    label: &str,
    joints: &[Vec<f64>],
) -> Result<(), ViewError> {
    if joints.is_empty() {
        return Err(ViewError::Shape {
            episode,
            label: label.to_string(),
            reason: "no frames".into(),
        });
    }
    for (frame, q) in joints.iter().enumerate() {
        if q.len() != robot.dof() {
            return Err(ViewError::JointCount {
                episode,
                label: label.to_string(),
                frame,
                robot: robot.name().to_string(),
                expected: robot.dof(),
                got: q.len(),
            });
        }
        if let Some(j) = q.iter().position(|v| !v.is_finite()) {
            return Err(ViewError::NotFinite {
                episode,
                label: label.to_string(),
                what: format!("frame {frame}, joint {}", j + 1),
            });
        }
    }
    Ok(())
}

/// Checks a whole episode: its frames ([`check_joints`]), one finite path point per frame,
/// finite smoothing and target.
pub(crate) fn check_episode(robot: &Robot, i: usize, e: &ViewEpisode) -> Result<(), ViewError> {
    check_joints(robot, i, &e.label, &e.joints)?;
    if e.path.len() != e.joints.len() {
        return Err(ViewError::Shape {
            episode: i,
            label: e.label.clone(),
            reason: format!(
                "{} path points for {} frames (one per frame expected)",
                e.path.len(),
                e.joints.len()
            ),
        });
    }
    let finite = |p: &[f64; 3]| p.iter().all(|v| v.is_finite());
    let bad = |what: String| ViewError::NotFinite {
        episode: i,
        label: e.label.clone(),
        what,
    };
    if let Some(k) = e.path.iter().position(|p| !finite(p)) {
        return Err(bad(format!("path point {k}")));
    }
    if let Some(k) = e.smoothed.iter().position(|p| !finite(p)) {
        return Err(bad(format!("smoothed point {k}")));
    }
    if e.target.is_some_and(|t| !finite(&t)) {
        return Err(bad("target".into()));
    }
    if e.final_distance.is_some_and(|d| !d.is_finite()) {
        return Err(bad("final distance".into()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{page, PageOptions, Scene};
    use armgym_collision::CollisionModel;
    use armgym_kinematics::load_robot;
    use std::path::Path;

    fn ur3() -> (Robot, CollisionModel) {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur3.toml");
        let robot = load_robot(&file).unwrap();
        let (_, model) = CollisionModel::load(&file).unwrap();
        (robot, model)
    }

    #[test]
    fn a_trajectorys_trail_is_armgyms_fk_and_its_smoothing_predicts() {
        let (robot, _) = ur3();
        let frames: Vec<Vec<f64>> = (0..8).map(|k| vec![0.1 * k as f64; 6]).collect();
        let e = ViewEpisode::trajectory(&robot, "t", frames.clone()).unwrap();
        for (q, p) in frames.iter().zip(&e.path) {
            let want: [f64; 3] = fk(&robot, q).unwrap().translation.vector.into();
            assert_eq!(*p, want);
        }
        let want: Vec<[f64; 3]> = smooth_path(&e.path)
            .unwrap()
            .samples
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        assert_eq!(e.smoothed, want);
        assert_eq!(e.smoothed.len(), 100);
        // One configuration: a one-point trail, nothing to smooth.
        let one = ViewEpisode::trajectory(&robot, "q", vec![vec![0.0; 6]]).unwrap();
        assert_eq!(one.path.len(), 1);
        assert!(one.smoothed.is_empty());
    }

    #[test]
    fn bad_episodes_are_named() {
        let (robot, model) = ur3();
        let e = ViewEpisode::trajectory(&robot, "csv", vec![vec![0.0; 6], vec![0.0; 5]]);
        assert_eq!(
            e.unwrap_err().to_string(),
            "episode 0 (csv), frame 1: 5 joint values, robot `Universal Robots UR3` has 6 joints"
        );
        let mut nan = vec![0.0; 6];
        nan[2] = f64::NAN;
        let e = ViewEpisode::trajectory(&robot, "csv", vec![nan]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "episode 0 (csv): frame 0, joint 3 is not finite"
        );
        assert!(matches!(
            ViewEpisode::trajectory(&robot, "csv", vec![]),
            Err(ViewError::Shape { .. })
        ));
        let scene = Scene::new(&robot, &model, None);
        let opts = PageOptions::titled("t");
        assert_eq!(page(&robot, &scene, &[], &opts), Err(ViewError::NoEpisodes));
        let good = ViewEpisode::trajectory(&robot, "a", vec![vec![0.0; 6]; 3]).unwrap();
        let mut short = good.clone();
        short.label = "b".into();
        short.path.pop();
        let e = page(&robot, &scene, &[good.clone(), short], &opts).unwrap_err();
        assert_eq!(
            e.to_string(),
            "episode 1 (b): 2 path points for 3 frames (one per frame expected)"
        );
        let mut bad_target = good.clone();
        bad_target.target = Some([0.0, f64::INFINITY, 0.0]);
        let e = page(&robot, &scene, &[bad_target], &opts).unwrap_err();
        assert_eq!(e.to_string(), "episode 0 (a): target is not finite");
        // A good page holds its data block, the three.js sources and the viewer.
        let html = page(&robot, &scene, &[good], &opts).unwrap();
        assert!(html.starts_with("<!doctype html>"));
        for id in ["armgym-data", "three-core", "three-module", "three-orbit"] {
            assert_eq!(html.matches(&format!("id=\"{id}\"")).count(), 1, "{id}");
        }
        assert!(html.contains(crate::three::LICENSE));
    }
}
