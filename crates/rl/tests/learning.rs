//! Learning smoke tests: each algorithm learns a small goal-conditioned point-reaching task
//! (implemented here, through the `GoalVecEnv` trait) from a seed, within a few thousand updates,
//! and ends far better than it started.

use armgym_rl::{
    default_device, rng_from_seed, Activation, AgentRng, Batch, Ddpg, DdpgConfig, HerConfig,
    HerSampler, NetArch, OffPolicyAlgorithm, ReplayBuffer, Sac, SacConfig, Td3, Td3Config,
    TrainFreq,
};
use armgym_rl::{GoalEnvSpec, GoalObs, GoalVecEnv, StepBuffers};
use rand::Rng;

/// A point in the plane moves by `STEP · a` (a ∈ [−1, 1]²) towards a goal; start and goal
/// uniform in [−0.5, 0.5]². Reward −distance; terminated within `SUCCESS` of the goal;
/// truncated after `HORIZON` steps.
struct PointReach {
    n: usize,
    pos: Vec<[f32; 2]>,
    goal: Vec<[f32; 2]>,
    t: Vec<usize>,
    rng: AgentRng,
}

const STEP: f32 = 0.1;
const SUCCESS: f32 = 0.05;
const HORIZON: usize = 25;

impl PointReach {
    fn new(n: usize) -> Self {
        Self {
            n,
            pos: vec![[0.0; 2]; n],
            goal: vec![[0.0; 2]; n],
            t: vec![0; n],
            rng: rng_from_seed(0),
        }
    }

    fn reset_one(&mut self, i: usize) {
        let mut draw = || {
            [
                self.rng.random_range(-0.5..0.5),
                self.rng.random_range(-0.5..0.5),
            ]
        };
        self.pos[i] = draw();
        self.goal[i] = draw();
        self.t[i] = 0;
    }

    fn write_obs(&self, i: usize, obs: &mut GoalObs) {
        obs.observation[2 * i..2 * i + 2].copy_from_slice(&self.pos[i]);
        obs.achieved_goal[2 * i..2 * i + 2].copy_from_slice(&self.pos[i]);
        obs.desired_goal[2 * i..2 * i + 2].copy_from_slice(&self.goal[i]);
    }
}

fn distance(a: &[f32], b: &[f32]) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

impl GoalVecEnv for PointReach {
    fn spec(&self) -> GoalEnvSpec {
        GoalEnvSpec {
            num_envs: self.n,
            obs_dim: 2,
            goal_dim: 2,
            act_dim: 2,
        }
    }

    fn reset(&mut self, seed: Option<u64>, obs: &mut GoalObs) {
        if let Some(seed) = seed {
            self.rng = rng_from_seed(seed);
        }
        for i in 0..self.n {
            self.reset_one(i);
            self.write_obs(i, obs);
        }
    }

    fn step(&mut self, actions: &[f32], out: &mut StepBuffers) {
        for i in 0..self.n {
            for j in 0..2 {
                self.pos[i][j] += STEP * actions[2 * i + j].clamp(-1.0, 1.0);
            }
            self.t[i] += 1;
            let d = distance(&self.pos[i], &self.goal[i]);
            out.rewards[i] = -d;
            out.terminated[i] = d < SUCCESS;
            out.is_success[i] = d < SUCCESS;
            out.truncated[i] = !out.terminated[i] && self.t[i] >= HORIZON;
            if out.done(i) {
                self.write_obs(i, &mut out.final_obs);
                self.reset_one(i);
            }
            self.write_obs(i, &mut out.obs);
        }
    }

    fn compute_reward(&self, achieved: &[f32], desired: &[f32], out: &mut [f32]) {
        for (i, r) in out.iter_mut().enumerate() {
            *r = -distance(&achieved[2 * i..2 * i + 2], &desired[2 * i..2 * i + 2]);
        }
    }
}

/// Success rate of the deterministic policy over `episodes` episodes (4 copies at a time).
fn evaluate(agent: &mut dyn OffPolicyAlgorithm, episodes: usize, seed: u64) -> f64 {
    let mut env = PointReach::new(4);
    let spec = env.spec();
    let mut obs = GoalObs::for_spec(&spec);
    let mut step = StepBuffers::new(&spec);
    let mut flat = vec![0.0; spec.num_envs * spec.flat_obs_dim()];
    let mut actions = vec![0.0; spec.num_envs * spec.act_dim];
    env.reset(Some(seed), &mut obs);
    let (mut done, mut successes) = (0, 0);
    while done < episodes {
        obs.flatten_into(&mut flat);
        agent.act(&flat, true, &mut actions).expect("sizes");
        env.step(&actions, &mut step);
        for i in 0..spec.num_envs {
            if step.done(i) {
                done += 1;
                successes += usize::from(step.is_success[i]);
            }
        }
        std::mem::swap(&mut obs, &mut step.obs);
    }
    successes as f64 / done as f64
}

