//! Scripted policies: the proportional controller that proves a task solvable, and uniform
//! random actions.

use crate::spec::{check_len, EnvSpec};
use crate::{EnvError, ACTION_LEN, OBS_LEN};
use rand::Rng;

/// The proportional controller `a = clip((p_d − p) / step_size, −1, 1)` for one observation
/// ([`OBS_LEN`] values, normalised or not): the action that commands the target itself when it
/// is within one step on every axis, else the largest step towards it.
pub fn proportional(spec: &EnvSpec, obs: &[f32]) -> [f32; ACTION_LEN] {
    let p = spec.decode_position(&obs[6..9]);
    let g = spec.decode_position(&obs[9..12]);
    let step = spec.config().step_size;
    let mut a = [0.0f32; ACTION_LEN];
    for i in 0..3 {
        a[i] = ((g[i] - p[i]) / step).clamp(-1.0, 1.0) as f32;
    }
    a
}

/// [`proportional`] for a batch: `obs` N×[`OBS_LEN`] into `actions` N×3.
///
/// # Errors
/// [`EnvError::Buffer`] when the lengths do not match.
pub fn proportional_batch(
    spec: &EnvSpec,
    obs: &[f32],
    actions: &mut [f32],
) -> Result<(), EnvError> {
    let n = actions.len() / ACTION_LEN;
    check_len("actions", actions.len(), n * ACTION_LEN)?;
    check_len("obs", obs.len(), n * OBS_LEN)?;
    for (o, a) in obs
        .chunks_exact(OBS_LEN)
        .zip(actions.chunks_exact_mut(ACTION_LEN))
    {
        a.copy_from_slice(&proportional(spec, o));
    }
    Ok(())
}

/// Uniform random actions in [−1, 1] into `actions`.
pub fn random_actions<R: Rng + ?Sized>(rng: &mut R, actions: &mut [f32]) {
    for a in actions {
        *a = rng.random_range(-1.0f32..=1.0);
    }
}
