//! The networks, one per file: the [`mlp`] they are built of, DDPG's and TD3's deterministic
//! [`actor`], SAC's squashed-[`gaussian`] actor and its fused [`gaussian_step`], the `n` Q-networks of a [`critic`] and SAC's
//! [`temperature`] α; the [`actor_critic`] set every agent keeps (online and target networks
//! with their optimizers), the [`polyak`] target update, the fused [`adam`] step and the
//! [`tensors`] helpers that move rows in and out of Burn.

pub(crate) mod actor;
pub(crate) mod actor_critic;
pub(crate) mod adam;
pub(crate) mod critic;
pub(crate) mod gaussian;
pub(crate) mod gaussian_step;
pub(crate) mod mlp;
pub(crate) mod polyak;
pub(crate) mod temperature;
pub(crate) mod tensors;
