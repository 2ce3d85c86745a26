//! What can be wrong with a view's input.

use thiserror::Error;

/// An episode or scene that cannot be shown; the message names the episode, the frame and what
/// was expected.
#[derive(Debug, Error, PartialEq)]
pub enum ViewError {
    /// A frame's joint vector has the wrong length for the robot.
    #[error("episode {episode} ({label}), frame {frame}: {got} joint values, robot `{robot}` has {expected} joints")]
    JointCount {
        /// Episode index (0-based).
        episode: usize,
        /// The episode's label.
        label: String,
        /// Frame index (0-based).
        frame: usize,
        /// The robot's name.
        robot: String,
        /// The robot's joint count.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A joint value, path point or target is NaN or infinite.
    #[error("episode {episode} ({label}): {what} is not finite")]
    NotFinite {
        /// Episode index (0-based).
        episode: usize,
        /// The episode's label.
        label: String,
        /// Which value (`frame 3, joint 2`, `path point 5`, `target`).
        what: String,
    },
    /// An episode has no frames, or its path does not have one point per frame.
    #[error("episode {episode} ({label}): {reason}")]
    Shape {
        /// Episode index (0-based).
        episode: usize,
        /// The episode's label.
        label: String,
        /// What is wrong.
        reason: String,
    },
    /// A view without episodes.
    #[error("a view needs at least one episode (or one configuration)")]
    NoEpisodes,
}
