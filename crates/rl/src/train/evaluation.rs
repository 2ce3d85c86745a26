//! Evaluation (SB3's `evaluate_policy` and the thesis's prediction test, THESIS_CODE §2.3):
//! one episode per environment copy on fresh targets ([`evaluate`], [`evaluate_with`] for any
//! policy), the prediction test's figures of a set of episodes ([`Scores`]), and one episode
//! of a single environment towards a given target with its end-effector path
//! ([`run_episode`], the static-target test of §2.4).

use serde::{Deserialize, Serialize};

use armgym_env::Env;

use crate::algorithms::OffPolicyAlgorithm;
use crate::goal_env::reach::ReachVecEnv;
use crate::goal_env::{GoalObs, GoalVecEnv, StepBuffers};

/// An environment whose episodes can be scored in metres.
pub trait EpisodeEnv: GoalVecEnv {
    /// Distance from achieved to desired goal (m) at copy `i`'s last step.
    fn last_distance(&self, i: usize) -> f64;
}

impl EpisodeEnv for ReachVecEnv {
    fn last_distance(&self, i: usize) -> f64 {
        self.last_info()[i].distance
    }
}

/// One evaluated episode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// `is_success` at the end.
    pub success: bool,
    /// Σ reward.
    pub reward: f64,
    /// Steps.
    pub length: u32,
    /// Distance to the target at the last step (m).
    pub distance: f64,
}

/// How [`evaluate`] acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalActions {
    /// The deterministic policy ([`crate::Agent::act`] with `deterministic`): SB3's
    /// `EvalCallback`, the periodic evaluation during training.
    Deterministic,
    /// SB3's `predict` default ([`crate::Agent::act_predict`]): what the thesis's prediction
    /// test did (THESIS_CODE §2.3). Differs from `Deterministic` only for SAC, which samples.
    Predict,
}

impl EvalActions {
    /// Its name in the JSON of `armgym eval` and `armgym predict`: `"deterministic"` or
    /// `"predict"`.
    pub fn name(self) -> &'static str {
        match self {
            EvalActions::Deterministic => "deterministic",
            EvalActions::Predict => "predict",
        }
    }

    /// Whether the policy gives its mean action.
    pub fn is_deterministic(self) -> bool {
        self == EvalActions::Deterministic
    }
}

/// Runs one episode on every copy of `env` (reset with `seed`), acting as `how` says, and
/// returns the rows, copy order.
pub fn evaluate<E: EpisodeEnv + ?Sized>(
    agent: &mut dyn OffPolicyAlgorithm,
    env: &mut E,
    seed: u64,
    how: EvalActions,
) -> crate::Result<Vec<EpisodeRow>> {
    evaluate_with(env, seed, &mut |flat, actions| match how {
        EvalActions::Deterministic => agent.act(flat, true, actions),
        EvalActions::Predict => agent.act_predict(flat, actions),
    })
}

/// A policy as [`evaluate_with`] calls it: N flat observation rows in, N action rows out.
pub type PolicyFn<'a> = dyn FnMut(&[f32], &mut [f32]) -> crate::Result<()> + 'a;

/// [`evaluate`] with any policy: `act(flat_obs, actions)` gets the N flat observation rows
/// (observation, achieved goal, desired goal) of all copies — those already finished
/// included, whose actions are ignored — and writes N action rows. The first error of `act`
/// ends the evaluation. Scripted yardsticks (a straight-line controller) are scored on
/// exactly the targets a trained policy gets with the same `seed`.
pub fn evaluate_with<E: EpisodeEnv + ?Sized>(
    env: &mut E,
    seed: u64,
    act: &mut PolicyFn<'_>,
) -> crate::Result<Vec<EpisodeRow>> {
    let spec = env.spec();
    let n = spec.num_envs;
    let mut obs = GoalObs::for_spec(&spec);
    let mut out = StepBuffers::new(&spec);
    env.reset(Some(seed), &mut obs);
    let mut flat = vec![0.0; n * spec.flat_obs_dim()];
    let mut actions = vec![0.0; n * spec.act_dim];
    let mut rows: Vec<Option<EpisodeRow>> = vec![None; n];
    let mut ret = vec![0.0f64; n];
    let mut len = vec![0u32; n];
    while rows.iter().any(Option::is_none) {
        obs.flatten_into(&mut flat);
        act(&flat, &mut actions)?;
        env.step(&actions, &mut out);
        for i in 0..n {
            if rows[i].is_some() {
                continue;
            }
            ret[i] += f64::from(out.rewards[i]);
            len[i] += 1;
            if out.done(i) {
                rows[i] = Some(EpisodeRow {
                    success: out.is_success[i],
                    reward: ret[i],
                    length: len[i],
                    distance: env.last_distance(i),
                });
            }
        }
        obs.clone_from(&out.obs);
    }
    Ok(rows.into_iter().map(|r| r.expect("all done")).collect())
}

