//! Monte Carlo sampling of configurations and of the reachable workspace (thesis 5.3.1), and a
//! summary of the sampled positions: bounding box and voxel-occupancy volume (thesis Fig. 5.8).

use crate::{fk, JointVector, Robot};
use nalgebra::{Point3, Vector3};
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
///
/// The configurations are drawn one after the other with [`random_configuration`] and nothing
/// else is taken from `rng`, so point `i` is the position of the `i`-th configuration that
/// [`random_configuration`] draws from the same generator state.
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

/// Average number of samples per voxel of the bounding box that the automatic voxel edge of
/// [`WorkspaceEstimate::from_points`] aims at.
///
/// The box is larger than the workspace, so occupied voxels hold more than this on average.
/// Eight makes a voxel in a uniformly covered region empty with probability about
/// `e⁻⁸ ≈ 3·10⁻⁴`; sparsely reached regions (the outer shell of an arm's reach, where only
/// stretched configurations land) still get holes, which is why it is not smaller.
pub const AUTO_SAMPLES_PER_VOXEL: f64 = 8.0;

/// Largest number of voxels along one axis [`WorkspaceEstimate::with_voxel_edge`] accepts
/// (2³¹): a finer grid than that says more about floating-point rounding than about the
/// workspace.
pub const MAX_VOXELS_PER_AXIS: f64 = 2_147_483_648.0;

/// Why a [`WorkspaceEstimate`] could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WorkspaceError {
    /// No points were given.
    #[error("no points to estimate a workspace from")]
    NoPoints,
    /// A point has a NaN or infinite coordinate (FK of a finite configuration never gives one).
    #[error("point {index} is not finite: {point:?}")]
    NonFinite {
        /// Index of the first such point.
        index: usize,
        /// Its coordinates.
        point: [f64; 3],
    },
    /// The voxel edge given is not positive and finite, or so small that some axis of the
    /// bounding box would need more than [`MAX_VOXELS_PER_AXIS`] voxels.
    #[error(
        "voxel edge {edge} m: expected a positive finite length of at least 1/2^31 of the \
         largest bounding-box extent ({largest_extent} m)"
    )]
    VoxelEdge {
        /// The edge given [m].
        edge: f64,
        /// Largest extent of the points' bounding box [m].
        largest_extent: f64,
    },
}

/// Summary of a sampled reachable workspace: axis-aligned bounding box and a volume estimate
/// by voxel occupancy.
///
/// # Method
/// Space is cut into cube voxels of edge `h` on a grid anchored at [`bbox_min`](Self::bbox_min)
/// (the last voxel along each axis is closed, so points on the box's upper faces do not add a
/// layer). The volume is the number of voxels holding at least one point times `h³`.
///
/// # Bias
/// The estimate is biased both ways, and neither bias vanishes at a fixed `h`:
/// - *Too few samples* underestimates: voxels inside the workspace that no sample fell into
///   are missed. With `λ` samples expected in a voxel, it is empty with probability `e^(−λ)`;
///   uniform joint sampling covers a workspace very unevenly, so sparsely reached regions
///   (typically the outer shell of the reach) leave holes first.
/// - *Finite voxels* overestimate by roughly one voxel shell: a voxel straddling the boundary
///   counts whole, so about `S·h/2` is added for a workspace of surface area `S`
///   (relative error `≈ S·h/(2V)`, e.g. `3h/(2R)` for a ball of radius `R`).
///
/// Shrinking `h` trades the second bias for the first, so convergence needs `h → 0` and
/// `N·h³ → ∞` together. [`from_points`](Self::from_points) picks
/// `h` so that the bounding box holds [`AUTO_SAMPLES_PER_VOXEL`] samples per voxel on average,
/// i.e. `h ∝ N^(−1/3)`; comparing with [`with_voxel_edge`](Self::with_voxel_edge) at `2h` and
/// `h/2` shows how far a given estimate is from converged.
///
/// # Degenerate point sets
/// No input panics. Empty input and non-finite coordinates are [`WorkspaceError`]s. Axes along
/// which all points agree (a planar or linear workspace; "agree" means an extent at most
/// `10⁻⁹` of the largest one) are flat: they hold a single voxel, so a planar set of points
/// gets one voxel layer, `volume ≈ area·h` rather than 0 — the shell overestimate in its purest
/// form, recognisable from the zero-extent axis of the bounding box. The automatic edge is then
/// chosen from the non-flat axes only (`h = (area·k/N)^(1/2)` for a plane). When all points
/// coincide, the automatic edge is 0, one voxel is reported and the volume is 0.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceEstimate {
    /// Number of points the estimate was computed from.
    pub points: usize,
    /// Smallest coordinates over all points (world frame) [m].
    pub bbox_min: Point3<f64>,
    /// Largest coordinates over all points (world frame) [m].
    pub bbox_max: Point3<f64>,
    /// Voxel edge `h` [m].
    pub voxel_edge: f64,
    /// Number of voxels holding at least one point.
    pub occupied_voxels: usize,
    /// Volume estimate, `occupied_voxels · h³` [m³].
    pub volume: f64,
}

