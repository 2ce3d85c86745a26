//! One environment: its state, the step and the reset (THESIS_CODE.md §1.3–§1.5), and
//! [`Env`], a single copy with an explicit reset (no autoreset) for debugging and rollouts.

use crate::config::{EndRule, VelocityObservation};
use crate::spec::EnvSpec;
use crate::{EnvError, ACTION_LEN, OBS_LEN};
use armgym_collision::{
    informed_ik, place_into, self_collision, CollisionScratch, IkFailure, InformedIkOptions,
};
use armgym_kinematics::{fk, link_frames_into, JointVector, Pose};
use nalgebra::{Translation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha12Rng;
use std::sync::Arc;

/// Why an episode ended (or, for [`StepInfo::truncation`], why a step truncated it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EndReason {
    /// The end-effector came strictly within the success distance of the target
    /// (terminated).
    Success,
    /// The commanded position lay outside the Search box: no motion, truncated.
    OutsideSearch,
    /// IK did not converge at some waypoint within the iteration limit.
    NotConverged,
    /// IK did not converge with a joint limit blocking its last update.
    JointLimit,
    /// IK met a non-finite value (e.g. a NaN action).
    Numerical,
    /// The IK solution is singular (σ_min below the threshold).
    Singular,
    /// The IK solution (or, in swept mode, a sample along the motion) collides with the robot
    /// itself.
    SelfCollision,
    /// The IK solution (or a swept sample) touches the obstacle.
    Obstacle,
    /// The step limit was reached.
    TimeLimit,
}

impl EndReason {
    /// Every reason, in declaration order (index = `self as usize`).
    pub const ALL: [EndReason; 9] = [
        EndReason::Success,
        EndReason::OutsideSearch,
        EndReason::NotConverged,
        EndReason::JointLimit,
        EndReason::Numerical,
        EndReason::Singular,
        EndReason::SelfCollision,
        EndReason::Obstacle,
        EndReason::TimeLimit,
    ];

    /// A short stable name for logs and CSV: `success`, `outside_search`, `not_converged`,
    /// `joint_limit`, `numerical`, `singular`, `self_collision`, `obstacle`, `time_limit`.
    pub fn name(&self) -> &'static str {
        match self {
            EndReason::Success => "success",
            EndReason::OutsideSearch => "outside_search",
            EndReason::NotConverged => "not_converged",
            EndReason::JointLimit => "joint_limit",
            EndReason::Numerical => "numerical",
            EndReason::Singular => "singular",
            EndReason::SelfCollision => "self_collision",
            EndReason::Obstacle => "obstacle",
            EndReason::TimeLimit => "time_limit",
        }
    }

    /// The truncation reason of a rejected IK step.
    pub fn of_ik_failure(f: &IkFailure) -> EndReason {
        match f {
            IkFailure::NotConverged => EndReason::NotConverged,
            IkFailure::JointLimit => EndReason::JointLimit,
            IkFailure::Numerical => EndReason::Numerical,
            IkFailure::Singular => EndReason::Singular,
            IkFailure::SelfCollision { .. } => EndReason::SelfCollision,
            IkFailure::Obstacle { .. } => EndReason::Obstacle,
        }
    }
}

/// What a step reports besides observation, reward and the two flags.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StepInfo {
    /// Distance to the target strictly below the success distance (the thesis's
    /// `info['is_success']`), also when success does not terminate; false on a step that
    /// fails under a terminating rule (`collision` or `failure` = `"terminate"`), whatever the
    /// distance.
    pub is_success: bool,
    /// Why the step truncated the episode, or the failure that terminated it (with
    /// `collision` or `failure` = `"terminate"`); `None` when neither. Never [`EndReason::Success`]. A step
    /// can be both terminated and truncated (an IK step that failed but still ended within the
    /// success distance), as in the thesis's code.
    pub truncation: Option<EndReason>,
    /// The truncation came from a swept sample along the motion, not from its end.
    pub swept: bool,
    /// Distance from the end-effector to the target after the step (m).
    pub distance: f64,
    /// LM updates the step's IK took (0 when it did not solve).
    pub ik_iterations: u32,
    /// Steps of the episode so far, this one included.
    pub episode_length: u32,
    /// Sum of the episode's rewards so far, this step's included (f64).
    pub episode_return: f64,
}

