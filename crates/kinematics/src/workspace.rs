//! Monte Carlo sampling of configurations and of the reachable workspace (thesis 5.3.1).

use crate::{fk, JointVector, Robot};
use nalgebra::Point3;
use rand::Rng;

/// A configuration drawn uniformly within the joint limits (a joint with equal limits gets
/// that value).
pub fn random_configuration<R: Rng + ?Sized>(robot: &Robot, rng: &mut R) -> JointVector {
    let mut q = JointVector::zeros(robot.dof());
    for (v, j) in q.iter_mut().zip(robot.joints()) {
        let [lo, hi] = j.limits;
        *v = lo + (hi - lo) * rng.random::<f64>();
    }
    q
}

/// End-effector positions of `samples` uniformly drawn configurations.
pub fn sample_workspace<R: Rng + ?Sized>(
    robot: &Robot,
    samples: usize,
    rng: &mut R,
) -> Vec<Point3<f64>> {
    (0..samples)
        .filter_map(|_| {
            let q = random_configuration(robot, rng);
            fk(robot, &q)
                .ok()
                .map(|p| Point3::from(p.translation.vector))
        })
        .collect()
}
