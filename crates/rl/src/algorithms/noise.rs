//! Exploration noise: Gaussian action noise (SB3 `NormalActionNoise`) and, optionally, random
//! actions with a fixed probability (Table B.1's "probability of a random action").

use rand::Rng;
use rand_distr::StandardNormal;

/// Fills `out` with independent `N(0, σ²)` samples.
pub fn fill_normal<R: Rng + ?Sized>(rng: &mut R, sigma: f32, out: &mut [f32]) {
    for x in out.iter_mut() {
        let z: f32 = rng.sample(StandardNormal);
        *x = sigma * z;
    }
}

/// Fills `out` with independent samples uniform in [−1, 1].
pub fn fill_uniform<R: Rng + ?Sized>(rng: &mut R, out: &mut [f32]) {
    for x in out.iter_mut() {
        *x = rng.random_range(-1.0..=1.0);
    }
}

/// Turns the policy's actions (`rows × act_dim`, row-major) into exploratory ones, as
/// OpenAI Baselines' HER does: add `N(0, σ²)` to every component (`sigma: None` adds nothing),
/// clip to [−1, 1], then replace each row, with probability `random_prob`, by one uniform in
/// [−1, 1]ᵐ.
pub fn explore<R: Rng + ?Sized>(
    rng: &mut R,
    actions: &mut [f32],
    act_dim: usize,
    sigma: Option<f64>,
    random_prob: f64,
) {
    if act_dim == 0 {
        return;
    }
    for row in actions.chunks_exact_mut(act_dim) {
        if let Some(sigma) = sigma {
            for x in row.iter_mut() {
                let z: f32 = rng.sample(StandardNormal);
                *x = (*x + sigma as f32 * z).clamp(-1.0, 1.0);
            }
        }
        if random_prob > 0.0 && rng.random_bool(random_prob.min(1.0)) {
            fill_uniform(rng, row);
        }
    }
}