impl WorkspaceEstimate {
    /// Estimate with the automatic voxel edge: `h = (B·k/N)^(1/d)`, where `N` is the number of
    /// points, `k` = [`AUTO_SAMPLES_PER_VOXEL`], `d` the number of non-flat axes and `B` the
    /// product of their extents (the bounding box's volume when `d = 3`). See the type's
    /// documentation for the method, its bias and degenerate inputs.
    ///
    /// # Errors
    /// [`WorkspaceError::NoPoints`] for an empty slice, [`WorkspaceError::NonFinite`] for a
    /// point with a NaN or infinite coordinate.
    pub fn from_points(points: &[Point3<f64>]) -> Result<WorkspaceEstimate, WorkspaceError> {
        let (min, max) = bounding_box(points)?;
        let edge = auto_voxel_edge(&(max - min), points.len());
        Ok(occupancy(points, min, max, edge))
    }

    /// Estimate with a given voxel edge `h` [m]. See the type's documentation for the method,
    /// its bias and degenerate inputs.
    ///
    /// # Errors
    /// As [`from_points`](Self::from_points), and [`WorkspaceError::VoxelEdge`] when `h` is not
    /// positive and finite or smaller than the largest bounding-box extent divided by
    /// [`MAX_VOXELS_PER_AXIS`].
    pub fn with_voxel_edge(
        points: &[Point3<f64>],
        voxel_edge: f64,
    ) -> Result<WorkspaceEstimate, WorkspaceError> {
        let (min, max) = bounding_box(points)?;
        let largest_extent = (max - min).max();
        if !(voxel_edge.is_finite() && voxel_edge > 0.0)
            || largest_extent / voxel_edge > MAX_VOXELS_PER_AXIS
        {
            return Err(WorkspaceError::VoxelEdge {
                edge: voxel_edge,
                largest_extent,
            });
        }
        Ok(occupancy(points, min, max, voxel_edge))
    }

    /// Extent of the bounding box along x, y and z (`bbox_max − bbox_min`) [m].
    pub fn extent(&self) -> Vector3<f64> {
        self.bbox_max - self.bbox_min
    }

    /// Volume of the bounding box [m³], an upper bound of the true workspace volume.
    pub fn bbox_volume(&self) -> f64 {
        self.extent().product()
    }
}

/// Bounding box of finite points.
fn bounding_box(points: &[Point3<f64>]) -> Result<(Point3<f64>, Point3<f64>), WorkspaceError> {
    let first = points.first().ok_or(WorkspaceError::NoPoints)?;
    let (mut min, mut max) = (*first, *first);
    for (index, p) in points.iter().enumerate() {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(WorkspaceError::NonFinite {
                index,
                point: [p.x, p.y, p.z],
            });
        }
        min = min.inf(p);
        max = max.sup(p);
    }
    Ok((min, max))
}

/// Whether an axis of extent `e` is flat relative to the largest extent `largest`.
fn is_flat(e: f64, largest: f64) -> bool {
    e <= 1e-9 * largest
}

/// The automatic voxel edge for `n ≥ 1` points in a box of extents `extent` (0 when all
/// extents are 0).
fn auto_voxel_edge(extent: &Vector3<f64>, n: usize) -> f64 {
    let largest = extent.max();
    if largest <= 0.0 {
        return 0.0;
    }
    let (mut measure, mut dims) = (1.0, 0i32);
    for &e in extent.iter() {
        if !is_flat(e, largest) {
            measure *= e;
            dims += 1;
        }
    }
    // The largest axis is never flat, so dims ≥ 1 and the edge is positive and finite.
    let voxels = (n as f64 / AUTO_SAMPLES_PER_VOXEL).max(1.0);
    (measure / voxels).powf(1.0 / f64::from(dims))
}

