//! The policy a trained run delivers (issue 19): the Polyak-averaged actor (DDPG's and TD3's
//! target actor, SAC's averaged actor) unless the trained actor succeeds on significantly more
//! of a held-out validation draw of targets, recorded in `policy/delivered.json`.
//!
//! Why the averaged actor first: it is the more precise actor on almost every run (1.5–2.5 mm
//! against the trained actor's 2–9 mm on the 63 campaign runs that keep one). Why validate at
//! all: it lags the trained actor by the last few hundred updates, and on one campaign run it
//! kept a first move the trained actor had unlearnt late (Epson LS3 E2 seed 1: 162 of 200
//! validation targets against 200, and 0.83 against 1.00 on the prediction test's). Why a
//! significance test rather than "more successes": a difference of one or two targets out of
//! 200 is a draw, and flips either way on the test's targets. The test is the exact one-sided
//! sign test on the targets where exactly one actor succeeds (McNemar's exact test; both
//! actors run on the same targets). The validation targets are drawn with their own seed
//! ([`VALIDATION_SEED`]), never the prediction test's (`armgym eval`'s 12345), so the choice
//! never looks at the targets the run is tested on.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::algorithms::ActorWeights;
use crate::goal_env::reach::ReachVecEnv;
use crate::run::{env_spec, load_run, RunError};
use crate::train::checkpoint::{latest_checkpoint, POLICY_DIR};
use crate::train::evaluation::{evaluate, EvalActions, Scores};

/// The file of a run's policy folder that names the delivered actor.
pub const DELIVERY_FILE: &str = "delivered.json";

/// Seed of the validation targets: not the prediction test's (12345) nor a training seed.
pub const VALIDATION_SEED: u64 = 271_828;

/// Validation targets, one episode each.
pub const VALIDATION_TARGETS: usize = 200;

/// The trained actor is delivered where the sign test's p-value is below this.
pub const SIGNIFICANCE: f64 = 0.05;

/// One actor's figures on the validation targets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationScore {
    /// Successful episodes.
    pub successes: usize,
    /// Successes / targets.
    pub success_rate: f64,
    /// Mean final distance to the target over the successful episodes (m); `None` without
    /// successes.
    pub mean_abs_position_error_per_success: Option<f64>,
    /// Mean episode length over the successful episodes; `None` without successes.
    pub mean_episode_length_per_success: Option<f64>,
}

impl ValidationScore {
    /// The figures of a set of evaluated episodes.
    pub fn of(scores: &Scores) -> Self {
        let k = scores.successes;
        let per = |sum: f64| (k > 0).then(|| sum / k as f64);
        Self {
            successes: k,
            success_rate: k as f64 / scores.targets,
            mean_abs_position_error_per_success: per(scores.ape),
            mean_episode_length_per_success: per(scores.length),
        }
    }
}

/// Which actor a run delivers, and the validation that chose it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Delivery {
    /// The delivered actor: `"online"` (the trained actor) or `"target"` (the averaged one).
    pub actor: String,
    /// The rule, in words.
    pub rule: String,
    /// Environment time steps of the weights validated (the run's final step).
    pub num_timesteps: u64,
    /// Seed of the validation targets.
    pub seed: u64,
    /// Number of validation targets.
    pub targets: usize,
    /// The trained actor's figures (its mean action for SAC).
    pub online: ValidationScore,
    /// The averaged actor's figures.
    pub target: ValidationScore,
    /// Validation targets only the trained actor reaches.
    pub online_only: usize,
    /// Validation targets only the averaged actor reaches.
    pub target_only: usize,
    /// The sign test's one-sided p-value of the trained actor succeeding more often
    /// ([`sign_test_p`]).
    pub p_value: f64,
}

/// [`Delivery::rule`].
pub const RULE: &str = "the averaged actor, unless the trained actor succeeds on significantly \
                        more validation targets: exact one-sided sign test on the targets only \
                        one of them reaches, p < 0.05";

impl Delivery {
    /// The delivered actor's weights.
    pub fn weights(&self) -> Result<ActorWeights, String> {
        match self.actor.as_str() {
            "online" => Ok(ActorWeights::Online),
            "target" => Ok(ActorWeights::Target),
            other => Err(format!(
                "key 'actor': expected \"online\" or \"target\", found {other:?}"
            )),
        }
    }
}

/// The exact one-sided sign test: the probability that of `online_only + target_only`
/// targets reached by one actor alone, at least `online_only` would be the trained actor's if
/// each were equally likely either actor's — `P(X ≥ online_only)`, `X ~ Binomial(n, 1/2)`.
/// 1 when no target tells them apart.
pub fn sign_test_p(online_only: usize, target_only: usize) -> f64 {
    let n = online_only + target_only;
    // pmf(k + 1) = pmf(k)·(n − k)/(k + 1) from pmf(0) = 2^−n; n is at most the 200
    // validation targets, 2^−200 ≈ 6e−61, far from f64's underflow.
    let mut pmf = 0.5f64.powi(n as i32);
    let mut tail = 0.0;
    for k in 0..=n {
        if k >= online_only {
            tail += pmf;
        }
        pmf *= (n - k) as f64 / (k + 1) as f64;
    }
    tail.min(1.0)
}

