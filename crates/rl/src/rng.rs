//! The random number generator every component of this crate draws from, and its
//! checkpointable state.
//!
//! [`AgentRng`] is ChaCha8 from `rand_chacha`: portable (the same stream on every platform and
//! `rand` release, unlike `rand::rngs::StdRng`, whose algorithm may change) and its exact
//! position can be read and restored ([`RngState`]), so a resumed run continues the same random
//! stream. Burn's own device RNG is never used: network initialisation and every noise sample
//! come from an `AgentRng`, so a run is reproducible from its seed alone.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The generator used throughout the crate.
pub type AgentRng = ChaCha8Rng;

/// A generator seeded from one number.
pub fn rng_from_seed(seed: u64) -> AgentRng {
    AgentRng::seed_from_u64(seed)
}

/// Where an [`AgentRng`] stands: seed, stream and word position. Restoring it gives a generator
/// that continues exactly where the saved one was.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RngState {
    /// The 32-byte ChaCha key.
    pub seed: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// High 64 bits of the 68-bit word position.
    pub word_pos_hi: u64,
    /// Low 64 bits of the word position.
    pub word_pos_lo: u64,
}

impl RngState {
    /// Reads the state of `rng`.
    pub fn of(rng: &AgentRng) -> Self {
        let pos = rng.get_word_pos();
        Self {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos_hi: (pos >> 64) as u64,
            word_pos_lo: pos as u64,
        }
    }

    /// A generator at this state.
    pub fn restore(&self) -> AgentRng {
        let mut rng = AgentRng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos((u128::from(self.word_pos_hi) << 64) | u128::from(self.word_pos_lo));
        rng
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn restored_state_continues_the_stream() {
        let mut rng = rng_from_seed(7);
        for _ in 0..13 {
            let _: u32 = rng.random();
        }
        let state = RngState::of(&rng);
        let expected: Vec<u64> = (0..20).map(|_| rng.random()).collect();
        let mut restored = state.restore();
        let got: Vec<u64> = (0..20).map(|_| restored.random()).collect();
        assert_eq!(expected, got);
    }
}
