//! Each thread's buffers for the fused passes, kept from one update to the next so that a warm
//! update allocates no activation or gradient buffer (only the parameters' gradients, which it
//! hands to the optimizer).

use std::cell::RefCell;

use super::forward::Tape;

/// One thread's buffers.
#[derive(Default)]
pub(crate) struct Scratch {
    /// The actor's (or a lone network's) forward record.
    pub actor: Tape,
    /// The critic's forward record.
    pub critic: Tape,
    /// One forward record per critic head, when all heads are needed at once (SAC's actor).
    pub heads: Vec<Tape>,
    /// A network input assembled from columns (`[s, a]`).
    pub input: Vec<f32>,
    /// A gradient with respect to a network's input.
    pub input_grad: Vec<f32>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Runs `f` with this thread's buffers.
///
/// # Panics
/// If called again from inside `f` on the same thread.
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|s| f(&mut s.borrow_mut()))
}

/// `[a, b]` row by row into `out`: `rows × (a_cols + b_cols)`.
pub(crate) fn concat_columns(
    out: &mut Vec<f32>,
    a: &[f32],
    a_cols: usize,
    b: &[f32],
    b_cols: usize,
) {
    let rows = a
        .len()
        .checked_div(a_cols)
        .unwrap_or_else(|| b.len() / b_cols.max(1));
    out.clear();
    out.reserve(rows * (a_cols + b_cols));
    for r in 0..rows {
        out.extend_from_slice(&a[r * a_cols..(r + 1) * a_cols]);
        out.extend_from_slice(&b[r * b_cols..(r + 1) * b_cols]);
    }
}