/// The delivery rule ([`RULE`]) on the two actors' outcomes on the same targets: the trained
/// actor only where [`sign_test_p`] is below [`SIGNIFICANCE`], else the averaged actor.
pub fn choose(online_only: usize, target_only: usize) -> ActorWeights {
    if sign_test_p(online_only, target_only) < SIGNIFICANCE {
        ActorWeights::Online
    } else {
        ActorWeights::Target
    }
}

/// `policy/delivered.json` of a run directory.
pub fn delivery_file(run_dir: &Path) -> PathBuf {
    run_dir.join(POLICY_DIR).join(DELIVERY_FILE)
}

/// The time step of the weights a run loads: its newest checkpoint's (`step_<N>`), else its
/// final policy's (the summary's `total_timesteps`); `None` when neither says.
fn weights_step(run_dir: &Path) -> Option<u64> {
    if let Some(ckpt) = latest_checkpoint(run_dir) {
        let name = ckpt.file_name()?.to_string_lossy().into_owned();
        return name.strip_prefix("step_")?.parse().ok();
    }
    let text = std::fs::read_to_string(run_dir.join("summary.json")).ok()?;
    let summary: serde_json::Value = serde_json::from_str(&text).ok()?;
    summary.get("total_timesteps")?.as_u64()
}

/// The run's recorded delivery, if it has one that holds for the weights it loads: `None`
/// without `policy/delivered.json` (a run trained before deliveries were validated, or one
/// still training), or when the newest checkpoint is of another step than the one validated
/// (a run resumed past its end, not yet finished).
///
/// # Errors
/// A file that cannot be read or is not a delivery: a message naming it and the key.
pub fn read_delivery(run_dir: &Path) -> Result<Option<Delivery>, RunError> {
    let file = delivery_file(run_dir);
    if !file.is_file() {
        return Ok(None);
    }
    let bad = |e: String| RunError::Config(format!("{}: {e}", file.display()));
    let text = std::fs::read_to_string(&file).map_err(|e| bad(format!("cannot read: {e}")))?;
    let delivery: Delivery = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    delivery.weights().map_err(bad)?;
    if latest_checkpoint(run_dir).is_some() && weights_step(run_dir) != Some(delivery.num_timesteps)
    {
        return Ok(None);
    }
    Ok(Some(delivery))
}

/// Whether `run_dir` holds a final policy (`policy/`), which only a run trained to its end has.
///
/// # Errors
/// A message naming the directory when it has none.
pub fn require_final_policy(run_dir: &Path) -> Result<(), RunError> {
    if run_dir.join(POLICY_DIR).is_dir() {
        return Ok(());
    }
    Err(RunError::Config(format!(
        "{}: no final policy ({POLICY_DIR}/): a run delivers its policy once trained to the end",
        run_dir.display()
    )))
}

