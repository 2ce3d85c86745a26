//! Training with seams (SB3's layering): the loop ([`trainer`]) drives a collection step
//! ([`rollout`]), the episode statistics ([`stats`]), evaluation ([`evaluation`]),
//! checkpoints ([`checkpoint`]) and the run's logs (`crate::logging`), and tells a caller's
//! hooks ([`hooks`]) what happens; [`summary`] is the thesis's summary of the logged rows.

pub(crate) mod checkpoint;
pub(crate) mod evaluation;
pub(crate) mod hooks;
pub(crate) mod rollout;
pub(crate) mod stats;
pub(crate) mod summary;
pub(crate) mod trainer;
