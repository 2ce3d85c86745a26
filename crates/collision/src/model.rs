//! A robot's collision model: its colliders, the pairs checked for self-collision, and how the
//! model is read from (or generated for) a robot file.

use crate::generate::generate_colliders;
use crate::{Collider, ColliderFrame, CollisionError, MAX_COLLIDERS};
use armgym_kinematics::{pose_from_rpy, Robot, RobotDocument};
use nalgebra::Vector3;
use serde::Deserialize;
use std::path::Path;

/// Top-level keys of a robot file that this crate reads.
pub const COLLISION_KEYS: &[&str] = &["colliders", "collision"];

/// Pairs `(i, j)` with `j − i ≤` this are never checked (neighbours and second neighbours in
/// the collider list), as in the thesis (`Collider.Offset = 2`).
pub const DEFAULT_OFFSET: usize = 2;

/// Edge length [m] of the boxes generated around link segments when a robot file has no
/// `[[colliders]]`.
pub const DEFAULT_THICKNESS: f64 = 0.05;

/// Where the colliders came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColliderSource {
    /// The robot file's `[[colliders]]`.
    File,
    /// Generated from the DH geometry with this thickness [m].
    Generated {
        /// Box thickness around each segment.
        thickness: f64,
    },
}

/// Where the self-collision pair list came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairSource {
    /// The robot file's `[collision] pairs` (a reduced list).
    Stored,
    /// Every pair `(i, j)` with `j − i > offset`: no reduced list is stored.
    AllCandidates,
}

/// A robot's colliders, in list order (pair indices refer to it), and the self-collision pairs.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionModel {
    /// The boxes; at most [`MAX_COLLIDERS`].
    pub colliders: Vec<Collider>,
    /// Pairs checked for self-collision, each `[i, j]` with `i < j`.
    pub pairs: Vec<[u16; 2]>,
    /// Neighbour exclusion: pairs with `j − i ≤ offset` are never candidates.
    pub offset: usize,
    /// Where the colliders came from.
    pub collider_source: ColliderSource,
    /// Where the pairs came from.
    pub pair_source: PairSource,
}

