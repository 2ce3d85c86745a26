//! Distances to polylines.

use nalgebra::Vector3;

/// Distance from `p` to the polyline through `path`: the least distance to any of its segments
/// (each point of a segment, end points included), or to the point itself for a one-point
/// path. A segment of two equal points is that point. An empty path gives infinity;
/// non-finite coordinates propagate (NaN).
pub fn distance_to_polyline(p: &[f64; 3], path: &[[f64; 3]]) -> f64 {
    let p = Vector3::from(*p);
    if path.len() == 1 {
        return (p - Vector3::from(path[0])).norm();
    }
    path.windows(2)
        .map(|w| {
            let (a, b) = (Vector3::from(w[0]), Vector3::from(w[1]));
            let ab = b - a;
            let len2 = ab.norm_squared();
            let t = if len2 > 0.0 {
                ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p - (a + ab * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perpendicular_foot_end_points_and_corners() {
        // An L: (0,0,0) → (1,0,0) → (1,1,0).
        let l = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        // Above the first leg: the perpendicular distance, including the z offset.
        let d = distance_to_polyline(&[0.5, -0.3, 0.4], &l);
        assert!((d - 0.5).abs() < 1e-15, "{d}");
        // Beyond the start: the distance to the end point (3-4-5 triangle).
        let d = distance_to_polyline(&[-0.3, -0.4, 0.0], &l);
        assert!((d - 0.5).abs() < 1e-15, "{d}");
        // Inside the corner: the nearer leg wins.
        let d = distance_to_polyline(&[0.8, 0.1, 0.0], &l);
        assert!((d - 0.1).abs() < 1e-15, "{d}");
        // On the path.
        assert_eq!(distance_to_polyline(&[1.0, 0.25, 0.0], &l), 0.0);
    }

    #[test]
    fn degenerate_paths() {
        let p = [1.0, 2.0, 2.0];
        assert_eq!(distance_to_polyline(&p, &[[0.0; 3]]), 3.0);
        assert_eq!(distance_to_polyline(&p, &[[0.0; 3], [0.0; 3]]), 3.0);
        assert_eq!(distance_to_polyline(&p, &[]), f64::INFINITY);
        assert!(distance_to_polyline(&[f64::NAN, 0.0, 0.0], &[[0.0; 3]]).is_nan());
    }
}
