//! The replay buffer: preallocated struct of arrays, N parallel environments interleaved.
//!
//! Storage is SB3's two-dimensional layout flattened: each call to [`ReplayBuffer::add`] stores
//! one transition per environment at one *position*, and row `position · N + env` holds that
//! environment's transition. Capacity is `positions · N` transitions with
//! `positions = capacity / N` (SB3 `buffer_size // n_envs`). When full, the oldest position is
//! overwritten.
//!
//! Stored per transition: the observation parts (`observation`, `achieved_goal`,
//! `desired_goal`) before and after, the action, the reward, `terminated` and `truncated`
//! apart, and the episode it belongs to (start position and length, per environment), so that
//! [`crate::buffers::her`] can relabel goals with others from the same episode. An episode's length is
//! known once it ends; until then its transitions are not used for hindsight relabelling.
//!
//! Targets bootstrap through truncation: [`Batch::terminated`] is the only "done" the agents
//! see (SB3 `handle_timeout_termination = True`).

use rand::Rng;

use crate::error::{check_len, Result, RlError};
use crate::goal_env::{flat_dim, flatten_row, GoalEnvSpec, GoalObs, StepBuffers};

/// A sampled minibatch: flat observations (layout of [`crate::goal_env::flatten_row`]) and the
/// rest, row-major, preallocated by [`Batch::new`] and refilled by each sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// Number of transitions.
    pub len: usize,
    /// Length of a flat observation.
    pub obs_dim: usize,
    /// Length of an action.
    pub act_dim: usize,
    /// `len × obs_dim`: flat observation `s`.
    pub obs: Vec<f32>,
    /// `len × act_dim`: action `a`.
    pub actions: Vec<f32>,
    /// `len`: reward `r`.
    pub rewards: Vec<f32>,
    /// `len × obs_dim`: flat next observation `s'` (the final observation where the episode
    /// ended there).
    pub next_obs: Vec<f32>,
    /// `len`: 1.0 where `s'` is terminal (no bootstrapping), else 0.0. Truncation is not
    /// terminal.
    pub terminated: Vec<f32>,
    /// `len`: the buffer row each transition came from.
    pub indices: Vec<usize>,
    /// `len`: for a transition whose goal was relabelled, the buffer row whose next achieved
    /// goal became its desired goal; `None` for a transition as stored.
    pub goal_source: Vec<Option<usize>>,
}

impl Batch {
    /// An empty batch with room for `len` transitions of the given sizes.
    pub fn new(len: usize, obs_dim: usize, act_dim: usize) -> Self {
        let mut batch = Self {
            obs_dim,
            act_dim,
            ..Default::default()
        };
        batch.resize(len);
        batch
    }

    /// Resizes every array for `len` transitions (no allocation when `len` does not grow).
    pub fn resize(&mut self, len: usize) {
        self.len = len;
        self.obs.resize(len * self.obs_dim, 0.0);
        self.next_obs.resize(len * self.obs_dim, 0.0);
        self.actions.resize(len * self.act_dim, 0.0);
        self.rewards.resize(len, 0.0);
        self.terminated.resize(len, 0.0);
        self.indices.resize(len, 0);
        self.goal_source.resize(len, None);
    }
}

/// Format 2: only the filled rows are stored (format 1 stored the whole capacity).
const REPLAY_MAGIC: &[u8; 8] = b"ARMGYMR2";

/// Preallocated replay storage for N interleaved environments.
#[derive(Clone, Debug)]
pub struct ReplayBuffer {
    spec: GoalEnvSpec,
    positions: usize,
    pos: usize,
    full: bool,
    observation: Vec<f32>,
    achieved_goal: Vec<f32>,
    desired_goal: Vec<f32>,
    next_observation: Vec<f32>,
    next_achieved_goal: Vec<f32>,
    next_desired_goal: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    /// Per row: the position at which its episode started.
    ep_start: Vec<usize>,
    /// Per row: the length of its episode, 0 while the episode is running (or was cut by
    /// overwriting).
    ep_length: Vec<usize>,
    /// Per environment: where the running episode started and how many transitions it has.
    current_start: Vec<usize>,
    current_len: Vec<usize>,
}