/// The prediction test's figures of one set of episodes (THESIS_CODE §2.3): the thesis's
/// (sums over the *successful* episodes divided by the number of targets), per success, and
/// over all episodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scores {
    /// Episodes (targets).
    pub targets: f64,
    /// Successful episodes.
    pub successes: usize,
    /// Σ reward over the successful episodes.
    pub reward: f64,
    /// Σ length over the successful episodes.
    pub length: f64,
    /// Σ final distance (absolute position error, m) over the successful episodes.
    pub ape: f64,
    /// Σ reward over all episodes.
    pub reward_all: f64,
    /// Σ length over all episodes.
    pub length_all: f64,
    /// Σ final distance over all episodes.
    pub distance_all: f64,
}

impl Scores {
    /// The figures of `rows` (at least one, or every mean is NaN).
    pub fn of(rows: &[EpisodeRow]) -> Self {
        let ok: Vec<_> = rows.iter().filter(|r| r.success).collect();
        // `+ 0.0`: an empty float sum is −0.0, which would print as "-0.0" with no successes.
        let sum = |f: &dyn Fn(&EpisodeRow) -> f64| ok.iter().map(|r| f(r)).sum::<f64>() + 0.0;
        Self {
            targets: rows.len() as f64,
            successes: ok.len(),
            reward: sum(&|r| r.reward),
            length: sum(&|r| f64::from(r.length)),
            ape: sum(&|r| r.distance),
            reward_all: rows.iter().map(|r| r.reward).sum::<f64>(),
            length_all: rows.iter().map(|r| f64::from(r.length)).sum::<f64>(),
            distance_all: rows.iter().map(|r| r.distance).sum::<f64>(),
        }
    }

    /// SB3's `EvalCallback` means over all episodes: success rate, reward, episode length and
    /// final distance (m) — what the periodic evaluation logs.
    pub fn means(&self) -> (f64, f64, f64, f64) {
        let n = self.targets;
        (
            self.successes as f64 / n,
            self.reward_all / n,
            self.length_all / n,
            self.distance_all / n,
        )
    }

    /// Adds the figures to a JSON object: the thesis's (sums over the successes divided by
    /// the targets), per success (null without successes), and over all episodes.
    pub fn write_into(&self, json: &mut serde_json::Value) {
        let (n, k) = (self.targets, self.successes as f64);
        let per = |s: f64| if k > 0.0 { s / k } else { f64::NAN };
        let fields = [
            ("success_rate", k / n),
            ("mean_reward", self.reward / n),
            ("mean_episode_length", self.length / n),
            ("mean_abs_position_error", self.ape / n),
            ("mean_reward_per_success", per(self.reward)),
            ("mean_episode_length_per_success", per(self.length)),
            ("mean_abs_position_error_per_success", per(self.ape)),
            ("mean_reward_all", self.reward_all / n),
            ("mean_episode_length_all", self.length_all / n),
        ];
        json["successes"] = self.successes.into();
        for (key, value) in fields {
            // serde_json writes a NaN as null.
            json[key] = value.into();
        }
    }

    /// The thesis's table row: `| dir | name | success rate | reward | length | APE |`.
    pub fn markdown_row(&self, dir: &str, name: &str) -> String {
        let n = self.targets;
        format!(
            "| {dir} | {name} | {:.2} | {:.3} | {:.2} | {:.4} |",
            self.successes as f64 / n,
            self.reward / n,
            self.length / n,
            self.ape / n
        )
    }
}

/// One episode of a single environment ([`run_episode`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Episode {
    /// End-effector positions (m) after reset and after every step.
    pub path: Vec<[f64; 3]>,
    /// Joint configurations after reset and after every step (one per path point).
    pub joints: Vec<Vec<f64>>,
    /// Steps taken.
    pub steps: u32,
    /// `is_success` at the last step.
    pub success: bool,
    /// Σ reward.
    pub reward: f64,
    /// Distance to the target at the last step (m).
    pub final_distance: f64,
    /// Why the episode ended (`EndReason::name`), when the environment gives one.
    pub end_reason: Option<&'static str>,
}