/// Collects `steps` vectorised steps, one update per step after `learning_starts`, sampling
/// with HER when `her` is set.
fn train(agent: &mut dyn OffPolicyAlgorithm, steps: usize, her: Option<HerConfig>) {
    let mut env = PointReach::new(4);
    let spec = env.spec();
    let schedule = agent.schedule();
    let mut buffer = ReplayBuffer::new(spec, schedule.buffer_size).expect("valid");
    let mut sampler = her.map(HerSampler::new);
    let mut obs = GoalObs::for_spec(&spec);
    let mut step = StepBuffers::new(&spec);
    let mut flat = vec![0.0; spec.num_envs * spec.flat_obs_dim()];
    let mut actions = vec![0.0; spec.num_envs * spec.act_dim];
    let mut batch = Batch::default();
    let mut rng = rng_from_seed(99);
    env.reset(Some(1), &mut obs);
    for t in 0..steps {
        if t * spec.num_envs < schedule.learning_starts {
            agent.act_random(&mut actions);
        } else {
            obs.flatten_into(&mut flat);
            agent.act(&flat, false, &mut actions).expect("sizes");
        }
        env.step(&actions, &mut step);
        buffer.add(&obs, &actions, &step).expect("sizes");
        std::mem::swap(&mut obs, &mut step.obs);
        if t * spec.num_envs >= schedule.learning_starts {
            match sampler.as_mut() {
                Some(s) => s
                    .sample(
                        &buffer,
                        schedule.batch_size,
                        &mut rng,
                        |a, d, o| env.compute_reward(a, d, o),
                        &mut batch,
                    )
                    .expect("finished episodes"),
                None => buffer
                    .sample(schedule.batch_size, &mut rng, &mut batch)
                    .expect("non-empty"),
            }
            agent.update(&batch).expect("finite losses");
        }
    }
}

fn small_net() -> NetArch {
    NetArch {
        hidden: vec![64, 64],
        activation: Activation::Relu,
    }
}

const SPEC_OBS: usize = 6;
const SPEC_ACT: usize = 2;
/// Vectorised steps of training (4 copies each): 4 000 transitions, ~3 950 updates.
const TRAIN_STEPS: usize = 1000;
const EVAL_EPISODES: usize = 40;

fn assert_learns(agent: &mut dyn OffPolicyAlgorithm, her: Option<HerConfig>) {
    let before = evaluate(agent, EVAL_EPISODES, 1234);
    train(agent, TRAIN_STEPS, her);
    let after = evaluate(agent, EVAL_EPISODES, 1234);
    eprintln!("{}: success {before:.2} → {after:.2}", agent.name());
    assert!(before < 0.3, "{}: untrained success {before}", agent.name());
    assert!(after >= 0.8, "{}: trained success {after}", agent.name());
}

#[test]
fn td3_learns_point_reach() {
    let config = Td3Config {
        gamma: 0.9,
        batch_size: 64,
        learning_starts: 200,
        train_freq: TrainFreq::Steps(1),
        gradient_steps: 1,
        net_arch: small_net(),
        action_noise: Some(0.2),
        tau: 0.01,
        ..Td3Config::default()
    };
    let mut agent = Td3::new(config, SPEC_OBS, SPEC_ACT, 3, &default_device()).expect("valid");
    assert_learns(&mut agent, None);
}

#[test]
fn td3_with_her_learns_point_reach() {
    let config = Td3Config {
        gamma: 0.9,
        batch_size: 64,
        learning_starts: 200,
        train_freq: TrainFreq::Steps(1),
        gradient_steps: 1,
        net_arch: small_net(),
        action_noise: Some(0.2),
        tau: 0.01,
        ..Td3Config::default()
    };
    let mut agent = Td3::new(config, SPEC_OBS, SPEC_ACT, 4, &default_device()).expect("valid");
    assert_learns(&mut agent, Some(HerConfig::default()));
}

#[test]
fn ddpg_learns_point_reach() {
    let config = DdpgConfig {
        gamma: 0.9,
        batch_size: 64,
        learning_starts: 200,
        train_freq: TrainFreq::Steps(1),
        gradient_steps: 1,
        net_arch: small_net(),
        action_noise: Some(0.2),
        tau: 0.01,
        ..DdpgConfig::default()
    };
    let mut agent = Ddpg::new(config, SPEC_OBS, SPEC_ACT, 5, &default_device()).expect("valid");
    assert_learns(&mut agent, None);
}

#[test]
fn sac_learns_point_reach() {
    let config = SacConfig {
        gamma: 0.9,
        batch_size: 64,
        learning_starts: 200,
        learning_rate: 1e-3,
        net_arch: small_net(),
        tau: 0.01,
        ent_coef: armgym_rl::EntCoef::Auto { init: 0.1 },
        ..SacConfig::default()
    };
    let mut agent = Sac::new(config, SPEC_OBS, SPEC_ACT, 6, &default_device()).expect("valid");
    assert_learns(&mut agent, None);
}
