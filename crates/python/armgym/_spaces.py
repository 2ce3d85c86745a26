"""The spaces of a reach environment."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from ._armgym import ACTION_LEN, GOAL_LEN


def observation_space(description: dict) -> spaces.Dict:
    """Goal-conditioned ``Dict``: ``observation`` (position, velocity), ``achieved_goal``,
    ``desired_goal``; float32. The bounds (``description["obs_low"]``, ``["obs_high"]``, from
    Rust) hold every value the environment can report: positions within the robot's reach of
    its base or inside the Search box, velocities within twice the reach per step."""
    low = np.asarray(description["obs_low"], dtype=np.float32)
    high = np.asarray(description["obs_high"], dtype=np.float32)
    box = lambda s: spaces.Box(low[s], high[s], dtype=np.float32)  # noqa: E731
    return spaces.Dict(
        {
            "observation": box(slice(0, 6)),
            "achieved_goal": box(slice(6, 6 + GOAL_LEN)),
            "desired_goal": box(slice(6 + GOAL_LEN, 6 + 2 * GOAL_LEN)),
        }
    )


def action_space() -> spaces.Box:
    """Displacement command per axis in units of ``step_size``, in [-1, 1]."""
    return spaces.Box(-1.0, 1.0, shape=(ACTION_LEN,), dtype=np.float32)


def check_seed(seed) -> int | None:
    """A Gymnasium seed as the Rust stream's u64 seed."""
    if seed is None:
        return None
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed: expected a non-negative integer or None, got {seed!r}")
    if seed < 0 or seed >= 2**64:
        raise ValueError(f"seed: expected a non-negative integer below 2**64, got {seed}")
    return int(seed)