impl ReplayBuffer {
    /// A buffer for environments of `spec` holding `capacity` transitions in all
    /// (`capacity / N` per environment, at least 1). SB3 default capacity: 10⁶.
    pub fn new(spec: GoalEnvSpec, capacity: usize) -> Result<Self> {
        if spec.num_envs == 0 {
            return Err(RlError::Config(
                "replay buffer: num_envs must be at least 1".into(),
            ));
        }
        let positions = (capacity / spec.num_envs).max(1);
        let rows = positions * spec.num_envs;
        let (o, g, a) = (spec.obs_dim, spec.goal_dim, spec.act_dim);
        Ok(Self {
            spec,
            positions,
            pos: 0,
            full: false,
            observation: vec![0.0; rows * o],
            achieved_goal: vec![0.0; rows * g],
            desired_goal: vec![0.0; rows * g],
            next_observation: vec![0.0; rows * o],
            next_achieved_goal: vec![0.0; rows * g],
            next_desired_goal: vec![0.0; rows * g],
            actions: vec![0.0; rows * a],
            rewards: vec![0.0; rows],
            terminated: vec![false; rows],
            truncated: vec![false; rows],
            ep_start: vec![0; rows],
            ep_length: vec![0; rows],
            current_start: vec![0; spec.num_envs],
            current_len: vec![0; spec.num_envs],
        })
    }

    /// The environment sizes.
    pub fn spec(&self) -> GoalEnvSpec {
        self.spec
    }

    /// Positions per environment (`capacity / N`).
    pub fn positions(&self) -> usize {
        self.positions
    }

    /// Total capacity in transitions.
    pub fn capacity(&self) -> usize {
        self.positions * self.spec.num_envs
    }

    /// Number of transitions stored.
    pub fn len(&self) -> usize {
        self.filled_positions() * self.spec.num_envs
    }

    /// Whether nothing is stored yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the buffer has wrapped around at least once.
    pub fn is_full(&self) -> bool {
        self.full
    }

    /// The next position to be written.
    pub fn position(&self) -> usize {
        self.pos
    }

    fn filled_positions(&self) -> usize {
        if self.full {
            self.positions
        } else {
            self.pos
        }
    }

    /// Stores one vectorised step: for every environment *i*, the transition from row *i* of
    /// `obs` under row *i* of `actions` to [`StepBuffers::next_obs_of`]`(i)` (the final
    /// observation where the episode ended), with its reward, `terminated` and `truncated`.
    /// Episodes that end here get their lengths recorded for hindsight relabelling.
    pub fn add(&mut self, obs: &GoalObs, actions: &[f32], step: &StepBuffers) -> Result<()> {
        let GoalEnvSpec {
            num_envs: n,
            obs_dim: o,
            goal_dim: g,
            act_dim: a,
        } = self.spec;
        check_len("replay add: observation", n * o, obs.observation.len())?;
        check_len("replay add: achieved_goal", n * g, obs.achieved_goal.len())?;
        check_len("replay add: desired_goal", n * g, obs.desired_goal.len())?;
        check_len("replay add: actions", n * a, actions.len())?;
        check_len("replay add: rewards", n, step.rewards.len())?;
        check_len(
            "replay add: next observation",
            n * o,
            step.obs.observation.len(),
        )?;
        check_len(
            "replay add: final observation",
            n * o,
            step.final_obs.observation.len(),
        )?;

        for env in 0..n {
            let row = self.pos * n + env;
            // Overwriting a transition of a finished episode: that episode can no longer be
            // relabelled whole, so none of it is.
            if self.ep_length[row] > 0 {
                self.invalidate_episode(env, self.ep_start[row], self.ep_length[row]);
            }
            self.ep_start[row] = self.current_start[env];
            self.ep_length[row] = 0;

            let next = step.next_obs_of(env);
            self.observation[row * o..(row + 1) * o].copy_from_slice(obs.observation_row(env));
            self.achieved_goal[row * g..(row + 1) * g].copy_from_slice(obs.achieved_row(env));
            self.desired_goal[row * g..(row + 1) * g].copy_from_slice(obs.desired_row(env));
            self.next_observation[row * o..(row + 1) * o]
                .copy_from_slice(next.observation_row(env));
            self.next_achieved_goal[row * g..(row + 1) * g].copy_from_slice(next.achieved_row(env));
            self.next_desired_goal[row * g..(row + 1) * g].copy_from_slice(next.desired_row(env));
            self.actions[row * a..(row + 1) * a].copy_from_slice(&actions[env * a..(env + 1) * a]);
            self.rewards[row] = step.rewards[env];
            self.terminated[row] = step.terminated[env];
            self.truncated[row] = step.truncated[env];
            self.current_len[env] += 1;
        }

        self.pos += 1;
        if self.pos == self.positions {
            self.pos = 0;
            self.full = true;
        }

        for env in 0..n {
            if step.done(env) {
                let (start, len) = (self.current_start[env], self.current_len[env]);
                // An episode longer than the buffer lost its beginning: never relabelled.
                if len <= self.positions {
                    for k in 0..len {
                        let p = (start + k) % self.positions;
                        self.ep_length[p * n + env] = len;
                    }
                }
                self.current_start[env] = self.pos;
                self.current_len[env] = 0;
            }
        }
        Ok(())
    }