impl StepInfo {
    /// How the episode ended at this step, if it did: [`EndReason::Success`] when the step
    /// terminated it within the success distance, else the failure or truncation reason (a
    /// failure that terminates, with `collision` or `failure` = `"terminate"`, names itself).
    pub fn end_reason(&self, terminated: bool) -> Option<EndReason> {
        if terminated && (self.is_success || self.truncation.is_none()) {
            Some(EndReason::Success)
        } else {
            self.truncation
        }
    }
}

/// The state of one environment: joints, end-effector position and velocity, target, step
/// count, return, its random stream and its collision scratch. Plain data, no heap.
#[derive(Clone, Debug)]
pub struct EnvState {
    pub(crate) q: JointVector,
    pub(crate) p: Vector3<f64>,
    pub(crate) v: Vector3<f64>,
    pub(crate) goal: Vector3<f64>,
    pub(crate) steps: u32,
    pub(crate) ret: f64,
    pub(crate) rng: EnvRng,
    pub(crate) scratch: CollisionScratch,
}

/// The random stream of one environment: ChaCha12, the algorithm of rand 0.9's `StdRng`
/// (which it used before; the streams are identical), named directly so that its position can
/// be saved in a checkpoint and the stream does not change with a `rand` release.
pub type EnvRng = ChaCha12Rng;

/// The random stream of environment `index` of a batch seeded with `seed`: ChaCha12 keyed by
/// both, so streams are independent and do not depend on how environments are spread over
/// threads.
pub fn env_rng(seed: u64, index: u64) -> EnvRng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&index.to_le_bytes());
    key[16..24].copy_from_slice(b"armgymE1");
    EnvRng::from_seed(key)
}

/// Result of one step, before autoreset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Outcome {
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
    pub info: StepInfo,
}

impl EnvState {
    /// A state at the task's home with target at the origin, to be reset.
    pub(crate) fn new(spec: &EnvSpec, rng: EnvRng) -> EnvState {
        EnvState {
            q: spec.task().home,
            p: spec.home_position(),
            v: Vector3::zeros(),
            goal: Vector3::zeros(),
            steps: 0,
            ret: 0.0,
            rng,
            scratch: CollisionScratch::default(),
        }
    }

    /// Reset (thesis `reset`): target uniform in the Target box, joints to the home.
    pub(crate) fn reset(&mut self, spec: &EnvSpec) {
        let b = &spec.task().target;
        let mut g = Vector3::zeros();
        for i in 0..3 {
            g[i] = if b.max[i] > b.min[i] {
                self.rng.random_range(b.min[i]..=b.max[i])
            } else {
                b.min[i]
            };
        }
        self.reset_to(spec, g);
    }

    /// Reset with a given target.
    pub(crate) fn reset_to(&mut self, spec: &EnvSpec, goal: Vector3<f64>) {
        self.q = spec.task().home;
        self.p = spec.home_position();
        self.v = Vector3::zeros();
        self.goal = goal;
        self.steps = 0;
        self.ret = 0.0;
    }

    /// Writes the observation into `out` (at least [`OBS_LEN`] values).
    #[inline]
    pub(crate) fn observe(&self, spec: &EnvSpec, out: &mut [f32]) {
        spec.encode(&self.p, &self.v, &self.goal, out);
    }

