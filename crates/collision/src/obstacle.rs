//! External obstacles: axis-aligned boxes and spheres in the world frame.

use crate::{obb_aabb_intersects, obb_ball_intersects, Aabb, CollisionError, PlacedBoxes};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// An axis-aligned box.
    Box(Aabb),
    /// A sphere (centre, radius); how it is checked depends on [`SphereMode`].
    Sphere {
        /// Centre [m].
        center: Vector3<f64>,
        /// Radius [m].
        radius: f64,
    },
}

impl Obstacle {
    /// The sphere's bounding box (the thesis's stand-in for it), or the box itself.
    pub fn aabb(&self) -> Aabb {
        match *self {
            Obstacle::Box(b) => b,
            Obstacle::Sphere { center, radius } => {
                Aabb::from_center_size(center, Vector3::repeat(2.0 * radius))
            }
        }
    }
}

/// How spheres are checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SphereMode {
    /// As their axis-aligned bounding box, as the thesis does (PyBullet's `getAABB`).
    #[default]
    Aabb,
    /// Exactly, as a ball.
    Ball,
}

/// A set of obstacles, the sphere mode and a collision margin.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Obstacles {
    /// The obstacles.
    pub items: Vec<Obstacle>,
    /// How spheres are checked.
    pub sphere_mode: SphereMode,
    /// Clearance added on every side of every obstacle [m] (≥ 0): boxes, and spheres checked
    /// as their AABB, grow by `margin` per side (still boxes, as PyBullet's `getAABB` of a
    /// convex mesh is its AABB plus the shape's collision margin); balls grow by `margin` in
    /// radius. 0: the bare geometry.
    pub margin: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstaclesFile {
    sphere_mode: Option<SphereMode>,
    margin: Option<f64>,
    #[serde(default)]
    obstacles: Vec<ObstacleSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "lowercase")]
enum ObstacleSpec {
    Box { center: [f64; 3], size: [f64; 3] },
    Sphere { center: [f64; 3], radius: f64 },
}

impl Obstacles {
    /// Parses an obstacle file:
    /// ```toml
    /// sphere_mode = "aabb"        # or "ball"; default "aabb" (the thesis)
    /// margin = 0.0                # clearance added on every side [m]; default 0
    /// [[obstacles]]
    /// kind = "sphere"
    /// center = [0.3, 0.0, 0.2]
    /// radius = 0.05
    /// [[obstacles]]
    /// kind = "box"
    /// center = [0.0, 0.4, 0.1]
    /// size = [0.1, 0.1, 0.2]        # full edge lengths
    /// ```
    ///
    /// # Errors
    /// [`CollisionError::Parse`] for invalid TOML or unknown keys; [`CollisionError::Invalid`]
    /// for non-finite values, negative sizes, radii or margin.
    pub fn parse(text: &str, file: &Path) -> Result<Obstacles, CollisionError> {
        let spec: ObstaclesFile = toml::from_str(text).map_err(|e| CollisionError::Parse {
            file: file.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let invalid = |key: String, expected: String| CollisionError::Invalid {
            file: file.to_path_buf(),
            key,
            expected,
        };
        let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        let margin = spec.margin.unwrap_or(0.0);
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(invalid(
                "margin".into(),
                format!("a finite margin >= 0 [m], got {margin}"),
            ));
        }
        let mut items = Vec::with_capacity(spec.obstacles.len());
        for (i, o) in spec.obstacles.iter().enumerate() {
            items.push(match o {
                ObstacleSpec::Box { center, size } => {
                    if !finite(center) {
                        return Err(invalid(
                            format!("obstacles[{i}].center"),
                            format!("three finite numbers [m], got {center:?}"),
                        ));
                    }
                    if !finite(size) || size.iter().any(|&s| s < 0.0) {
                        return Err(invalid(
                            format!("obstacles[{i}].size"),
                            format!("three finite edge lengths >= 0 [m], got {size:?}"),
                        ));
                    }
                    Obstacle::Box(Aabb::from_center_size(
                        Vector3::from(*center),
                        Vector3::from(*size),
                    ))
                }
                ObstacleSpec::Sphere { center, radius } => {
                    if !finite(center) {
                        return Err(invalid(
                            format!("obstacles[{i}].center"),
                            format!("three finite numbers [m], got {center:?}"),
                        ));
                    }
                    if !(radius.is_finite() && *radius >= 0.0) {
                        return Err(invalid(
                            format!("obstacles[{i}].radius"),
                            format!("a finite radius >= 0 [m], got {radius}"),
                        ));
                    }
                    Obstacle::Sphere {
                        center: Vector3::from(*center),
                        radius: *radius,
                    }
                }
            });
        }
        Ok(Obstacles {
            items,
            sphere_mode: spec.sphere_mode.unwrap_or_default(),
            margin,
        })
    }

    /// Reads and parses an obstacle file (see [`Obstacles::parse`]).
    ///
    /// # Errors
    /// [`CollisionError::Io`], or as [`Obstacles::parse`].
    pub fn load(path: &Path) -> Result<Obstacles, CollisionError> {
        let text = std::fs::read_to_string(path).map_err(|source| CollisionError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Obstacles::parse(&text, path)
    }

    /// The first (collider, obstacle) pair that overlaps, checking every placed box against
    /// every obstacle grown by [`Obstacles::margin`] (as the thesis does), or `None`.
    pub fn collides(&self, placed: &PlacedBoxes) -> Option<(usize, usize)> {
        let m = self.margin;
        for (k, o) in self.items.iter().enumerate() {
            for (i, b) in placed.boxes().iter().enumerate() {
                let hit = match (o, self.sphere_mode) {
                    (Obstacle::Sphere { center, radius }, SphereMode::Ball) => {
                        obb_ball_intersects(b, center, *radius + m)
                    }
                    _ => obb_aabb_intersects(b, &o.aabb().inflated(m)),
                };
                if hit {
                    return Some((i, k));
                }
            }
        }
        None
    }

    /// Whether the point `p` lies in (or on) an obstacle.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.distance(p) <= 0.0
    }

    /// Signed distance from `p` to the nearest obstacle surface [m], the obstacles grown by
    /// [`Obstacles::margin`]: positive outside, negative inside, `+∞` when there are no
    /// obstacles. Spheres count as their AABB in [`SphereMode::Aabb`] and as balls in
    /// [`SphereMode::Ball`], consistently with [`Obstacles::collides`].
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let m = self.margin;
        self.items
            .iter()
            .map(|o| match (o, self.sphere_mode) {
                (Obstacle::Sphere { center, radius }, SphereMode::Ball) => {
                    (p - center).norm() - (radius + m)
                }
                _ => o.aabb().inflated(m).signed_distance(p),
            })
            .fold(f64::INFINITY, f64::min)
    }
}
