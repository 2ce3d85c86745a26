//! Robot files (`robots/*.toml`): schema, parsing and validation.
//!
//! ```toml
//! name = "Universal Robots UR3"
//! source = "where the numbers come from"
//! convention = "standard"          # "standard" | "modified"
//! [[joints]]                       # one per joint, base to tip
//! kind = "revolute"                # "revolute" | "prismatic"
//! theta = 0.0                      # offset [rad]
//! a = 0.0                          # [m]
//! d = 0.1519                       # [m]
//! alpha = 1.5708                   # [rad]
//! limits = [-3.14159, 3.14159]     # [rad] or [m]
//! direction = 1                    # optional, ±1 (default 1)
//! axis = "z"                       # optional, prismatic only: "z" (add to d) or "x" (add to a)
//! [base]                           # optional; default identity
//! translation = [0.0, 0.0, 0.0]
//! rpy = [0.0, 0.0, 1.5708]         # R = Rz(yaw)·Ry(pitch)·Rx(roll)
//! [tool]                           # optional; same keys as [base]
//! [homes]                          # optional named configurations [rad or m]
//! e1 = [0.0, -1.57, 0.0, -1.57, 0.0, 0.0]
//! ```
//!
//! Every key is checked; unknown keys are errors. Other crates add their own top-level
//! sections (collision models, tasks): they read a [`RobotDocument`], take their sections out
//! of [`RobotDocument::rest`] and reject what remains.

use crate::{
    pose_from_rpy, Convention, Joint, JointKind, KinematicsError, Pose, PrismaticAxis, Robot,
};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum ConventionSpec {
    Standard,
    Modified,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum KindSpec {
    Revolute,
    Prismatic,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum AxisSpec {
    X,
    Z,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointSpec {
    kind: KindSpec,
    theta: f64,
    a: f64,
    d: f64,
    alpha: f64,
    limits: [f64; 2],
    direction: Option<i64>,
    axis: Option<AxisSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameSpec {
    translation: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Deserialize)]
struct RobotSpec {
    name: String,
    source: String,
    convention: ConventionSpec,
    joints: Vec<JointSpec>,
    base: Option<FrameSpec>,
    tool: Option<FrameSpec>,
    homes: Option<toml::Table>,
    #[serde(flatten)]
    rest: toml::Table,
}

/// The keys this crate reads from a robot file.
pub const ROBOT_KEYS: &[&str] = &[
    "name",
    "source",
    "convention",
    "joints",
    "base",
    "tool",
    "homes",
];

/// A parsed robot file: the robot, its provenance, and the sections this crate does not know.
#[derive(Clone, Debug)]
pub struct RobotDocument {
    /// The validated robot, homes included.
    pub robot: Robot,
    /// The file's `source` string.
    pub source: String,
    /// The file (or `<string>`).
    pub file: PathBuf,
    /// Top-level keys other than [`ROBOT_KEYS`], for other crates to claim.
    pub rest: toml::Table,
    text: String,
}

impl RobotDocument {
    /// Reads and parses a robot file without rejecting extra sections.
    ///
    /// # Errors
    /// As [`parse_robot`], plus [`KinematicsError::Io`].
    pub fn load(path: &Path) -> Result<RobotDocument, KinematicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| KinematicsError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        parse_robot(&text, path)
    }

    /// The file's text, as read (for other crates that parse their own sections with line
    /// numbers, or edit the file).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Errors if any top-level key is left in [`RobotDocument::rest`] that is not in
    /// `also_known` (the keys the caller reads itself), naming it and its line.
    ///
    /// # Errors
    /// [`KinematicsError::Parse`] for the first remaining key.
    pub fn deny_rest(&self, also_known: &[&str]) -> Result<(), KinematicsError> {
        if let Some(key) = self.rest.keys().find(|k| !also_known.contains(&k.as_str())) {
            let line = key_line(&self.text, key)
                .map(|l| format!("line {l}: "))
                .unwrap_or_default();
            let mut known: Vec<&str> = ROBOT_KEYS.to_vec();
            known.extend_from_slice(also_known);
            return Err(KinematicsError::Parse {
                file: self.file.clone(),
                message: format!(
                    "{line}unknown key `{key}`, expected one of {}",
                    known.join(", ")
                ),
            });
        }
        Ok(())
    }
}

/// Line (1-based) where top-level key `key` is first written, if it can be found.
fn key_line(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l.trim_start().trim_start_matches('[').trim_start();
            t.strip_prefix(key)
                .is_some_and(|r| r.starts_with([' ', '=', ']', '.', '\t']))
        })
        .map(|i| i + 1)
}

