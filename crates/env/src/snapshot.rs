//! A saved environment: everything one copy's state holds except its scratch buffers, as plain
//! serialisable data, so that a checkpoint can continue running episodes exactly where they
//! were — same joints, target, step count and position in the random stream.
//!
//! Floats are stored as f64 and integers exactly; a JSON round trip (serde_json writes the
//! shortest representation that reads back to the same f64) loses nothing.

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use serde::{Deserialize, Serialize};

use crate::env::{EnvRng, EnvState};
use crate::spec::EnvSpec;
use crate::EnvError;
use armgym_kinematics::JointVector;

/// Where an environment's random stream stands: the ChaCha12 key, stream and 68-bit word
/// position (as two halves).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StreamState {
    /// The 32-byte key.
    pub key: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// High 64 bits of the word position.
    pub word_pos_hi: u64,
    /// Low 64 bits of the word position.
    pub word_pos_lo: u64,
}

impl StreamState {
    /// Reads the position of `rng`.
    pub fn of(rng: &EnvRng) -> Self {
        let pos = rng.get_word_pos();
        Self {
            key: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos_hi: (pos >> 64) as u64,
            word_pos_lo: pos as u64,
        }
    }

    /// A generator at this position.
    pub fn restore(&self) -> EnvRng {
        let mut rng = ChaCha12Rng::from_seed(self.key);
        rng.set_stream(self.stream);
        rng.set_word_pos((u128::from(self.word_pos_hi) << 64) | u128::from(self.word_pos_lo));
        rng
    }
}

/// One environment copy as data (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSnapshot {
    /// Joint configuration (rad or m), one value per joint.
    pub q: Vec<f64>,
    /// End-effector position (m).
    pub p: [f64; 3],
    /// End-effector velocity as observed (m/s).
    pub v: [f64; 3],
    /// Target (m).
    pub goal: [f64; 3],
    /// Steps taken in the running episode.
    pub steps: u32,
    /// Return of the running episode so far.
    pub ret: f64,
    /// The copy's random stream.
    pub rng: StreamState,
}

impl EnvSnapshot {
    /// The snapshot of `state`.
    pub(crate) fn of(state: &EnvState) -> Self {
        Self {
            q: state.q.as_slice().to_vec(),
            p: state.p.into(),
            v: state.v.into(),
            goal: state.goal.into(),
            steps: state.steps,
            ret: state.ret,
            rng: StreamState::of(&state.rng),
        }
    }

    /// Writes this snapshot into `state` (its scratch buffers are left as they are: they hold
    /// nothing that outlives a step).
    ///
    /// # Errors
    /// [`EnvError::Buffer`] when `q` does not have one value per joint of `spec`'s robot;
    /// [`EnvError::Invalid`] when a value is not finite.
    pub(crate) fn write_into(&self, spec: &EnvSpec, state: &mut EnvState) -> Result<(), EnvError> {
        crate::spec::check_len("snapshot q", self.q.len(), spec.robot().dof())?;
        let finite = self
            .q
            .iter()
            .chain(&self.p)
            .chain(&self.v)
            .chain(&self.goal)
            .chain(std::iter::once(&self.ret))
            .all(|x| x.is_finite());
        if !finite {
            return Err(EnvError::Invalid {
                file: "<snapshot>".into(),
                key: "q, p, v, goal, ret".into(),
                expected: "finite numbers".into(),
            });
        }
        state.q = JointVector::from_slice(&self.q).ok_or(EnvError::Buffer {
            name: "snapshot q",
            got: self.q.len(),
            expected: spec.robot().dof(),
        })?;
        state.p = Vector3::from(self.p);
        state.v = Vector3::from(self.v);
        state.goal = Vector3::from(self.goal);
        state.steps = self.steps;
        state.ret = self.ret;
        state.rng = self.rng.restore();
        Ok(())
    }
}