    fn invalidate_episode(&mut self, env: usize, start: usize, len: usize) {
        let n = self.spec.num_envs;
        for k in 0..len {
            let p = (start + k) % self.positions;
            self.ep_length[p * n + env] = 0;
        }
    }

    /// Samples `batch_size` stored transitions uniformly (with replacement) into `out`.
    pub fn sample<R: Rng + ?Sized>(
        &self,
        batch_size: usize,
        rng: &mut R,
        out: &mut Batch,
    ) -> Result<()> {
        let rows = self.len();
        if rows == 0 {
            return Err(RlError::EmptyBuffer("nothing stored yet"));
        }
        self.prepare(batch_size, out)?;
        for b in 0..batch_size {
            let row = rng.random_range(0..rows);
            self.write_row(row, b, out);
        }
        Ok(())
    }

    pub(crate) fn prepare(&self, batch_size: usize, out: &mut Batch) -> Result<()> {
        let flat = self.spec.flat_obs_dim();
        if out.obs_dim != flat || out.act_dim != self.spec.act_dim {
            *out = Batch::new(batch_size, flat, self.spec.act_dim);
        } else {
            out.resize(batch_size);
        }
        Ok(())
    }

    /// Copies buffer row `row` into batch slot `b`, as stored.
    pub(crate) fn write_row(&self, row: usize, b: usize, out: &mut Batch) {
        let GoalEnvSpec {
            obs_dim: o,
            goal_dim: g,
            act_dim: a,
            ..
        } = self.spec;
        let f = flat_dim(o, g);
        flatten_row(
            &self.observation[row * o..(row + 1) * o],
            &self.achieved_goal[row * g..(row + 1) * g],
            &self.desired_goal[row * g..(row + 1) * g],
            &mut out.obs[b * f..(b + 1) * f],
        );
        flatten_row(
            &self.next_observation[row * o..(row + 1) * o],
            &self.next_achieved_goal[row * g..(row + 1) * g],
            &self.next_desired_goal[row * g..(row + 1) * g],
            &mut out.next_obs[b * f..(b + 1) * f],
        );
        out.actions[b * a..(b + 1) * a].copy_from_slice(&self.actions[row * a..(row + 1) * a]);
        out.rewards[b] = self.rewards[row];
        out.terminated[b] = if self.terminated[row] { 1.0 } else { 0.0 };
        out.indices[b] = row;
        out.goal_source[b] = None;
    }