/// Parses robot-file text. `file` is only used in messages. Extra top-level sections are kept
/// in [`RobotDocument::rest`], not rejected (see [`load_robot`] for the strict form).
///
/// # Errors
/// [`KinematicsError::Parse`] for invalid TOML, a missing or mistyped key or an unknown key
/// inside a joint or frame (message with line and column); [`KinematicsError::Invalid`] for a
/// value out of range, naming the key (e.g. `joints[2].limits`) and what was expected.
pub fn parse_robot(text: &str, file: &Path) -> Result<RobotDocument, KinematicsError> {
    let spec: RobotSpec = toml::from_str(text).map_err(|e| KinematicsError::Parse {
        file: file.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let invalid = |key: String, expected: String| KinematicsError::Invalid {
        file: file.to_path_buf(),
        key,
        expected,
    };
    let convention = match spec.convention {
        ConventionSpec::Standard => Convention::Standard,
        ConventionSpec::Modified => Convention::Modified,
    };
    let mut joints = Vec::with_capacity(spec.joints.len());
    for (i, j) in spec.joints.iter().enumerate() {
        let kind = match j.kind {
            KindSpec::Revolute => JointKind::Revolute,
            KindSpec::Prismatic => JointKind::Prismatic,
        };
        let direction = match j.direction {
            None | Some(1) => 1.0,
            Some(-1) => -1.0,
            Some(v) => {
                return Err(invalid(
                    format!("joints[{i}].direction"),
                    format!("1 or -1, got {v}"),
                ))
            }
        };
        let axis = match (&j.axis, kind) {
            (None, _) | (Some(AxisSpec::Z), JointKind::Prismatic) => PrismaticAxis::Z,
            (Some(AxisSpec::X), JointKind::Prismatic) => PrismaticAxis::X,
            (Some(_), JointKind::Revolute) => {
                return Err(invalid(
                    format!("joints[{i}].axis"),
                    "no `axis` on a revolute joint (it is for prismatic joints)".into(),
                ))
            }
        };
        joints.push(Joint {
            kind,
            theta: j.theta,
            a: j.a,
            d: j.d,
            alpha: j.alpha,
            limits: j.limits,
            direction,
            axis,
        });
    }
    let frame = |key: &str, f: &Option<FrameSpec>| -> Result<Pose, KinematicsError> {
        match f {
            None => Ok(Pose::identity()),
            Some(f) => {
                if let Some(v) = f.translation.iter().chain(&f.rpy).find(|v| !v.is_finite()) {
                    return Err(invalid(
                        key.to_string(),
                        format!("finite translation and rpy, got {v}"),
                    ));
                }
                Ok(pose_from_rpy(f.translation, f.rpy))
            }
        }
    };
    let base = frame("base", &spec.base)?;
    let tool = frame("tool", &spec.tool)?;
    if spec.name.trim().is_empty() {
        return Err(invalid("name".into(), "a non-empty name".into()));
    }
    let mut robot =
        Robot::build(&spec.name, convention, joints, base, tool).map_err(|(k, e)| invalid(k, e))?;
    if let Some(homes) = &spec.homes {
        for (name, value) in homes {
            let key = format!("homes.{name}");
            let values: Option<Vec<f64>> = value.as_array().and_then(|a| {
                a.iter()
                    .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                    .collect()
            });
            let Some(values) = values else {
                return Err(invalid(key, "an array of numbers (one per joint)".into()));
            };
            robot
                .check_home(name, &values)
                .map_err(|(k, e)| invalid(k, e))?;
            robot.insert_home(name, &values);
        }
    }
    Ok(RobotDocument {
        robot,
        source: spec.source,
        file: file.to_path_buf(),
        rest: spec.rest,
        text: text.to_string(),
    })
}

/// Top-level sections of a robot file that belong to higher layers (`colliders` and
/// `collision`: the collision crate; `tasks`: the environments). [`load_robot`] skips them
/// without reading them; the crates that own them validate them (for the whole file, load it
/// with `armgym_collision::CollisionModel::load`).
pub const RESERVED_SECTIONS: &[&str] = &["colliders", "collision", "tasks"];

/// Reads a robot file strictly: every top-level key must be one of [`ROBOT_KEYS`] or
/// [`RESERVED_SECTIONS`] (which are skipped, not validated, here).
///
/// # Errors
/// [`KinematicsError::Io`], [`KinematicsError::Parse`] (with line) or
/// [`KinematicsError::Invalid`] (with key), each naming the file.
pub fn load_robot(path: &Path) -> Result<Robot, KinematicsError> {
    let doc = RobotDocument::load(path)?;
    doc.deny_rest(RESERVED_SECTIONS)?;
    Ok(doc.robot)
}