#[derive(Deserialize)]
struct Sections {
    colliders: Option<Vec<ColliderSpec>>,
    collision: Option<CollisionSpec>,
    #[serde(flatten)]
    _rest: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ColliderSpec {
    name: String,
    frame: toml::Value,
    center: [f64; 3],
    size: [f64; 3],
    rpy: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CollisionSpec {
    offset: Option<usize>,
    pairs: Option<Vec<[i64; 2]>>,
    thickness: Option<f64>,
    source: Option<String>,
}

impl CollisionModel {
    /// The model of a parsed robot file: its `[[colliders]]` (or generated ones, see
    /// [`generate_colliders`], when there are none) and its `[collision]` section
    /// (`offset`, `pairs`, `thickness`, `source`; all optional).
    ///
    /// # Errors
    /// [`CollisionError::Parse`] for unknown or mistyped keys (with line and column);
    /// [`CollisionError::Invalid`] naming the key for a bad frame, a negative or non-finite
    /// size, a pair out of range or within the offset; [`CollisionError::TooManyColliders`].
    pub fn from_document(doc: &RobotDocument) -> Result<CollisionModel, CollisionError> {
        Self::parse(doc.text(), &doc.file, &doc.robot)
    }

    /// Reads a robot file and returns the robot and its collision model, rejecting any
    /// top-level key that neither the kinematics nor this crate knows.
    ///
    /// # Errors
    /// As [`armgym_kinematics::RobotDocument::load`] and [`CollisionModel::from_document`].
    pub fn load(path: &Path) -> Result<(Robot, CollisionModel), CollisionError> {
        let doc = RobotDocument::load(path)?;
        let model = Self::from_document(&doc)?;
        // `tasks` belongs to the environments (armgym-env), which validate it themselves.
        const ALSO: &[&str] = &["colliders", "collision", "tasks"];
        doc.deny_rest(ALSO)?;
        Ok((doc.robot, model))
    }

    /// Parses the collision sections of robot-file text (`file` only names it in messages).
    ///
    /// # Errors
    /// As [`CollisionModel::from_document`].
    pub fn parse(text: &str, file: &Path, robot: &Robot) -> Result<CollisionModel, CollisionError> {
        let sections: Sections = toml::from_str(text).map_err(|e| CollisionError::Parse {
            file: file.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let invalid = |key: String, expected: String| CollisionError::Invalid {
            file: file.to_path_buf(),
            key,
            expected,
        };
        let spec = sections.collision.unwrap_or(CollisionSpec {
            offset: None,
            pairs: None,
            thickness: None,
            source: None,
        });
        let _ = spec.source;
        let offset = spec.offset.unwrap_or(DEFAULT_OFFSET);
        let (colliders, collider_source) = match sections.colliders {
            Some(list) if !list.is_empty() => {
                if spec.thickness.is_some() {
                    return Err(invalid(
                        "collision.thickness".into(),
                        "no thickness when [[colliders]] are given (it sizes generated boxes)"
                            .into(),
                    ));
                }
                let mut out = Vec::with_capacity(list.len());
                for (i, c) in list.iter().enumerate() {
                    out.push(collider_of_spec(c, i, robot, &invalid)?);
                }
                (out, ColliderSource::File)
            }
            _ => {
                let thickness = spec.thickness.unwrap_or(DEFAULT_THICKNESS);
                if !(thickness.is_finite() && thickness > 0.0) {
                    return Err(invalid(
                        "collision.thickness".into(),
                        format!("a finite thickness > 0 [m], got {thickness}"),
                    ));
                }
                (
                    generate_colliders(robot, thickness),
                    ColliderSource::Generated { thickness },
                )
            }
        };
        if colliders.len() > MAX_COLLIDERS {
            return Err(CollisionError::TooManyColliders {
                file: file.to_path_buf(),
                count: colliders.len(),
                max: MAX_COLLIDERS,
            });
        }
        let n = colliders.len();
        let (pairs, pair_source) = match spec.pairs {
            Some(list) => {
                let mut pairs = Vec::with_capacity(list.len());
                for (k, [i, j]) in list.into_iter().enumerate() {
                    let ok = i >= 0 && j >= 0 && (i as usize) < n && (j as usize) < n && i != j;
                    if !ok {
                        return Err(invalid(
                            format!("collision.pairs[{k}]"),
                            format!(
                                "two different collider indices in 0..{n} (0-based, in \
                                 [[colliders]] order), got [{i}, {j}]"
                            ),
                        ));
                    }
                    let (a, b) = (i.min(j) as usize, i.max(j) as usize);
                    if b - a <= offset {
                        return Err(invalid(
                            format!("collision.pairs[{k}]"),
                            format!(
                                "a pair with j - i > offset = {offset} (closer colliders are \
                                 neighbours and never checked), got [{i}, {j}]"
                            ),
                        ));
                    }
                    pairs.push([a as u16, b as u16]);
                }
                (pairs, PairSource::Stored)
            }
            None => (candidate_pairs(n, offset), PairSource::AllCandidates),
        };
        Ok(CollisionModel {
            colliders,
            pairs,
            offset,
            collider_source,
            pair_source,
        })
    }

    /// A model from colliders, with every candidate pair (`j − i > offset`).
    pub fn with_all_candidates(colliders: Vec<Collider>, offset: usize) -> CollisionModel {
        let pairs = candidate_pairs(colliders.len(), offset);
        CollisionModel {
            colliders,
            pairs,
            offset,
            collider_source: ColliderSource::File,
            pair_source: PairSource::AllCandidates,
        }
    }

    /// Number of colliders.
    pub fn len(&self) -> usize {
        self.colliders.len()
    }

    /// Whether there are no colliders.
    pub fn is_empty(&self) -> bool {
        self.colliders.is_empty()
    }

    /// C(n, 2): every pair of colliders, the thesis's "before" count of Table 5.2.
    pub fn all_pair_count(&self) -> usize {
        let n = self.colliders.len();
        n * n.saturating_sub(1) / 2
    }

    /// Every pair `(i, j)` with `j − i > offset`, the candidates of the reduction.
    pub fn candidate_pairs(&self) -> Vec<[u16; 2]> {
        candidate_pairs(self.colliders.len(), self.offset)
    }

    /// Colliders fixed in the world or to the base (the thesis's "base colliders").
    pub fn fixed_count(&self) -> usize {
        self.colliders.iter().filter(|c| !c.frame.moves()).count()
    }
}

/// Every pair `(i, j)`, `i < j < n`, with `j − i > offset`, sorted.
pub fn candidate_pairs(n: usize, offset: usize) -> Vec<[u16; 2]> {
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + offset + 1..n {
            out.push([i as u16, j as u16]);
        }
    }
    out
}

fn collider_of_spec(
    c: &ColliderSpec,
    i: usize,
    robot: &Robot,
    invalid: &dyn Fn(String, String) -> CollisionError,
) -> Result<Collider, CollisionError> {
    let n = robot.dof();
    let frame = match &c.frame {
        toml::Value::String(s) if s == "world" => ColliderFrame::World,
        toml::Value::String(s) if s == "base" => ColliderFrame::Base,
        toml::Value::String(s) if s == "tool" => ColliderFrame::Tool,
        toml::Value::Integer(k) if *k >= 1 && (*k as usize) <= n => {
            ColliderFrame::Joint(*k as usize)
        }
        other => {
            return Err(invalid(
                format!("colliders[{i}].frame"),
                format!("\"world\", \"base\", \"tool\" or a joint index 1..={n}, got {other}"),
            ))
        }
    };
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    if !finite(&c.center) {
        return Err(invalid(
            format!("colliders[{i}].center"),
            format!("three finite numbers [m], got {:?}", c.center),
        ));
    }
    if !finite(&c.size) || c.size.iter().any(|&s| s < 0.0) {
        return Err(invalid(
            format!("colliders[{i}].size"),
            format!("three finite full edge lengths >= 0 [m], got {:?}", c.size),
        ));
    }
    let rpy = c.rpy.unwrap_or([0.0; 3]);
    if !finite(&rpy) {
        return Err(invalid(
            format!("colliders[{i}].rpy"),
            format!("three finite angles [rad], got {rpy:?}"),
        ));
    }
    if c.name.trim().is_empty() {
        return Err(invalid(
            format!("colliders[{i}].name"),
            "a non-empty name".into(),
        ));
    }
    Ok(Collider {
        name: c.name.clone(),
        frame,
        offset: pose_from_rpy(c.center, rpy),
        size: Vector3::from(c.size),
    })
}