/// Validates a trained run's two actors on [`VALIDATION_TARGETS`] targets drawn with
/// [`VALIDATION_SEED`], acting with their mean actions, chooses by [`choose`] and writes
/// `policy/delivered.json` (atomically). `Ok(None)`, writing nothing, for an agent that keeps
/// no averaged actor (SAC with `actor_average_tau = 0`) or weights from before it kept one
/// (no `actor_target.bpk`): those deliver their only actor.
///
/// The figures equal `armgym eval RUN --actor online|target --seed 271828 --targets 200`'s.
///
/// # Errors
/// A run without a final policy (`policy/`), or what [`load_run`] fails with.
pub fn deliver(run_dir: &Path) -> Result<Option<Delivery>, RunError> {
    require_final_policy(run_dir)?;
    let (resolved, mut online) = load_run(run_dir, ActorWeights::Online)?;
    let weights = match latest_checkpoint(run_dir) {
        Some(ckpt) => ckpt.join("agent"),
        None => run_dir.join(POLICY_DIR),
    };
    if !online.has_target_actor() || !weights.join(ActorWeights::Target.file()).is_file() {
        return Ok(None);
    }
    let (_, mut target) = load_run(run_dir, ActorWeights::Target)?;
    let spec = env_spec(&resolved).map_err(RunError::Config)?;
    let episodes = |agent: &mut dyn crate::OffPolicyAlgorithm| {
        let mut env = ReachVecEnv::new(spec.clone(), VALIDATION_TARGETS, VALIDATION_SEED);
        evaluate(agent, &mut env, VALIDATION_SEED, EvalActions::Deterministic)
            .map_err(|e| RunError::Train(e.into()))
    };
    // Row i of both is target i: the same environment copies, reset with the same seed.
    let online_rows = episodes(online.as_mut())?;
    let target_rows = episodes(target.as_mut())?;
    let pairs = || online_rows.iter().zip(&target_rows);
    let online_only = pairs().filter(|(o, t)| o.success && !t.success).count();
    let target_only = pairs().filter(|(o, t)| !o.success && t.success).count();
    let online = ValidationScore::of(&Scores::of(&online_rows));
    let target = ValidationScore::of(&Scores::of(&target_rows));
    let num_timesteps = weights_step(run_dir).ok_or_else(|| {
        RunError::Config(format!(
            "{}: neither a checkpoint nor summary.json says the policy's time step",
            run_dir.display()
        ))
    })?;
    let delivery = Delivery {
        actor: choose(online_only, target_only).name().to_string(),
        rule: RULE.to_string(),
        num_timesteps,
        seed: VALIDATION_SEED,
        targets: VALIDATION_TARGETS,
        online,
        target,
        online_only,
        target_only,
        p_value: sign_test_p(online_only, target_only),
    };
    let json = serde_json::to_vec_pretty(&delivery).expect("a delivery serialises");
    crate::record::write_atomic(&delivery_file(run_dir), &json)
        .map_err(|e| RunError::Train(e.into()))?;
    Ok(Some(delivery))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(successes: usize, error: Option<f64>) -> ValidationScore {
        ValidationScore {
            successes,
            success_rate: successes as f64 / 200.0,
            mean_abs_position_error_per_success: error,
            mean_episode_length_per_success: error.map(|_| 5.0),
        }
    }

    #[test]
    fn the_sign_test_is_the_binomial_tail() {
        // Closed forms: P(X ≥ b) for X ~ Bin(b + c, 1/2).
        assert_eq!(sign_test_p(0, 0), 1.0);
        assert_eq!(sign_test_p(5, 0), 1.0 / 32.0);
        assert_eq!(sign_test_p(4, 0), 1.0 / 16.0);
        assert!((sign_test_p(6, 1) - 8.0 / 128.0).abs() < 1e-16);
        assert!((sign_test_p(1, 1) - 0.75).abs() < 1e-16);
        assert!((sign_test_p(0, 3) - 1.0).abs() < 1e-16);
        // Exact rationals (Python: Fraction(sum(comb(n, k) for k in range(b, n + 1)), 2**n)).
        let close = |got: f64, want: f64| (got - want).abs() <= 1e-13 * want;
        assert!(close(sign_test_p(38, 0), 0.5f64.powi(38)));
        assert!(close(sign_test_p(12, 8), 0.251_722_335_815_429_7));
        // n = 200, the most 200 validation targets can tell apart: no overflow or underflow.
        assert!(close(sign_test_p(100, 100), 0.528_174_239_504_628_2));
        assert!(close(sign_test_p(120, 80), 0.002_842_577_998_375_152_7));
        assert!(close(sign_test_p(200, 0), 6.223_015_277_861_142e-61));
    }

    #[test]
    fn the_trained_actor_needs_significantly_more_successes() {
        // Epson LS3 E2 seed 1 of the campaign: 38 targets only the trained actor reaches.
        assert_eq!(choose(38, 0), ActorWeights::Online);
        assert_eq!(choose(5, 0), ActorWeights::Online);
        // One or two targets, or an even split, are a draw: the averaged actor stays.
        assert_eq!(choose(4, 0), ActorWeights::Target);
        assert_eq!(choose(2, 1), ActorWeights::Target);
        assert_eq!(choose(6, 1), ActorWeights::Target);
        assert_eq!(choose(0, 0), ActorWeights::Target);
        assert_eq!(choose(0, 30), ActorWeights::Target);
    }

    #[test]
    fn scores_are_the_prediction_test_s_per_success_means() {
        let rows = [
            crate::train::evaluation::EpisodeRow {
                success: true,
                reward: -1.0,
                length: 4,
                distance: 0.002,
            },
            crate::train::evaluation::EpisodeRow {
                success: false,
                reward: -30.0,
                length: 100,
                distance: 0.3,
            },
            crate::train::evaluation::EpisodeRow {
                success: true,
                reward: -2.0,
                length: 6,
                distance: 0.004,
            },
        ];
        let s = ValidationScore::of(&Scores::of(&rows));
        assert_eq!(s.successes, 2);
        assert!((s.success_rate - 2.0 / 3.0).abs() < 1e-15);
        assert!((s.mean_abs_position_error_per_success.unwrap() - 0.003).abs() < 1e-15);
        assert_eq!(s.mean_episode_length_per_success, Some(5.0));
        let none = ValidationScore::of(&Scores::of(&rows[1..2]));
        assert_eq!(none.mean_abs_position_error_per_success, None);
    }

    #[test]
    fn a_delivery_names_one_of_the_two_actors() {
        let mut d = Delivery {
            actor: "target".into(),
            rule: RULE.into(),
            num_timesteps: 10,
            seed: VALIDATION_SEED,
            targets: VALIDATION_TARGETS,
            online: score(1, Some(0.01)),
            target: score(1, Some(0.01)),
            online_only: 0,
            target_only: 0,
            p_value: 1.0,
        };
        assert_eq!(d.weights(), Ok(ActorWeights::Target));
        d.actor = "best".into();
        let err = d.weights().unwrap_err();
        assert!(err.contains("'actor'") && err.contains("\"best\""), "{err}");
    }
}
