"""``ReachVectorEnv``: N armgym reach environments stepped together in Rust, as a
``gymnasium.vector.VectorEnv``.

Autoreset mode: ``AutoresetMode.SAME_STEP``. An environment whose episode ends in a step is
reset in that same step: the observation returned is the new episode's first, and the
observation the step led to is in ``info["final_obs"]`` (an object array, the observation
dict at the environments that ended, None elsewhere; mask ``info["_final_obs"]``) with that
step's info in ``info["final_info"]`` (mask ``info["_final_info"]``). This is exactly what
``gymnasium.vector.SyncVectorEnv(.., autoreset_mode=AutoresetMode.SAME_STEP)`` returns over
``armgym.make`` environments with the same streams (the tests compare the two): the top-level
info entries of an environment that was reset are masked out (its reset info is empty). The
same final observations as whole batches (``(N, 6)``, ``(N, 3)``, ``(N, 3)``; equal to the
returned observation where no episode ended) are in ``self.final_obs_batch`` after each step.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _armgym
from ._spaces import action_space, check_seed, observation_space

_KEYS = ("observation", "achieved_goal", "desired_goal")
# info["truncation_reason"] from the int8 codes: -1 → None, k → END_REASONS[k].
_REASONS = np.array([None, *_armgym.END_REASONS], dtype=object)


class ReachVectorEnv(VectorEnv):
    """``num_envs`` copies of a reach environment of robot file ``robot``; copy ``i`` has the
    random stream ``(seed, i)`` (``armgym train``'s copy ``i`` with that seed, and
    ``armgym.make(.., seed=seed, index=i)``). ``reset(seed=s)`` restarts every stream as
    ``(s, i)``; ``reset()`` draws new targets (except right after construction or a seeded
    reset). Stepping runs on rayon's thread pool with the GIL released; observations,
    rewards (float64), flags and infos are fresh NumPy arrays each step."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        robot: str | os.PathLike,
        num_envs: int = 1,
        task: str = "e1",
        seed: int = 0,
        render_mode: str | None = None,
        **env_options: Any,
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode: armgym environments do not render, got {render_mode!r}")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs: expected an integer >= 1, got {num_envs!r}")
        self._env = _armgym.VecEnv(
            os.fspath(robot), int(num_envs), check_seed(seed), {"task": task, **env_options}
        )
        self.num_envs = int(num_envs)
        self.description = self._env.describe()
        self.single_observation_space = observation_space(self.description)
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self.final_obs_batch: dict[str, np.ndarray] | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if isinstance(seed, (list, tuple)):
            raise ValueError("seed: one integer seeds every copy (copy i gets stream (seed, i)); lists are not supported")
        if options:
            raise ValueError(f"reset options: none are supported by the vector environment, got {sorted(options)}")
        if seed is not None:
            self._np_random, self._np_random_seed = seeding.np_random(seed)
        o, a, d = self._env.reset(check_seed(seed))
        self.final_obs_batch = None
        return {"observation": o, "achieved_goal": a, "desired_goal": d}, {}

    def step(self, actions):
        (o, ag, dg, reward, terminated, truncated, success, distance, iters, length, ret,
         reason, fo, fag, fdg) = self._env.step(actions)
        obs = {"observation": o, "achieved_goal": ag, "desired_goal": dg}
        self.final_obs_batch = {"observation": fo, "achieved_goal": fag, "desired_goal": fdg}
        done = terminated | truncated
        live = ~done
        infos: dict[str, Any] = {}
        columns = (success, distance, iters, length, ret, reason)
        if done.any():
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = {"observation": fo[i], "achieved_goal": fag[i], "desired_goal": fdg[i]}
            infos["final_obs"] = final_obs
            infos["_final_obs"] = done.copy()
            infos["final_info"] = _step_info(done, *columns)
            infos["_final_info"] = done.copy()
        if live.any():
            infos.update(_step_info(live, *columns))
        return obs, reward, terminated, truncated, infos

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """The step's reward for (achieved, desired) goal pairs as the observations hold
        them: ``(N, 3)`` arrays give an ``(N,)`` float64 array (HER relabelling)."""
        return self._env.compute_reward(achieved_goal, desired_goal)

    @property
    def joints(self) -> np.ndarray:
        """Joint configurations ``(N, dof)`` (float64)."""
        return self._env.joints()

    @property
    def positions(self) -> np.ndarray:
        """End-effector positions ``(N, 3)`` (m, float64)."""
        return self._env.positions()

    @property
    def goals(self) -> np.ndarray:
        """Targets ``(N, 3)`` (m, float64)."""
        return self._env.goals()

    def bench_rust(self, steps: int, seed: int = 0) -> float:
        """Seconds ``steps`` batch steps with random actions take in Rust alone."""
        return self._env.bench_rust(int(steps), int(seed))


def _step_info(mask, success, distance, iters, length, ret, reason) -> dict[str, np.ndarray]:
    """A step's info entries at the environments of ``mask`` with their masks, as
    Gymnasium's vector ``_add_info`` builds them from the single environments' infos (zero,
    False or None where the mask is False)."""
    m = mask.copy()
    reasons = _REASONS[reason.astype(np.intp) + 1]
    reasons[~mask] = None
    return {
        "is_success": success & mask,
        "_is_success": m,
        "distance": np.where(mask, distance, 0.0),
        "_distance": m.copy(),
        "ik_iterations": np.where(mask, iters, 0),
        "_ik_iterations": m.copy(),
        "episode_length": np.where(mask, length, 0),
        "_episode_length": m.copy(),
        "episode_return": np.where(mask, ret, 0.0),
        "_episode_return": m.copy(),
        "truncation_reason": reasons,
        "_truncation_reason": m.copy(),
    }
