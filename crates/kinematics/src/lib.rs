//! Kinematics of serial robot arms described by Denavit–Hartenberg tables.
//!
//! Everything is `f64`, and the hot paths ([`fk`], [`link_frames`], [`jacobian`], one IK
//! iteration) allocate nothing: joint vectors, frames and Jacobians are fixed-capacity values
//! sized by [`MAX_JOINTS`].
//!
//! - [`Robot`]: the model (DH rows in standard or modified form, joint kinds, limits, directions,
//!   base and tool frames), loaded from a robot file with [`load_robot`] or built in code.
//! - [`fk`], [`link_frames`]: forward kinematics on the fast path (constant factors of every link
//!   transform multiplied out once at construction, one `sin_cos` per revolute joint);
//!   [`fk_dh`] is the plain product of DH matrices, kept as the reference and for benchmarks.
//! - [`jacobian`]: the geometric Jacobian (SPEC Eq. 3.24); [`singularity`] its smallest singular
//!   value and manipulability.
//! - [`ik()`]: Jacobian transpose, Newton–Raphson, Gauss–Newton and Levenberg–Marquardt with
//!   Sugihara's damping behind one interface, returning an [`IkResult`] that says why.
//! - [`to_modified`], [`to_standard`]: conversion between the two DH forms.
//! - [`random_configuration`], [`sample_workspace`]: Monte Carlo workspace sampling.
//! - [`urdf::import_urdf`]: a URDF serial chain as an exact modified-DH robot;
//!   [`robot_file_text`] writes any robot as a robot file.

#![warn(missing_docs)]

mod dh;
mod error;
mod fk;
pub mod ik;
mod jacobian;
mod joint;
mod pose;
mod robot;
mod robot_file;
mod robot_toml;
mod sincos;
mod singularity;
pub mod urdf;
mod workspace;

pub use dh::{modified_matrix, standard_matrix, to_modified, to_standard, Convention, DhRow};
pub use error::KinematicsError;
pub use fk::{fk, fk_dh, link_frames, link_frames_into, Frames};
pub use ik::{ik, ik_into, IkMethod, IkOptions, IkResult, IkStatus};
pub use jacobian::{jacobian, jacobian_from_frames, Jacobian};
pub use joint::{Joint, JointKind, JointVector, PrismaticAxis};
pub use pose::{pose_error, pose_from_rpy, quaternion_wxyz, rpy_from_rotation, Pose};
pub use robot::Robot;
pub use robot_file::{load_robot, parse_robot, RobotDocument, RESERVED_SECTIONS, ROBOT_KEYS};
pub use robot_toml::robot_file_text;
pub use singularity::{is_singular, singularity, Singularity};
pub use workspace::{
    random_configuration, sample_workspace, WorkspaceError, WorkspaceEstimate,
    AUTO_SAMPLES_PER_VOXEL, MAX_VOXELS_PER_AXIS,
};

/// Largest number of joints a [`Robot`] may have. Fixed so that joint vectors, frame sets and
/// Jacobians live on the stack; eight covers a 7-DoF arm on a linear axis.
pub const MAX_JOINTS: usize = 8;
