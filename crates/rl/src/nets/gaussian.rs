//! SAC's stochastic actor: a tanh-squashed diagonal Gaussian (SPEC Eq. 4.27–4.31).
//!
//! `u ~ N(μ(s), diag σ(s)²)`, `a = tanh(u)`, and by the change of variables
//! `log π(a|s) = log N(u; μ, σ) − Σ_j log(1 − tanh(u_j)² + ε)` with ε = 1e-6 (SB3's
//! `TanhBijector`). `log σ` is clamped to [−20, 2] as in SB3.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation;
use burn::tensor::{Device, Tensor};

use crate::nets::mlp::{init_linear, Mlp, NetArch};
use crate::rng::AgentRng;

/// Lower clamp of `log σ` (SB3 `LOG_STD_MIN`).
pub const LOG_STD_MIN: f32 = -20.0;
/// Upper clamp of `log σ` (SB3 `LOG_STD_MAX`).
pub const LOG_STD_MAX: f32 = 2.0;
/// The ε inside `log(1 − tanh(u)² + ε)` (SB3 `TanhBijector.epsilon`).
pub const TANH_EPS: f32 = 1e-6;

/// `½ log(2π)`.
const HALF_LOG_2PI: f32 = 0.918_938_5;

/// Tanh-squashed Gaussian policy (SB3 `sac.policies.Actor` without gSDE): a shared latent MLP
/// (activation after every layer) and two linear heads, mean and log standard deviation.
#[derive(Module, Debug)]
pub struct GaussianActor {
    /// `obs → hidden…`, activation after the last layer too.
    pub latent: Mlp,
    /// Mean head `μ(s)`.
    pub mu: Linear,
    /// Log-std head `log σ(s)` (clamped in [`GaussianActor::distribution`]).
    pub log_std: Linear,
}

impl Default for GaussianActor {
    /// No latent layers and `0 × 0` heads: a placeholder (what [`crate::nets::adam::step_in_place`]
    /// leaves behind while it steps the actor).
    fn default() -> Self {
        let empty = || Linear {
            weight: burn::module::Param::from_data(
                burn::tensor::TensorData::new(Vec::<f32>::new(), [0, 0]),
                &Device::flex(),
            ),
            bias: None,
        };
        Self {
            latent: Mlp::default(),
            mu: empty(),
            log_std: empty(),
        }
    }
}

impl GaussianActor {
    /// A freshly initialised actor.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        arch: &NetArch,
        device: &Device,
        rng: &mut AgentRng,
    ) -> Self {
        let latent = Mlp::new(obs_dim, arch, None, device, rng);
        let latent_dim = arch.hidden.last().copied().unwrap_or(obs_dim);
        let mu = init_linear(latent_dim, act_dim, device, rng);
        let log_std = init_linear(latent_dim, act_dim, device, rng);
        Self {
            latent,
            mu,
            log_std,
        }
    }

    /// `(μ(s), log σ(s))` for a batch, both `B × act_dim`, `log σ` clamped to
    /// [[`LOG_STD_MIN`], [`LOG_STD_MAX`]].
    pub fn distribution(&self, obs: Tensor<2>) -> (Tensor<2>, Tensor<2>) {
        let h = self.latent.forward(obs);
        let mean = self.mu.forward(h.clone());
        let log_std = self.log_std.forward(h).clamp(LOG_STD_MIN, LOG_STD_MAX);
        (mean, log_std)
    }

    /// The deterministic action `tanh(μ(s))`.
    pub fn deterministic(&self, obs: Tensor<2>) -> Tensor<2> {
        let (mean, _) = self.distribution(obs);
        activation::tanh(mean)
    }

    /// A reparameterised sample (Eq. 4.29): `u = μ + σ ⊙ ξ` with the given standard-normal
    /// `noise` ξ (`B × act_dim`), `a = tanh(u)`; returns `(a, log π(a|s))`, the log-probability
    /// `B × 1`. Gradients flow through μ and σ.
    pub fn sample(&self, obs: Tensor<2>, noise: Tensor<2>) -> (Tensor<2>, Tensor<2>) {
        let (mean, log_std) = self.distribution(obs);
        let u = mean.clone() + log_std.clone().exp() * noise;
        let log_prob = squashed_gaussian_log_prob(u.clone(), mean, log_std);
        (activation::tanh(u), log_prob)
    }
}

