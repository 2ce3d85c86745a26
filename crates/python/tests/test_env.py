"""The single environment: Gymnasium's checker, registration, the reward and its HER batch
form, options by name and their errors, and equality with the Rust environment served by the
line protocol (`examples/stdio_server`, a separate Rust binary)."""

from __future__ import annotations

import subprocess
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armgym
from conftest import ROOT, UR3, binary


def test_check_env_passes_without_warnings():
    env = armgym.make(UR3, task="e1", seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


def test_check_env_on_the_obstacle_task_and_through_gymnasium_make():
    env = gymnasium.make("armgym/Reach-v0", robot=UR3, task="e2", ik={"preset": "fast"})
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=5)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
    assert env.unwrapped.description["reward"] == "e2"


def test_observation_layout_and_dtypes():
    env = armgym.make(UR3, seed=2)
    obs, info = env.reset()
    assert info == {}
    for key, n in [("observation", 6), ("achieved_goal", 3), ("desired_goal", 3)]:
        assert obs[key].dtype == np.float32 and obs[key].shape == (n,)
    np.testing.assert_array_equal(obs["observation"][:3], obs["achieved_goal"])
    np.testing.assert_allclose(obs["achieved_goal"], env.position, atol=1e-6)
    np.testing.assert_allclose(obs["desired_goal"], env.goal, atol=1e-6)
    lo, hi = np.array(env.description["target_box"])
    assert np.all(env.goal >= lo) and np.all(env.goal <= hi)


def test_reward_is_minus_distance_and_compute_reward_agrees_in_batches():
    env = armgym.make(UR3, seed=4)
    env.reset()
    rng = np.random.default_rng(0)
    achieved, desired, rewards = [], [], []
    for _ in range(40):
        obs, r, terminated, truncated, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        # E1 (Eq. 5.3): R = -|p - p_d|, computed in f64 from the state, rounded to f32.
        assert r == pytest.approx(-np.linalg.norm(env.position - env.goal), abs=1e-6)
        assert info["distance"] == pytest.approx(np.linalg.norm(env.position - env.goal), abs=1e-12)
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
        rewards.append(r)
        if terminated or truncated:
            env.reset()
    batch = env.compute_reward(np.array(achieved), np.array(desired), None)
    assert batch.shape == (40,) and batch.dtype == np.float64
    np.testing.assert_allclose(batch, rewards, atol=2e-6)
    assert env.compute_reward(achieved[0], desired[0], None) == pytest.approx(rewards[0], abs=2e-6)


def test_seeds_reproduce_and_streams_differ():
    a = armgym.make(UR3, seed=7)
    b = armgym.make(UR3, seed=0)
    oa, _ = a.reset()
    ob, _ = b.reset(seed=7)
    np.testing.assert_array_equal(oa["desired_goal"], ob["desired_goal"])
    o2, _ = a.reset()
    assert not np.array_equal(o2["desired_goal"], oa["desired_goal"])
    c = armgym.make(UR3, seed=7, index=1)
    oc, _ = c.reset()
    assert not np.array_equal(oc["desired_goal"], oa["desired_goal"])


def test_reset_with_a_target():
    env = armgym.make(UR3)
    obs, _ = env.reset(options={"target": [0.3, -0.05, 0.1]})
    np.testing.assert_allclose(obs["desired_goal"], [0.3, -0.05, 0.1], atol=1e-7)
    with pytest.raises(ValueError, match="unknown"):
        env.reset(options={"goal": [0, 0, 0]})


def test_options_by_name_change_the_environment():
    default = armgym.make(UR3)
    assert default.description["options"]["step_size"] == 0.04
    env = armgym.make(UR3, step_size=0.01, max_steps=5, normalize_observations=True,
                      ik={"preset": "fast", "max_iterations": 50}, velocity="mean")
    o = env.description["options"]
    assert o["step_size"] == 0.01 and o["max_steps"] == 5 and o["velocity"] == "mean"
    assert o["ik"]["waypoints"] == 1 and o["ik"]["max_iterations"] == 50
    env.reset()
    for k in range(5):
        _, _, terminated, truncated, info = env.step(np.zeros(3, np.float32))
        if terminated or truncated:
            break
    assert info["episode_length"] == k + 1 <= 5
    # The written-out options build the same environment again.
    assert armgym.env_options(**o) == o


