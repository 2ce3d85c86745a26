//! A 3-D episode viewer for armgym: plain data in (a robot's DH table, its collision boxes, a
//! task's boxes and obstacle, recorded episodes), one self-contained HTML page out, which
//! opens from disk with no server and no network and draws the scene with three.js (npm
//! `three@0.180.0`, embedded at build time; MIT licence kept in every page).
//!
//! * [`Scene`] ([`Scene::of_env`], [`Scene::new`]): the robot, its collision model, the task.
//! * [`ViewEpisode`]: the joint values of every frame, the end-effector trail, its B-spline
//!   smoothing as `armgym predict` computes it ([`smoothed_path`]), target and outcome;
//!   [`ViewEpisode::trajectory`] for a plain joint trajectory (trail by armgym's FK).
//! * [`page`]: the HTML string.
//!
//! **Poses are computed by the page, not carried.** The page holds only joint values; its own
//! forward kinematics multiplies the DH table's link matrices in the same factorisation as
//! `armgym_kinematics::link_frames` (`lead · V(q) · mid`, then `tail`; base and tool as given),
//! in JavaScript numbers, which are IEEE doubles — so the end-effector it computes agrees with
//! armgym's FK to rounding (the browser test checks 1e-9 m), and the same page code shows a
//! trained run's episodes or a trajectory from a CSV file. It exposes
//! `window.armgymView` (`fk(episode, frame)`, `lastEE`, the current state) and writes a JSON
//! report into `<pre id="armgym-report">` for tests; JavaScript errors go to
//! `<pre id="armgym-errors">`.
//!
//! The page's state is in its URL hash (`#ep=2&t=15&play=0&speed=1&axes=1`), so a link or a
//! screenshot command can open a given episode and frame.

pub mod episode;
pub mod error;
pub mod page;
pub mod scene;
pub mod three;

pub use episode::{smoothed_path, ViewEpisode};
pub use error::ViewError;
pub use page::{page, PageOptions};
pub use scene::{FrameRef, Scene};