/// `log π(tanh(u))` for a diagonal Gaussian `N(mean, exp(log_std)²)` squashed by tanh, per row
/// (`B × 1`): `Σ_j [−½((u−μ)/σ)² − log σ − ½ log 2π] − Σ_j log(1 − tanh(u_j)² + ε)`
/// (Eq. 4.30–4.31).
pub fn squashed_gaussian_log_prob(u: Tensor<2>, mean: Tensor<2>, log_std: Tensor<2>) -> Tensor<2> {
    let z = (u.clone() - mean) / log_std.clone().exp();
    let gaussian = (z.square().mul_scalar(-0.5) - log_std).sub_scalar(HALF_LOG_2PI);
    let correction = activation::tanh(u)
        .square()
        .neg()
        .add_scalar(1.0 + TANH_EPS)
        .log();
    (gaussian - correction).sum_dim(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::mlp::{linear_from_values, Activation};
    use crate::nets::tensors::{matrix, to_vec};

    fn device() -> Device {
        Device::flex()
    }

    /// `log π(tanh(u))` in f64 from first principles: the Gaussian density written out with
    /// `exp`, and the Jacobian of tanh by central differences instead of its closed form.
    fn reference(u: &[f64], mean: &[f64], log_std: &[f64]) -> f64 {
        let mut log_p = 0.0;
        for j in 0..u.len() {
            let sigma = log_std[j].exp();
            let density = (-(u[j] - mean[j]).powi(2) / (2.0 * sigma * sigma)).exp()
                / (sigma * (2.0 * std::f64::consts::PI).sqrt());
            let h = 1e-6;
            let dadu = ((u[j] + h).tanh() - (u[j] - h).tanh()) / (2.0 * h);
            log_p += density.ln() - dadu.ln();
        }
        log_p
    }

    #[test]
    fn log_prob_matches_the_change_of_variables_density() {
        let u = [0.3, -1.2, 2.5, 0.0, -0.05, 1.7];
        let mean = [0.1, -0.4, 1.0, 0.2, 0.0, -0.3];
        let log_std = [-0.5, 0.3, 0.0, -1.5, -2.0, 0.7];
        let got = to_vec(squashed_gaussian_log_prob(
            matrix(&u.map(|x| x as f32), 3, 2, &device()),
            matrix(&mean.map(|x| x as f32), 3, 2, &device()),
            matrix(&log_std.map(|x| x as f32), 3, 2, &device()),
        ));
        assert_eq!(got.len(), 3);
        for (row, &value) in got.iter().enumerate() {
            let r = 2 * row..2 * row + 2;
            let expected = reference(&u[r.clone()], &mean[r.clone()], &log_std[r]);
            // ε = 1e-6 inside the log changes the value by at most ~1e-6 / (1 − tanh²) here.
            assert!(
                (f64::from(value) - expected).abs() < 2e-4 * expected.abs().max(1.0),
                "row {row}: {value} vs {expected}"
            );
        }
    }

    #[test]
    fn squashed_density_integrates_to_one() {
        // 1-D: ∫ π(a) da over (−1, 1) with π(a) = exp(log π(atanh a)), midpoint rule.
        let n = 20_000;
        let a: Vec<f32> = (0..n)
            .map(|i| -1.0 + (2.0 * (i as f64 + 0.5) / n as f64) as f32)
            .collect();
        let u: Vec<f32> = a.iter().map(|&x| f64::from(x).atanh() as f32).collect();
        let log_p = to_vec(squashed_gaussian_log_prob(
            matrix(&u, n, 1, &device()),
            matrix(&vec![0.4; n], n, 1, &device()),
            matrix(&vec![(0.6f32).ln(); n], n, 1, &device()),
        ));
        let integral: f64 = log_p.iter().map(|&l| f64::from(l).exp()).sum::<f64>() * 2.0 / n as f64;
        assert!((integral - 1.0).abs() < 2e-3, "integral {integral}");
    }

    #[test]
    fn sample_is_tanh_of_the_reparameterised_gaussian() {
        let dev = device();
        // Latent: one layer 1 → 2 (ReLU); heads chosen by hand.
        let latent = Mlp::from_layers(
            vec![linear_from_values(&[1.0, -1.0], &[0.0, 0.0], 1, 2, &dev)],
            Activation::Relu,
            false,
        );
        let actor = |log_std_bias: [f32; 2]| GaussianActor {
            latent: latent.clone(),
            mu: linear_from_values(&[0.5, 0.0, 0.0, -0.5], &[0.1, 0.2], 2, 2, &dev),
            log_std: linear_from_values(&[0.0, 0.0, 0.0, 0.0], &log_std_bias, 2, 2, &dev),
        };
        let obs = matrix(&[0.8, -0.6], 2, 1, &dev);
        // Clamping: heads at 10 and −30 give log σ = 2 and −20.
        let (_, clamped) = actor([10.0, -30.0]).distribution(obs.clone());
        assert_eq!(
            to_vec(clamped),
            vec![LOG_STD_MAX, LOG_STD_MIN, LOG_STD_MAX, LOG_STD_MIN]
        );

        let actor = actor([-1.0, -0.5]);
        let noise = [0.3f32, -1.1, 1.5, 0.2];
        let (mean, log_std) = actor.distribution(obs.clone());
        let (mean, log_std) = (to_vec(mean), to_vec(log_std));
        let (a, lp) = actor.sample(obs, matrix(&noise, 2, 2, &dev));
        let (a, lp) = (to_vec(a), to_vec(lp));
        for row in 0..2 {
            let u: [f64; 2] = std::array::from_fn(|j| {
                let k = 2 * row + j;
                f64::from(mean[k]) + f64::from(log_std[k]).exp() * f64::from(noise[k])
            });
            for (j, u) in u.iter().enumerate() {
                assert!((f64::from(a[2 * row + j]) - u.tanh()).abs() < 1e-6);
            }
            let m = [f64::from(mean[2 * row]), f64::from(mean[2 * row + 1])];
            let s = [f64::from(log_std[2 * row]), f64::from(log_std[2 * row + 1])];
            let expected = reference(&u, &m, &s);
            assert!(
                (f64::from(lp[row]) - expected).abs() < 1e-3,
                "{} vs {expected}",
                lp[row]
            );
        }
    }
}
