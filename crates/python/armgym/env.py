"""``ReachEnv``: one armgym reach environment as a ``gymnasium.Env``."""

from __future__ import annotations

import os
from typing import Any

import gymnasium
import numpy as np

from . import _armgym
from ._spaces import action_space, check_seed, observation_space


class ReachEnv(gymnasium.Env):
    """One reach environment (E1/E2 of the thesis) of robot file ``robot``.

    ``seed`` and ``index`` choose the random stream: ``(seed, index)``, the stream of copy
    ``index`` of ``make_vec(.., seed=seed)``. ``reset(seed=s)`` restarts it as ``(s, index)``;
    ``reset()`` draws a new target, except right after construction or a seeded reset (then the
    first observation is returned, so ``make(.., seed=s).reset()`` equals ``reset(seed=s)``).
    ``reset(options={"target": (x, y, z)})`` sets the target (m) instead of drawing one.

    The episode ends itself (terminated on success, truncated on a failed step or the step
    limit ``max_steps``): no ``TimeLimit`` wrapper is needed. ``info`` of a step:
    ``is_success``, ``distance`` (m), ``ik_iterations``, ``episode_length``,
    ``episode_return`` and ``truncation_reason`` (a name of ``armgym.END_REASONS`` or None);
    a reset's ``info`` is empty.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        robot: str | os.PathLike,
        task: str = "e1",
        seed: int = 0,
        index: int = 0,
        render_mode: str | None = None,
        **env_options: Any,
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode: armgym environments do not render, got {render_mode!r}")
        seed = check_seed(seed)
        index = check_seed(index)
        self._env = _armgym.Env(os.fspath(robot), seed, index, {"task": task, **env_options})
        self.description = self._env.describe()
        self.observation_space = observation_space(self.description)
        self.action_space = action_space()
        self.render_mode = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        target = None
        if options:
            unknown = set(options) - {"target"}
            if unknown:
                raise ValueError(f"reset options: unknown {sorted(unknown)}; known: ['target']")
            target = options.get("target")
            if target is not None:
                target = [float(v) for v in np.asarray(target, dtype=np.float64).reshape(3)]
        return self._env.reset(check_seed(seed), target), {}

    def step(self, action):
        return self._env.step(action)

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """The step's reward for (achieved, desired) goal pairs as the observation holds them:
        ``(N, 3)`` arrays give an ``(N,)`` float64 array, one pair a float (HER)."""
        return self._env.compute_reward(achieved_goal, desired_goal)

    @property
    def joints(self) -> np.ndarray:
        """Joint configuration (float64)."""
        return self._env.joints()

    @property
    def position(self) -> np.ndarray:
        """End-effector position (m, float64)."""
        return np.array(self._env.position())

    @property
    def goal(self) -> np.ndarray:
        """Target (m, float64)."""
        return np.array(self._env.goal())

    def bench_rust(self, actions) -> float:
        """Seconds the Rust environment takes for these steps (resetting at episode ends),
        without Python in the loop: the baseline of the overhead benchmark."""
        return self._env.bench_rust(actions)
