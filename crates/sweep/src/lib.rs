//! Sweeps of armgym training runs and their statistical report.
//!
//! A sweep file ([`spec`]) names experiments, seeds, overrides and a grid; [`expand`] turns it
//! into runs with stable directories `<out>/<experiment>/<variant>/seed<S>/`, resolving every
//! run's configuration before any starts. Each run is an ordinary `armgym train` child
//! ([`child`]) followed by the prediction tests (`armgym eval`, 100 targets, seed 12345: the
//! trained actor as the thesis tested it and the delivered, Polyak-averaged actor; SAC also its
//! trained actor's mean action). Where a run stands is read from its directory alone ([`state`]), so a
//! sweep killed at any moment resumes by running it again. Runs go to a local process pool
//! ([`local`]) or a Slurm job array ([`slurm`]); [`status`] tabulates them.
//!
//! The report ([`report`]) groups run directories by experiment and variant and gives, per
//! metric, n, median, interquartile mean, mean and a stratified-bootstrap interval beside the
//! thesis's published figure, with a verdict.

pub mod child;
pub mod error;
pub mod expand;
pub mod local;
pub mod lock;
pub mod slurm;
pub mod spec;
pub mod state;
pub mod status;

pub use error::{Result, SweepError};
pub use expand::{expand, Run};
pub use spec::SweepSpec;
pub mod report;
