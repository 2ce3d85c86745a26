//! Performance plumbing, not algorithm: rayon workers kept polling between the parallel
//! sections of an update ([`warm_pool`]), a batch split into two halves computed side by side
//! ([`halves`]) and subnormal floats flushed to zero on every thread that trains
//! ([`denormals`]). None of it changes a number; `results/bench/train.md` says what each buys.

pub(crate) mod denormals;
pub(crate) mod halves;
pub(crate) mod warm_pool;
