"""armgym from Python: the Rust reach environments as Gymnasium 1.x environments, batch
kinematics and trained policies.

- ``make(robot, task="e1", seed=0, **env_options)``: one environment (``armgym.env.ReachEnv``),
  a ``gymnasium.Env`` with a ``Dict`` observation (``observation``, ``achieved_goal``,
  ``desired_goal``) and a batch ``compute_reward`` for HER.
- ``make_vec(robot, task="e1", num_envs=1, seed=0, **env_options)``: N environments stepped in
  parallel in Rust (``armgym.vector.ReachVectorEnv``, a ``gymnasium.vector.VectorEnv``,
  autoreset mode ``SAME_STEP``).
- ``Robot.from_file(path)``: ``fk``, ``jacobian``, ``ik``, ``self_collision`` on batches.
- ``load_policy(run_dir, actor="auto")``: a run of ``armgym train``; ``predict(obs)``.

``env_options`` are the keys of an experiment file's ``[environment]`` section, by the same
names (``step_size``, ``max_steps``, ``reward``, ``ik={"preset": "fast"}``, ...); an unknown name
is a ``ValueError``. Both environments are registered with Gymnasium as ``armgym/Reach-v0``.
"""

from __future__ import annotations

import os

import gymnasium
import numpy as np

from . import _armgym
from ._armgym import ACTION_LEN, END_REASONS, GOAL_LEN, OBS_LEN, Robot, env_options
from .env import ReachEnv
from .vector import ReachVectorEnv

__all__ = [
    "ACTION_LEN",
    "END_REASONS",
    "GOAL_LEN",
    "OBS_LEN",
    "Policy",
    "ReachEnv",
    "ReachVectorEnv",
    "Robot",
    "env_options",
    "load_policy",
    "make",
    "make_vec",
]

ENV_ID = "armgym/Reach-v0"


def make(robot: str | os.PathLike, task: str = "e1", seed: int = 0, **env_options) -> ReachEnv:
    """One reach environment of robot file ``robot`` (see ``armgym.env.ReachEnv``)."""
    return ReachEnv(robot, task=task, seed=seed, **env_options)


def make_vec(
    robot: str | os.PathLike, task: str = "e1", num_envs: int = 1, seed: int = 0, **env_options
) -> ReachVectorEnv:
    """``num_envs`` reach environments stepped together in Rust (see
    ``armgym.vector.ReachVectorEnv``)."""
    return ReachVectorEnv(robot, task=task, num_envs=num_envs, seed=seed, **env_options)


def flatten_obs(obs) -> np.ndarray:
    """A ``Dict`` observation (one or a batch) as the flat rows the Rust agents read:
    ``observation``, ``achieved_goal``, ``desired_goal`` concatenated (float32)."""
    if isinstance(obs, dict):
        return np.concatenate(
            [
                np.asarray(obs["observation"], dtype=np.float32),
                np.asarray(obs["achieved_goal"], dtype=np.float32),
                np.asarray(obs["desired_goal"], dtype=np.float32),
            ],
            axis=-1,
        )
    return np.asarray(obs, dtype=np.float32)


class Policy:
    """A trained run's actor, acting as ``armgym eval`` acts (see ``load_policy``)."""

    def __init__(self, native: _armgym.Policy):
        self._policy = native

    def predict(self, obs, deterministic: bool = True) -> np.ndarray:
        """Actions for one observation or a batch: a ``Dict`` observation (arrays of shape
        ``(k,)`` or ``(N, k)``) or flat rows ``(N, 12)``. By default the policy's mean action,
        as ``armgym eval`` acts (the precise policy); ``deterministic=False`` is SB3's
        ``predict`` default and the thesis's way, as ``armgym eval --sample``: SAC samples
        (DDPG and TD3 are deterministic either way). Unlike SB3, ``True`` is the default."""
        return self._policy.predict(flatten_obs(obs), deterministic)

    @property
    def algorithm(self) -> str:
        return self._policy.algorithm

    @property
    def actor(self) -> str:
        """Which actor acts: ``"online"`` or ``"target"``."""
        return self._policy.actor

    @property
    def run_dir(self):
        return self._policy.run_dir

    @property
    def robot_file(self):
        """The run's robot file."""
        return self._policy.robot_file

    @property
    def environment(self) -> dict:
        """The run's ``[environment]`` options in full."""
        return self._policy.environment

    def make_env(self, seed: int = 0) -> ReachEnv:
        """The run's environment, one copy."""
        return ReachEnv(self.robot_file, seed=seed, **self.environment)

    def make_vec(self, num_envs: int, seed: int = 0) -> ReachVectorEnv:
        """The run's environment, ``num_envs`` copies."""
        return ReachVectorEnv(self.robot_file, num_envs=num_envs, seed=seed, **self.environment)

    def __repr__(self) -> str:
        return f"Policy({str(self.run_dir)!r}, algorithm={self.algorithm!r}, actor={self.actor!r})"


def load_policy(run_dir: str | os.PathLike, actor: str = "auto") -> Policy:
    """The policy of a run directory written by ``armgym train`` (its newest checkpoint, else
    its final policy), loaded as ``armgym eval`` loads it. ``actor``: ``"auto"`` (the run's
    delivered policy, ``armgym eval``'s default: the actor its validation chose,
    ``policy/delivered.json``, else the Polyak-averaged actor, DDPG/TD3's target actor or SAC's
    averaged actor),
    ``"online"`` (the trained actor, as the thesis evaluated) or ``"target"``."""
    return Policy(_armgym.Policy.load(os.fspath(run_dir), actor))


if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID,
        entry_point="armgym.env:ReachEnv",
        vector_entry_point="armgym.vector:ReachVectorEnv",
    )