    /// Writes the buffer (the filled rows, position, episode bookkeeping) to `path` in a
    /// little-endian binary format, atomically, so a resumed run samples exactly what the
    /// interrupted one would have. Rows never written are not stored: a buffer of 10⁶
    /// transitions saved after 10⁵ steps takes a tenth of its full size.
    pub fn save(&self, path: &std::path::Path) -> Result<()> {
        let rows = self.filled_rows();
        let mut out = Vec::with_capacity(64 + self.byte_len(rows));
        out.extend_from_slice(REPLAY_MAGIC);
        let header = [
            self.spec.num_envs,
            self.spec.obs_dim,
            self.spec.goal_dim,
            self.spec.act_dim,
            self.positions,
            self.pos,
            usize::from(self.full),
        ];
        for v in header {
            out.extend_from_slice(&(v as u64).to_le_bytes());
        }
        let capacity = self.capacity();
        for array in self.float_arrays() {
            let width = array.len() / capacity;
            for v in &array[..rows * width] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        for array in [&self.terminated, &self.truncated] {
            out.extend(array[..rows].iter().map(|&b| u8::from(b)));
        }
        for array in [&self.ep_start[..rows], &self.ep_length[..rows]]
            .into_iter()
            .chain([&self.current_start[..], &self.current_len[..]])
        {
            for &v in array {
                out.extend_from_slice(&(v as u64).to_le_bytes());
            }
        }
        crate::record::write_atomic(path, &out)
    }

    /// Reads a buffer written by [`ReplayBuffer::save`].
    pub fn load(path: &std::path::Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|source| RlError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let bad = |what: &str| RlError::Record {
            path: path.to_path_buf(),
            message: format!("not a replay buffer file ({what})"),
        };
        if bytes.starts_with(b"ARMGYMR1") {
            return Err(bad(
                "format 1, written by an older armgym; this one reads format 2",
            ));
        }
        if bytes.len() < 8 + 7 * 8 || &bytes[..8] != REPLAY_MAGIC {
            return Err(bad("header"));
        }
        let mut at = 8;
        let mut next_u64 = |bytes: &[u8]| {
            let v = u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
            at += 8;
            v as usize
        };
        let h: Vec<usize> = (0..7).map(|_| next_u64(&bytes)).collect();
        let spec = GoalEnvSpec {
            num_envs: h[0],
            obs_dim: h[1],
            goal_dim: h[2],
            act_dim: h[3],
        };
        let positions = h[4];
        let mut buffer = ReplayBuffer::new(spec, positions * spec.num_envs)?;
        if buffer.positions != positions || h[5] >= positions.max(1) || h[6] > 1 {
            return Err(bad("sizes"));
        }
        buffer.pos = h[5];
        buffer.full = h[6] == 1;
        let rows = buffer.filled_rows();
        if bytes.len() != 8 + 7 * 8 + buffer.byte_len(rows) {
            return Err(bad("length"));
        }
        let capacity = buffer.capacity();
        for array in buffer.float_arrays_mut() {
            let width = array.len() / capacity;
            for v in array[..rows * width].iter_mut() {
                *v = f32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
                at += 4;
            }
        }
        for array in [&mut buffer.terminated, &mut buffer.truncated] {
            for v in array[..rows].iter_mut() {
                *v = bytes[at] != 0;
                at += 1;
            }
        }
        let Self {
            ep_start,
            ep_length,
            current_start,
            current_len,
            ..
        } = &mut buffer;
        for array in [
            &mut ep_start[..rows],
            &mut ep_length[..rows],
            &mut current_start[..],
            &mut current_len[..],
        ] {
            for v in array.iter_mut() {
                *v = u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes")) as usize;
                at += 8;
            }
        }
        Ok(buffer)
    }

    fn float_arrays(&self) -> [&Vec<f32>; 8] {
        [
            &self.observation,
            &self.achieved_goal,
            &self.desired_goal,
            &self.next_observation,
            &self.next_achieved_goal,
            &self.next_desired_goal,
            &self.actions,
            &self.rewards,
        ]
    }

    fn float_arrays_mut(&mut self) -> [&mut Vec<f32>; 8] {
        [
            &mut self.observation,
            &mut self.achieved_goal,
            &mut self.desired_goal,
            &mut self.next_observation,
            &mut self.next_achieved_goal,
            &mut self.next_desired_goal,
            &mut self.actions,
            &mut self.rewards,
        ]
    }

    /// Rows written so far (all of them once the buffer has wrapped).
    fn filled_rows(&self) -> usize {
        let positions = if self.full { self.positions } else { self.pos };
        positions * self.spec.num_envs
    }

    /// Bytes of the arrays in a saved file holding `rows` rows.
    fn byte_len(&self, rows: usize) -> usize {
        let capacity = self.capacity();
        let floats: usize = self
            .float_arrays()
            .iter()
            .map(|a| a.len() / capacity * rows)
            .sum();
        4 * floats + 2 * rows + 8 * (2 * rows + 2 * self.spec.num_envs)
    }

    /// The environment that stored row `row`.
    pub fn env_of(&self, row: usize) -> usize {
        row % self.spec.num_envs
    }

    /// The position of row `row`.
    pub fn position_of(&self, row: usize) -> usize {
        row / self.spec.num_envs
    }

    /// The step of row `row` within its episode (0 for the first), counting positions since
    /// the episode's start.
    pub fn step_in_episode(&self, row: usize) -> usize {
        (self.position_of(row) + self.positions - self.ep_start[row]) % self.positions
    }

    /// The length of row `row`'s episode, or 0 while it runs (or when it can no longer be
    /// relabelled).
    pub fn episode_length(&self, row: usize) -> usize {
        self.ep_length[row]
    }

    /// The position at which row `row`'s episode started.
    pub fn episode_start(&self, row: usize) -> usize {
        self.ep_start[row]
    }

    /// The row holding step `k` of the episode that starts at position `start` in
    /// environment `env`.
    pub fn row_in_episode(&self, env: usize, start: usize, k: usize) -> usize {
        ((start + k) % self.positions) * self.spec.num_envs + env
    }

    /// Row `row`'s `terminated` flag.
    pub fn terminated(&self, row: usize) -> bool {
        self.terminated[row]
    }

    /// Row `row`'s `truncated` flag.
    pub fn truncated(&self, row: usize) -> bool {
        self.truncated[row]
    }

    /// Row `row`'s reward.
    pub fn reward(&self, row: usize) -> f32 {
        self.rewards[row]
    }

    /// Row `row`'s action.
    pub fn action(&self, row: usize) -> &[f32] {
        let a = self.spec.act_dim;
        &self.actions[row * a..(row + 1) * a]
    }

    /// Row `row`'s `observation` part before the step.
    pub fn observation(&self, row: usize) -> &[f32] {
        let o = self.spec.obs_dim;
        &self.observation[row * o..(row + 1) * o]
    }

    /// Row `row`'s achieved goal before the step.
    pub fn achieved_goal(&self, row: usize) -> &[f32] {
        let g = self.spec.goal_dim;
        &self.achieved_goal[row * g..(row + 1) * g]
    }

    /// Row `row`'s desired goal.
    pub fn desired_goal(&self, row: usize) -> &[f32] {
        let g = self.spec.goal_dim;
        &self.desired_goal[row * g..(row + 1) * g]
    }

    /// Row `row`'s achieved goal after the step.
    pub fn next_achieved_goal(&self, row: usize) -> &[f32] {
        let g = self.spec.goal_dim;
        &self.next_achieved_goal[row * g..(row + 1) * g]
    }

    /// Row `row`'s `observation` part after the step.
    pub fn next_observation(&self, row: usize) -> &[f32] {
        let o = self.spec.obs_dim;
        &self.next_observation[row * o..(row + 1) * o]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::rng_from_seed;

    /// Two environments, 1-D everything: observation = 10·t + env, achieved = observation,
    /// desired = −1, next observation = observation + 1, final observation (where done) =
    /// 1000 + observation.
    fn spec() -> GoalEnvSpec {
        GoalEnvSpec {
            num_envs: 2,
            obs_dim: 1,
            goal_dim: 1,
            act_dim: 1,
        }
    }

    fn add_step(buffer: &mut ReplayBuffer, t: usize, terminated: [bool; 2], truncated: [bool; 2]) {
        let spec = buffer.spec();
        let mut obs = GoalObs::for_spec(&spec);
        let mut step = StepBuffers::new(&spec);
        for env in 0..2 {
            let v = (10 * t + env) as f32;
            obs.observation[env] = v;
            obs.achieved_goal[env] = v;
            obs.desired_goal[env] = -1.0;
            step.obs.observation[env] = v + 1.0;
            step.obs.achieved_goal[env] = v + 1.0;
            step.obs.desired_goal[env] = -1.0;
            step.final_obs.observation[env] = 1000.0 + v;
            step.final_obs.achieved_goal[env] = 1000.0 + v;
            step.final_obs.desired_goal[env] = -1.0;
            step.rewards[env] = -v;
            step.terminated[env] = terminated[env];
            step.truncated[env] = truncated[env];
        }
        let actions = [0.5 * t as f32, -0.5 * t as f32];
        buffer.add(&obs, &actions, &step).expect("sizes match");
    }

    #[test]
    fn capacity_is_split_between_environments() {
        let buffer = ReplayBuffer::new(spec(), 7).expect("valid");
        assert_eq!(buffer.positions(), 3);
        assert_eq!(buffer.capacity(), 6);
        assert!(buffer.is_empty());
    }

    #[test]
    fn wraps_around_and_overwrites_the_oldest_position() {
        let mut buffer = ReplayBuffer::new(spec(), 6).expect("valid");
        for t in 0..3 {
            add_step(&mut buffer, t, [false; 2], [false; 2]);
        }
        assert!(buffer.is_full());
        assert_eq!(buffer.len(), 6);
        assert_eq!(buffer.position(), 0);
        for t in 3..5 {
            add_step(&mut buffer, t, [false; 2], [false; 2]);
        }
        assert_eq!(buffer.len(), 6);
        assert_eq!(buffer.position(), 2);
        // Positions 0 and 1 now hold steps 3 and 4; position 2 still holds step 2.
        for (pos, t) in [(0, 3), (1, 4), (2, 2)] {
            for env in 0..2 {
                let row = pos * 2 + env;
                let v = (10 * t + env) as f32;
                assert_eq!(buffer.env_of(row), env);
                assert_eq!(buffer.observation(row), &[v]);
                assert_eq!(buffer.next_observation(row), &[v + 1.0]);
                assert_eq!(buffer.reward(row), -v);
                let a = if env == 0 { 0.5 } else { -0.5 } * t as f32;
                assert_eq!(buffer.action(row), &[a]);
            }
        }
    }

    /// Property over every capacity up to 40 positions and every step count up to 120
    /// (exhaustive, so no case is left to chance): the buffer holds the newest
    /// `min(steps, positions)` steps of both environments, each at position `t mod positions`,
    /// and samples only those.
    #[test]
    fn wraparound_keeps_the_newest_steps() {
        for positions in 1usize..40 {
            for steps in 0usize..120 {
                let mut buffer = ReplayBuffer::new(spec(), 2 * positions).expect("valid");
                for t in 0..steps {
                    add_step(&mut buffer, t, [false; 2], [false; 2]);
                }
                let kept = steps.min(positions);
                let case = format!("positions {positions}, steps {steps}");
                assert_eq!(buffer.len(), 2 * kept, "{case}");
                assert_eq!(buffer.position(), steps % positions, "{case}");
                assert_eq!(buffer.is_full(), steps >= positions, "{case}");
                for t in steps - kept..steps {
                    for env in 0..2 {
                        let row = (t % positions) * 2 + env;
                        let v = (10 * t + env) as f32;
                        assert_eq!(buffer.env_of(row), env, "{case}");
                        assert_eq!(buffer.observation(row), &[v], "{case}");
                        assert_eq!(buffer.next_observation(row), &[v + 1.0], "{case}");
                    }
                }
                if kept > 0 {
                    let mut batch = Batch::default();
                    buffer
                        .sample(64, &mut rng_from_seed(steps as u64), &mut batch)
                        .expect("non-empty");
                    for b in 0..batch.len {
                        let row = batch.indices[b];
                        assert!(row < buffer.len(), "{case}");
                        let t = (batch.obs[b * batch.obs_dim] as usize - buffer.env_of(row)) / 10;
                        assert!(t + kept >= steps && t < steps, "{case}: stale step {t}");
                    }
                }
            }
        }
    }

    #[test]
    fn terminated_and_truncated_are_stored_apart_with_the_final_observation() {
        let mut buffer = ReplayBuffer::new(spec(), 10).expect("valid");
        add_step(&mut buffer, 0, [true, false], [false, true]);
        add_step(&mut buffer, 1, [false, false], [false, false]);
        assert!(buffer.terminated(0) && !buffer.truncated(0));
        assert!(!buffer.terminated(1) && buffer.truncated(1));
        assert!(!buffer.terminated(2) && !buffer.truncated(2));
        // Finished rows store the final observation as next observation, not the reset one.
        assert_eq!(buffer.next_observation(0), &[1000.0]);
        assert_eq!(buffer.next_observation(1), &[1001.0]);
        assert_eq!(buffer.next_achieved_goal(1), &[1001.0]);
        assert_eq!(buffer.next_observation(2), &[11.0]);
        // Only the terminated one counts as terminal in a batch.
        let mut batch = Batch::default();
        let mut rng = rng_from_seed(3);
        buffer.sample(200, &mut rng, &mut batch).expect("non-empty");
        for b in 0..batch.len {
            let expected = if batch.indices[b] == 0 { 1.0 } else { 0.0 };
            assert_eq!(batch.terminated[b], expected);
        }
        // Both episodes ended at step 0: length 1; the running ones have no length yet.
        assert_eq!(buffer.episode_length(0), 1);
        assert_eq!(buffer.episode_length(1), 1);
        assert_eq!(buffer.episode_length(2), 0);
    }

    #[test]
    fn batches_hold_the_flat_layout() {
        let mut buffer = ReplayBuffer::new(spec(), 10).expect("valid");
        add_step(&mut buffer, 2, [false; 2], [false; 2]);
        let mut batch = Batch::new(4, 3, 1);
        buffer
            .sample(4, &mut rng_from_seed(0), &mut batch)
            .expect("non-empty");
        for b in 0..4 {
            let v = (20 + buffer.env_of(batch.indices[b])) as f32;
            // [observation, achieved, desired]
            assert_eq!(&batch.obs[3 * b..3 * b + 3], &[v, v, -1.0]);
            assert_eq!(&batch.next_obs[3 * b..3 * b + 3], &[v + 1.0, v + 1.0, -1.0]);
        }
    }

    #[test]
    fn seeded_sampling_is_reproducible() {
        let mut buffer = ReplayBuffer::new(spec(), 100).expect("valid");
        for t in 0..30 {
            add_step(&mut buffer, t, [t % 7 == 6, false], [false, t % 5 == 4]);
        }
        let draw = |seed| {
            let mut batch = Batch::default();
            buffer
                .sample(64, &mut rng_from_seed(seed), &mut batch)
                .expect("non-empty");
            batch
        };
        let (a, b, c) = (draw(11), draw(11), draw(12));
        assert_eq!(a, b);
        assert_ne!(a.indices, c.indices);
        assert!(a.indices.iter().all(|&r| r < buffer.len()));
        // Rows of both environments are drawn.
        assert!(a.indices.iter().any(|&r| r % 2 == 0) && a.indices.iter().any(|&r| r % 2 == 1));
    }

    #[test]
    fn saved_buffer_loads_identically() {
        let mut buffer = ReplayBuffer::new(spec(), 10).expect("valid");
        for t in 0..8 {
            add_step(&mut buffer, t, [t % 3 == 2, false], [false, t % 4 == 3]);
        }
        let path =
            std::env::temp_dir().join(format!("armgym-rl-replay-{}.bin", std::process::id()));
        buffer.save(&path).expect("saved");
        let mut loaded = ReplayBuffer::load(&path).expect("loaded");
        std::fs::remove_file(&path).ok();
        assert_eq!(format!("{buffer:?}"), format!("{loaded:?}"));
        // Both go on the same way.
        add_step(&mut buffer, 8, [true, true], [false, false]);
        add_step(&mut loaded, 8, [true, true], [false, false]);
        assert_eq!(format!("{buffer:?}"), format!("{loaded:?}"));
        // Partly filled: only the rows written are stored, and they load back the same.
        let mut part = ReplayBuffer::new(spec(), 1000).expect("valid");
        for t in 0..3 {
            add_step(&mut part, t, [false, t == 2], [false, false]);
        }
        part.save(&path).expect("saved");
        let size = std::fs::metadata(&path).expect("written").len() as usize;
        assert_eq!(size, 8 + 7 * 8 + part.byte_len(6));
        assert!(size < part.byte_len(part.capacity()) / 100);
        let loaded = ReplayBuffer::load(&path).expect("loaded");
        std::fs::remove_file(&path).ok();
        assert_eq!(format!("{part:?}"), format!("{loaded:?}"));
        let garbage =
            std::env::temp_dir().join(format!("armgym-rl-bad-{}.bin", std::process::id()));
        std::fs::write(&garbage, b"ARMGYMR2 but short").expect("written");
        assert!(matches!(
            ReplayBuffer::load(&garbage),
            Err(RlError::Record { .. })
        ));
        std::fs::remove_file(&garbage).ok();
    }

    #[test]
    fn sampling_an_empty_buffer_is_an_error() {
        let buffer = ReplayBuffer::new(spec(), 10).expect("valid");
        let mut batch = Batch::default();
        assert!(matches!(
            buffer.sample(4, &mut rng_from_seed(0), &mut batch),
            Err(RlError::EmptyBuffer(_))
        ));
    }
}