/// Runs one episode of `env` towards `target` (m), acting with the policy's mean action when
/// `deterministic`, else as SB3's `predict` default ([`crate::Agent::act_predict`]: SAC
/// samples, DDPG and TD3 are deterministic either way), until the environment terminates or
/// truncates it (at its `max_steps`).
///
/// # Errors
/// The agent's error (an observation of the wrong size).
pub fn run_episode(
    agent: &mut dyn OffPolicyAlgorithm,
    env: &mut Env,
    target: [f64; 3],
    deterministic: bool,
) -> crate::Result<Episode> {
    let mut obs = env.reset_with_target(target);
    let mut path = vec![env.position()];
    let mut joints = vec![env.joints().to_vec()];
    let mut action = [0.0f32; armgym_env::ACTION_LEN];
    let max_steps = env.spec().config().max_steps;
    let start = env.position();
    let mut ep = Episode {
        path: Vec::new(),
        joints: Vec::new(),
        steps: 0,
        success: false,
        reward: 0.0,
        final_distance: (0..3)
            .map(|k| (start[k] - target[k]).powi(2))
            .sum::<f64>()
            .sqrt(),
        end_reason: None,
    };
    // The environment truncates at max_steps (≥ 1); the bound only guards the loop.
    while ep.steps <= max_steps {
        if deterministic {
            agent.act(&obs, true, &mut action)?;
        } else {
            agent.act_predict(&obs, &mut action)?;
        }
        let step = env.step(action);
        path.push(env.position());
        joints.push(env.joints().to_vec());
        ep.steps += 1;
        ep.reward += f64::from(step.reward);
        ep.success = step.info.is_success;
        ep.final_distance = step.info.distance;
        obs = step.obs;
        if step.terminated || step.truncated {
            ep.end_reason = step.info.end_reason(step.terminated).map(|r| r.name());
            break;
        }
    }
    ep.path = path;
    ep.joints = joints;
    Ok(ep)
}

/// `n` episodes of `spec`'s environment, episode i towards the first target of environment i
/// of a batch seeded with `seed` — the targets [`evaluate`] gives the same episodes with that
/// seed — each run by [`run_episode`] (`deterministic` as there).
///
/// # Errors
/// The agent's error (an observation of the wrong size).
pub fn record_episodes(
    agent: &mut dyn OffPolicyAlgorithm,
    spec: &std::sync::Arc<armgym_env::EnvSpec>,
    seed: u64,
    n: usize,
    deterministic: bool,
) -> crate::Result<Vec<Episode>> {
    (0..n as u64)
        .map(|i| {
            let mut env = Env::new(spec.clone(), seed, i);
            let target = env.goal();
            run_episode(agent, &mut env, target, deterministic)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(success: bool, reward: f64, length: u32, distance: f64) -> EpisodeRow {
        EpisodeRow {
            success,
            reward,
            length,
            distance,
        }
    }

    #[test]
    fn scores_divide_the_successes_sums_by_the_targets() {
        let rows = [
            row(true, -2.0, 4, 0.001),
            row(false, -10.0, 50, 0.2),
            row(true, -3.0, 6, 0.003),
            row(false, -8.0, 50, 0.1),
        ];
        let s = Scores::of(&rows);
        assert_eq!(s.successes, 2);
        let mut json = serde_json::json!({});
        s.write_into(&mut json);
        assert_eq!(json["success_rate"], 0.5);
        assert_eq!(json["mean_reward"], -5.0 / 4.0);
        assert_eq!(json["mean_episode_length"], 10.0 / 4.0);
        assert_eq!(json["mean_reward_per_success"], -2.5);
        assert_eq!(json["mean_episode_length_all"], 110.0 / 4.0);
        assert_eq!(
            s.means(),
            (
                0.5,
                -23.0 / 4.0,
                110.0 / 4.0,
                (0.001 + 0.2 + 0.003 + 0.1) / 4.0
            )
        );
        assert_eq!(
            s.markdown_row("d", "TD3"),
            "| d | TD3 | 0.50 | -1.250 | 2.50 | 0.0010 |"
        );
        // No success: the per-success figures are null, the thesis's figures 0 (not −0).
        let none = Scores::of(&rows[1..2]);
        let mut json = serde_json::json!({});
        none.write_into(&mut json);
        assert!(json["mean_reward_per_success"].is_null());
        assert_eq!(
            none.markdown_row("d", "x"),
            "| d | x | 0.00 | 0.000 | 0.00 | 0.0000 |"
        );
    }
}
