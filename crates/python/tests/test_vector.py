"""The vector environment: equal to N single environments (each stepping `armgym_env::Env`
directly, a different code path from the parallel `VecEnv`) under Gymnasium's own
`SyncVectorEnv` in SAME_STEP mode, its autoreset and final observations, HER's batch reward,
seeding and errors."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import armgym
from conftest import UR3


def reference(n: int, seed: int, **options) -> SyncVectorEnv:
    """Gymnasium's own vector env over single environments with the streams (seed, i)."""
    return SyncVectorEnv(
        [lambda i=i: armgym.make(UR3, seed=seed, index=i, **options) for i in range(n)],
        autoreset_mode=AutoresetMode.SAME_STEP,
    )


@pytest.mark.parametrize("options", [{"max_steps": 15}, {"task": "e2", "ik": {"preset": "fast"}}])
def test_equals_sync_vector_env_over_single_envs(options):
    n, seed = 13, 21  # 13: not a multiple of the 8-environment parallel chunks
    vec = armgym.make_vec(UR3, num_envs=n, seed=seed, **options)
    ref = reference(n, seed, **options)
    assert vec.metadata["autoreset_mode"] == ref.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    ov, iv = vec.reset()
    orf, irf = ref.reset()
    assert data_equivalence(ov, orf, exact=True) and iv == irf == {}
    rng = np.random.default_rng(3)
    ended = 0
    for t in range(120):
        a = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
        got = vec.step(a)
        want = ref.step(a)
        for name, x, y in zip(["obs", "reward", "terminated", "truncated", "info"], got, want):
            assert data_equivalence(x, y, exact=True), f"step {t}: {name} differs"
        assert got[1].dtype == np.float64
        ended += int(np.sum(got[2] | got[3]))
    assert ended >= 20  # many autoresets compared


def test_autoreset_same_step_final_observations():
    n = 16
    vec = armgym.make_vec(UR3, num_envs=n, seed=5, max_steps=4)
    obs, _ = vec.reset()
    home = obs["achieved_goal"][0].copy()
    for _ in range(3):
        obs, r, te, tr, info = vec.step(np.zeros((n, 3), np.float32))
        assert not (te | tr).any() and "final_obs" not in info
    prev = obs
    obs, r, te, tr, info = vec.step(np.full((n, 3), 0.5, np.float32))
    done = te | tr
    assert done.all()  # the step limit (4) ends every episode in this step
    assert info["_final_obs"].all() and info["_final_info"].all()
    assert "is_success" not in info  # every copy was reset: its reset info is empty
    for i in range(n):
        f = info["final_obs"][i]
        # The final observation is where the step led; the returned one starts a new episode.
        assert not np.array_equal(f["achieved_goal"], home)
        np.testing.assert_array_equal(f["desired_goal"], prev["desired_goal"][i])
        np.testing.assert_array_equal(obs["achieved_goal"][i], home)
        assert not np.array_equal(obs["desired_goal"][i], prev["desired_goal"][i])
        np.testing.assert_array_equal(vec.final_obs_batch["achieved_goal"][i], f["achieved_goal"])
    assert info["final_info"]["truncation_reason"].tolist().count("time_limit") + int(te.sum()) >= 1
    assert (info["final_info"]["episode_length"] == 4).all()
    # HER: the batch reward of the final (achieved, desired) pairs is the step's reward.
    fb = vec.final_obs_batch
    np.testing.assert_allclose(vec.compute_reward(fb["achieved_goal"], fb["desired_goal"], info),
                               r, atol=2e-6)


def test_seeded_reset_restarts_the_streams_and_unseeded_reset_draws_new_targets():
    vec = armgym.make_vec(UR3, num_envs=4, seed=9)
    first, _ = vec.reset()
    again, _ = vec.reset(seed=9)
    assert data_equivalence(first, again, exact=True)
    other, _ = vec.reset()
    assert not np.array_equal(other["desired_goal"], first["desired_goal"])
    np.testing.assert_allclose(other["desired_goal"], vec.goals, atol=1e-6)
    # Copy i of make_vec(seed) is make(seed, index=i).
    single, _ = armgym.make(UR3, seed=9, index=2).reset()
    np.testing.assert_array_equal(single["desired_goal"], first["desired_goal"][2])


def test_gymnasium_make_vec_uses_the_rust_vector_env():
    envs = gymnasium.make_vec("armgym/Reach-v0", num_envs=3, vectorization_mode="vector_entry_point",
                              robot=UR3, ik={"preset": "fast"})
    assert isinstance(envs.unwrapped, armgym.ReachVectorEnv)
    obs, _ = envs.reset(seed=1)
    assert obs["observation"].shape == (3, 6)
    assert envs.observation_space.contains(obs) and envs.action_space.shape == (3, 3)
    obs, r, te, tr, info = envs.step(envs.action_space.sample())
    assert r.shape == te.shape == tr.shape == (3,)


def test_vector_errors():
    vec = armgym.make_vec(UR3, num_envs=3)
    vec.reset()
    with pytest.raises(ValueError, match=r"actions: expected shape \(3, 3\)"):
        vec.step(np.zeros((2, 3), np.float32))
    with pytest.raises(ValueError, match="actions"):
        vec.step(np.zeros((3, 4), np.float32))
    with pytest.raises(ValueError, match="achieved_goal has 2 rows"):
        vec.compute_reward(np.zeros((2, 3)), np.zeros((3, 3)), None)
    with pytest.raises(ValueError, match="seed"):
        vec.reset(seed=[1, 2, 3])
    # float64 and list actions are converted, not rejected.
    vec.step(np.zeros((3, 3)))
    vec.step([[0.1, 0.0, 0.0]] * 3)


def test_the_gil_is_released_while_stepping():
    """While one thread is inside a long `step` (16 384 environments, a tenth of a second to a
    second), the main thread runs Python: it stamps the time every 200 loop turns, and some
    stamp falls in the middle half of the step. With the GIL held through the step no Python
    bytecode of the main thread could run between the step's entry and its return (the
    interpreter switches threads only between bytecodes, so at most at either end)."""
    import threading
    import time

    n_envs = 16384
    vec = armgym.make_vec(UR3, num_envs=n_envs, seed=0)
    vec.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (n_envs, 3)).astype(np.float32)
    marks = {}
    done = threading.Event()

    def worker():
        marks["t0"] = time.perf_counter()
        vec.step(actions)
        marks["t1"] = time.perf_counter()
        done.set()

    stamps = []
    thread = threading.Thread(target=worker)
    thread.start()
    while not done.is_set():
        for _ in range(200):
            pass
        stamps.append(time.perf_counter())
    thread.join()
    t0, t1 = marks["t0"], marks["t1"]
    lo, hi = t0 + 0.25 * (t1 - t0), t0 + 0.75 * (t1 - t0)
    inside = [t for t in stamps if lo < t < hi]
    assert t1 - t0 > 0.05, f"the step took {t1 - t0:.4f} s: too short to tell"
    assert inside, (
        f"no stamp of the main thread in the middle of a {t1 - t0:.3f} s step "
        f"({len(stamps)} stamps): the GIL was held"
    )