/// Occupancy count on a grid of edge `edge` (0 only when all points coincide) anchored at
/// `min`.
fn occupancy(
    points: &[Point3<f64>],
    min: Point3<f64>,
    max: Point3<f64>,
    edge: f64,
) -> WorkspaceEstimate {
    let extent = max - min;
    let largest = extent.max();
    let occupied_voxels = if edge > 0.0 {
        // Voxels per axis: at least one, and flat axes exactly one. The callers bound
        // extent/edge by MAX_VOXELS_PER_AXIS (or by the point count), so this fits in u32.
        let cells: [u32; 3] = std::array::from_fn(|i| {
            if is_flat(extent[i], largest) {
                1
            } else {
                (extent[i] / edge).ceil().clamp(1.0, MAX_VOXELS_PER_AXIS) as u32
            }
        });
        let mut keys: Vec<[u32; 3]> = points
            .iter()
            .map(|p| {
                std::array::from_fn(|i| {
                    // Non-negative by construction; `as` saturates, the clamp closes the last
                    // voxel so that points on the upper faces stay in it.
                    let k = ((p[i] - min[i]) / edge).floor() as u32;
                    k.min(cells[i] - 1)
                })
            })
            .collect();
        keys.sort_unstable();
        keys.dedup();
        keys.len()
    } else {
        1
    };
    WorkspaceEstimate {
        points: points.len(),
        bbox_min: min,
        bbox_max: max,
        voxel_edge: edge,
        occupied_voxels,
        volume: occupied_voxels as f64 * edge.powi(3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
        Point3::new(x, y, z)
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        assert_eq!(
            WorkspaceEstimate::from_points(&[]),
            Err(WorkspaceError::NoPoints)
        );
        let bad = [p(0.0, 0.0, 0.0), p(f64::NAN, 0.0, 0.0)];
        assert!(matches!(
            WorkspaceEstimate::from_points(&bad),
            Err(WorkspaceError::NonFinite { index: 1, .. })
        ));
        // One point, or all points equal: edge 0, one voxel, volume 0.
        for pts in [vec![p(1.0, 2.0, 3.0)], vec![p(1.0, 2.0, 3.0); 5]] {
            let e = WorkspaceEstimate::from_points(&pts).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!((e.voxel_edge, e.occupied_voxels, e.volume), (0.0, 1, 0.0));
            assert_eq!(e.bbox_min, e.bbox_max);
        }
        // Bad fixed edges.
        let pts = [p(0.0, 0.0, 0.0), p(1.0, 1.0, 1.0)];
        for edge in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-12] {
            assert!(matches!(
                WorkspaceEstimate::with_voxel_edge(&pts, edge),
                Err(WorkspaceError::VoxelEdge { .. })
            ));
        }
        // A fixed edge on coincident points is fine: one voxel of that edge.
        let e = WorkspaceEstimate::with_voxel_edge(&[p(1.0, 1.0, 1.0)], 0.5)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((e.occupied_voxels, e.volume), (1, 0.125));
    }

    #[test]
    fn planar_points_fill_one_voxel_layer() {
        // A 1 × 2 grid of 101 × 201 points in the plane z = 0.3.
        let pts: Vec<_> = (0..=100)
            .flat_map(|i| (0..=200).map(move |j| p(i as f64 * 0.01, j as f64 * 0.01, 0.3)))
            .collect();
        let e = WorkspaceEstimate::with_voxel_edge(&pts, 0.1).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(e.occupied_voxels, 10 * 20);
        assert!((e.volume - 2.0 * 0.1).abs() < 1e-12);
        assert_eq!(e.extent().z, 0.0);
        let auto = WorkspaceEstimate::from_points(&pts).unwrap_or_else(|e| panic!("{e}"));
        let expected = (2.0 * AUTO_SAMPLES_PER_VOXEL / pts.len() as f64).sqrt();
        assert!((auto.voxel_edge - expected).abs() < 1e-12 * expected);
        assert!(auto.volume > 0.0 && auto.volume.is_finite());
    }

    #[test]
    fn points_on_upper_faces_stay_in_the_last_voxel() {
        let pts = [p(0.0, 0.0, 0.0), p(1.0, 1.0, 1.0)];
        let e = WorkspaceEstimate::with_voxel_edge(&pts, 0.5).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(e.occupied_voxels, 2);
        assert_eq!(e.volume, 0.25);
    }
}