    /// One step (thesis `step`), in the code's order: clip, command, Search-box test, informed
    /// IK warm-started from the current joints, move to the IK result (also when it failed),
    /// swept checks (when on), observation from FK of the new joints, reward, success, limits.
    pub(crate) fn step(&mut self, spec: &EnvSpec, action: &[f32]) -> Outcome {
        let cfg = spec.config();
        let mut a = Vector3::zeros();
        for i in 0..3 {
            a[i] = f64::from(action[i].clamp(-1.0, 1.0));
        }
        let p0 = self.p;
        let cmd = p0 + a * cfg.step_size;
        let mut truncation: Option<EndReason>;
        let mut swept = false;
        let mut iterations = 0u32;
        if !cmd.iter().all(|v| v.is_finite()) {
            // A NaN action: nothing can be solved, the arm stays.
            truncation = Some(EndReason::Numerical);
            self.v = Vector3::zeros();
        } else if !spec.task().search.contains(&cmd) {
            truncation = Some(EndReason::OutsideSearch);
            self.v = Vector3::zeros();
        } else {
            let target = Pose::from_parts(Translation3::from(cmd), *spec.home_rotation());
            let q0 = self.q;
            match informed_ik(
                spec.robot(),
                spec.model(),
                spec.obstacles(),
                &target,
                &q0,
                spec.ik_options(),
                &mut self.scratch,
            ) {
                Ok(r) => {
                    iterations = u32::try_from(r.ik.iterations).unwrap_or(u32::MAX);
                    if r.ik.q.iter().all(|v| v.is_finite()) {
                        self.q = r.ik.q;
                    }
                    truncation = r.failure.as_ref().map(EndReason::of_ik_failure);
                }
                // Unreachable once the spec is built (joint count and options are checked);
                // reported as a numerical failure rather than a panic.
                Err(_) => truncation = Some(EndReason::Numerical),
            }
            if truncation.is_none() && !spec.sweep_fractions().is_empty() {
                if let Some(r) = self.sweep(spec, &q0) {
                    truncation = Some(r);
                    swept = true;
                }
            }
            self.p = fk(spec.robot(), &self.q)
                .map(|f| f.translation.vector)
                .unwrap_or(p0);
            self.v = match cfg.velocity {
                VelocityObservation::Mean => (self.p - p0) / cfg.step_duration,
                VelocityObservation::Final => Vector3::zeros(),
            };
        }
        self.steps += 1;
        let distance = (self.p - self.goal).norm();
        // A failure (collision, refused IK step, leaving the box) ends the episode by its rule.
        let (rule, penalty) = truncation.map_or((EndRule::Truncate, 0.0), |r| spec.end_rule(r));
        let reward = spec.reward(&self.p, &self.goal) - penalty;
        let failure_terminates = rule == EndRule::Terminate;
        // Under a terminating rule a failing step is a failure even where it ends within the
        // success distance (an arm that touches the sphere at the target has not reached it);
        // the thesis's truncation keeps its code's `is_success`, the distance alone.
        let is_success = distance < cfg.success_distance && !failure_terminates;
        let terminated = (cfg.terminate_on_success && is_success) || failure_terminates;
        if truncation.is_none() && self.steps >= cfg.max_steps {
            truncation = Some(EndReason::TimeLimit);
        }
        self.ret += reward;
        Outcome {
            reward,
            terminated,
            truncated: truncation.is_some() && !failure_terminates,
            info: StepInfo {
                is_success,
                truncation,
                swept,
                distance,
                ik_iterations: iterations,
                episode_length: self.steps,
                episode_return: self.ret,
            },
        }
    }

    /// Collision checks at the swept samples between `q0` and the current joints: the first
    /// self-collision or obstacle contact along the motion.
    fn sweep(&mut self, spec: &EnvSpec, q0: &JointVector) -> Option<EndReason> {
        let robot = spec.robot();
        let model = spec.model();
        let opts: &InformedIkOptions = spec.ik_options();
        let q1 = self.q;
        let mut q = q1;
        for &s in spec.sweep_fractions() {
            for i in 0..q.len() {
                q[i] = q0[i] + s * (q1[i] - q0[i]);
            }
            if link_frames_into(robot, &q, &mut self.scratch.frames).is_err() {
                return Some(EndReason::Numerical);
            }
            place_into(robot, model, &self.scratch.frames, &mut self.scratch.placed);
            if opts.check_self_collision
                && self_collision(&self.scratch.placed, &model.pairs).is_some()
            {
                return Some(EndReason::SelfCollision);
            }
            if opts.check_obstacles && spec.obstacles().collides(&self.scratch.placed).is_some() {
                return Some(EndReason::Obstacle);
            }
        }
        None
    }
}

