//! URDF import: a serial chain read from a URDF, converted exactly to a modified-DH robot.
//!
//! Design (option (a) of issue 16): every URDF joint becomes one row of a modified (Craig) DH
//! table, with general base and tool frames, and nothing else — the robot model, its fast
//! FK path and every crate that reads DH rows stay as they are. Any serial chain of
//! revolute/prismatic joints has such a table in exact arithmetic (each joint axis is a line,
//! consecutive lines have a common normal); the one case that floating point cannot write
//! exactly is two consecutive axes that are *almost* but not exactly parallel (their common
//! normal runs off to infinity). Import then fails naming the joint, instead of writing a table
//! that is off by more than [`IMPORT_TOLERANCE`].
//!
//! - [`serial_chain`]: the joints from a base link to a tip link (fixed joints folded into the
//!   next origin or the tip), with the errors a user needs: not a serial chain, mimic, floating
//!   or continuous joints, missing limits, unknown links.
//! - [`chain_to_robot`]: the modified-DH table with base and tool frames, checked against the
//!   chain's own FK on seeded random configurations.
//! - [`import_urdf`] / [`import_urdf_file`]: both, from URDF text or a file.

mod chain;
mod to_dh;

pub use chain::{chain_fk, serial_chain, ChainJoint, UrdfChain};
pub use to_dh::{chain_to_robot, IMPORT_TOLERANCE};

use crate::Robot;
use std::path::{Path, PathBuf};

/// What to import: the chain's end links (`None`: the URDF's root link, and the one leaf below
/// the base when the tree does not branch).
#[derive(Clone, Debug, Default)]
pub struct ImportOptions {
    /// Base link; default the root (the link that is no joint's child).
    pub base: Option<String>,
    /// Tip link; default the end of the only branch below the base.
    pub tip: Option<String>,
}

/// An imported robot with the chain it came from.
#[derive(Clone, Debug)]
pub struct UrdfImport {
    /// The robot (modified DH, base and tool frames, the URDF's limits).
    pub robot: Robot,
    /// The chain read from the URDF (joint names, origins, axes).
    pub chain: UrdfChain,
    /// Largest difference between the robot's FK and the chain's on the check configurations:
    /// position [m] and rotation-matrix entries, whichever is larger.
    pub max_fk_error: f64,
}

/// Why a URDF cannot be imported.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {problem}")]
pub struct UrdfImportError {
    /// The URDF file (or `<string>`).
    pub file: PathBuf,
    /// What is wrong.
    pub problem: UrdfProblem,
}

/// What is wrong with a URDF, naming the link or joint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfProblem {
    /// The file cannot be read.
    #[error("cannot read URDF: {0}")]
    Io(String),
    /// Not a URDF urdf-rs can parse.
    #[error("not a valid URDF: {0}")]
    Xml(String),
    /// A link named by `--base`/`--tip` or a joint is not in the file.
    #[error("no link `{link}` (the file has: {known})")]
    NoSuchLink {
        /// The missing link.
        link: String,
        /// The links the file has, comma-separated.
        known: String,
    },
    /// No single root link to start from.
    #[error("{0}")]
    Root(String),
    /// The tree branches where a single chain was needed, or is not a tree.
    #[error("not a serial chain: {0}")]
    NotSerial(String),
    /// `--tip` is not below `--base`.
    #[error("link `{tip}` is not below link `{base}`: no chain joins them")]
    NotBelow {
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// A joint on the chain has a kind a serial arm's robot file cannot hold.
    #[error("joint `{joint}` is {kind}: {why}")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
        /// Why it cannot be imported, and what to do.
        why: String,
    },
    /// A mimic joint on the chain (its value follows another joint).
    #[error(
        "joint `{joint}` mimics joint `{of}`: a robot file's joints are independent; pick a \
         --tip above it"
    )]
    Mimic {
        /// The mimic joint.
        joint: String,
        /// The joint it follows.
        of: String,
    },
    /// A moving joint without usable limits.
    #[error("joint `{joint}`: {why}")]
    Limits {
        /// The joint.
        joint: String,
        /// What is wrong with `<limit>`.
        why: String,
    },
    /// A joint's axis is zero or not finite.
    #[error("joint `{joint}`: axis {axis:?} is not a non-zero finite vector")]
    Axis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A non-finite number in an origin.
    #[error("joint `{joint}`: origin has a non-finite value")]
    Origin {
        /// The joint.
        joint: String,
    },
    /// No revolute or prismatic joint between base and tip, or too many.
    #[error("{0}")]
    JointCount(String),
    /// The converted robot fails the kinematics crate's own validation (its message, naming the
    /// key).
    #[error("cannot build the robot: {0}")]
    Model(String),
    /// The joint cannot be written as a DH row to [`IMPORT_TOLERANCE`].
    #[error("joint `{joint}`: no exact DH row: {why}")]
    NotDh {
        /// The joint.
        joint: String,
        /// Why.
        why: String,
    },
}

/// Imports URDF text: the serial chain from the base to the tip link, as a modified-DH robot
/// whose FK equals the URDF's to [`IMPORT_TOLERANCE`] (checked on seeded random
/// configurations within the limits). `file` names the source in errors only.
///
/// # Errors
/// [`UrdfImportError`] naming the file and the link or joint: invalid XML; an unknown link; no
/// single root; a branching tree without `tip`; a mimic, continuous, floating, planar or
/// spherical joint on the chain; missing or unordered limits; a zero axis; more than
/// [`crate::MAX_JOINTS`] or no moving joints; two consecutive axes too close to parallel for an
/// exact DH row.
pub fn import_urdf(
    text: &str,
    file: &Path,
    options: &ImportOptions,
) -> Result<UrdfImport, UrdfImportError> {
    let err = |problem| UrdfImportError {
        file: file.to_path_buf(),
        problem,
    };
    // `read_from_string`, not `read_file`: the latter runs `xacro` on .xacro files.
    let urdf = urdf_rs::read_from_string(text).map_err(|e| err(UrdfProblem::Xml(e.to_string())))?;
    let chain = serial_chain(&urdf, options).map_err(err)?;
    let (robot, max_fk_error) = chain_to_robot(&chain, &urdf.name).map_err(err)?;
    Ok(UrdfImport {
        robot,
        chain,
        max_fk_error,
    })
}

/// [`import_urdf`] on a file.
///
/// # Errors
/// As [`import_urdf`], plus [`UrdfProblem::Io`].
pub fn import_urdf_file(
    path: &Path,
    options: &ImportOptions,
) -> Result<UrdfImport, UrdfImportError> {
    let text = std::fs::read_to_string(path).map_err(|e| UrdfImportError {
        file: path.to_path_buf(),
        problem: UrdfProblem::Io(e.to_string()),
    })?;
    import_urdf(&text, path, options)
}