@pytest.mark.parametrize(
    "options, match",
    [
        ({"stepsize": 0.01}, "unknown field `stepsize`"),
        ({"ik": {"presets": "fast"}}, "unknown field `presets`"),
        ({"step_size": -1.0}, "step_size"),
        ({"step_size": "big"}, "step_size|invalid type"),
        ({"max_steps": 0}, "max_steps"),
        ({"reward": "e3"}, "e3"),
        ({"ik": {"preset": "slow"}}, "slow"),
        ({"task": "e9"}, "no task `e9`"),
        ({"task": "e1", "reward": "e2"}, "reward"),
        ({"swept_samples": 10**6}, "swept_samples"),
    ],
)
def test_bad_options_are_value_errors_naming_the_option(options, match):
    with pytest.raises(ValueError, match=match):
        armgym.make(UR3, **options)
    with pytest.raises(ValueError, match=match):
        armgym.make_vec(UR3, num_envs=2, **options)


def test_bad_inputs_are_clear_errors():
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        armgym.make(ROOT / "robots" / "nope.toml")
    with pytest.raises(TypeError, match="step_size"):
        armgym.make(UR3, step_size=object())
    with pytest.raises(ValueError, match="seed"):
        armgym.make(UR3, seed=-1)
    env = armgym.make(UR3)
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(ValueError, match="action"):
        env.step("left")
    with pytest.raises(ValueError, match="num_envs"):
        armgym.make_vec(UR3, num_envs=0)


def test_nan_actions_truncate_instead_of_crashing():
    env = armgym.make(UR3)
    env.reset()
    _, r, terminated, truncated, info = env.step(np.full(3, np.nan, np.float32))
    assert truncated and not terminated and info["truncation_reason"] == "numerical"
    assert np.isfinite(r)


def test_equals_the_rust_environment_over_the_line_protocol(tmp_path):
    """`stdio_server EXPERIMENT SEED` serves copy 0 of a batch seeded with SEED (a separate
    Rust binary on `armgym_env::Env`): the same observations, rewards and flags, step by step,
    across episode ends (both reset after every end)."""
    exp = tmp_path / "e.toml"
    exp.write_text(f'[robot]\nfile = "{UR3}"\n[environment]\ntask = "e1"\nmax_steps = 12\n')
    seed = 11
    env = armgym.make(UR3, seed=seed, max_steps=12)
    env.reset()  # the constructed episode; the server's first `reset` draws the next target
    proc = subprocess.Popen([str(binary("examples/stdio_server")), str(exp), str(seed)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def ask(line: str) -> list[str]:
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
        return proc.stdout.readline().split()

    try:
        rng = np.random.default_rng(1)
        obs, _ = env.reset()
        served = ask("reset")
        np.testing.assert_array_equal(armgym.flatten_obs(obs), np.array(served[:12], np.float32))
        ends = 0
        for a in rng.uniform(-1.2, 1.2, (80, 3)).astype(np.float32):
            v = ask("step " + " ".join(repr(float(x)) for x in a))
            obs, r, terminated, truncated, info = env.step(a)
            np.testing.assert_array_equal(armgym.flatten_obs(obs), np.array(v[:12], np.float32))
            assert np.float32(r) == np.float32(v[12])
            assert (terminated, truncated, info["is_success"]) == (
                v[13] == "1", v[14] == "1", v[15] == "1")
            if terminated or truncated:
                ends += 1
                obs, _ = env.reset()
                served = ask("reset")
                np.testing.assert_array_equal(armgym.flatten_obs(obs),
                                              np.array(served[:12], np.float32))
        assert ends >= 3  # random actions at a 12-step limit: several episodes compared
    finally:
        proc.stdin.close()
        proc.wait(timeout=30)