/// One step's results from [`Env::step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The observation after the step (no autoreset: the episode's own).
    pub obs: [f32; OBS_LEN],
    /// The reward.
    pub reward: f32,
    /// The episode ended by success.
    pub terminated: bool,
    /// The episode was cut short (see `info.truncation`).
    pub truncated: bool,
    /// Success flag, truncation reason, distance, IK iterations, episode length and return.
    pub info: StepInfo,
}

/// A single environment with an explicit reset (stepping past the end of an episode simply
/// goes on from where it is; call [`Env::reset`]). For batches use [`crate::VecEnv`], which
/// steps the same code.
#[derive(Clone, Debug)]
pub struct Env {
    spec: Arc<EnvSpec>,
    state: EnvState,
}

impl Env {
    /// Environment `index` of a batch seeded with `seed` (the same random stream as
    /// environment `index` of a [`crate::VecEnv`] with that seed), reset.
    pub fn new(spec: Arc<EnvSpec>, seed: u64, index: u64) -> Env {
        let mut state = EnvState::new(&spec, env_rng(seed, index));
        state.reset(&spec);
        Env { spec, state }
    }

    /// The definition.
    pub fn spec(&self) -> &Arc<EnvSpec> {
        &self.spec
    }

    /// Starts an episode: a new target drawn uniformly from the Target box, joints at the
    /// home. Returns the first observation.
    pub fn reset(&mut self) -> [f32; OBS_LEN] {
        self.state.reset(&self.spec);
        self.observation()
    }

    /// Starts an episode with a given target (m) (the thesis's fixed `T`).
    pub fn reset_with_target(&mut self, goal: [f64; 3]) -> [f32; OBS_LEN] {
        self.state.reset_to(&self.spec, Vector3::from(goal));
        self.observation()
    }

    /// Puts the environment in a constructed state: joints `q` (the end-effector follows by
    /// FK), target `goal` (m), step count `steps`, zero velocity. For tests and debugging.
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when `q` has the wrong length.
    pub fn set_state(&mut self, q: &[f64], goal: [f64; 3], steps: u32) -> Result<(), EnvError> {
        let n = self.spec.robot().dof();
        crate::spec::check_len("q", q.len(), n)?;
        let q = JointVector::from_slice(q).unwrap_or(JointVector::zeros(n));
        self.state.p = fk(self.spec.robot(), &q)?.translation.vector;
        self.state.q = q;
        self.state.v = Vector3::zeros();
        self.state.goal = Vector3::from(goal);
        self.state.steps = steps;
        Ok(())
    }

    /// One step with action `a` ∈ [−1, 1]³ (clipped).
    pub fn step(&mut self, a: [f32; ACTION_LEN]) -> Step {
        let o = self.state.step(&self.spec, &a);
        Step {
            obs: self.observation(),
            reward: o.reward as f32,
            terminated: o.terminated,
            truncated: o.truncated,
            info: o.info,
        }
    }

    /// The current observation.
    pub fn observation(&self) -> [f32; OBS_LEN] {
        let mut o = [0.0; OBS_LEN];
        self.state.observe(&self.spec, &mut o);
        o
    }

    /// Joint configuration.
    pub fn joints(&self) -> &[f64] {
        &self.state.q
    }
    /// End-effector position (m) (f64).
    pub fn position(&self) -> [f64; 3] {
        self.state.p.into()
    }
    /// Target (m) (f64).
    pub fn goal(&self) -> [f64; 3] {
        self.state.goal.into()
    }
    /// Steps taken in this episode.
    pub fn steps(&self) -> u32 {
        self.state.steps
    }
}
