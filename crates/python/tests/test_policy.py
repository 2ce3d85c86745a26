"""Trained policies from Python act as `armgym eval` and `armgym predict` act: the prediction
test's figures of `armgym eval` recomputed in Python from `predict` on the vector environment
(equal to 1e-6), and `armgym predict`'s end-effector path reproduced step by step on the single
environment (to 1e-6 m), for both actors."""

from __future__ import annotations

import json

import numpy as np
import pytest

import armgym
from conftest import ROOT, armgym_cli, json_head

# The committed 100 000-step UR3 E1 TD3 run (results/ur3-td3-e1: [256, 256, 256] networks).
COMMITTED = ROOT / "results" / "ur3-td3-e1"


def python_eval(policy: armgym.Policy, targets: int, seed: int) -> dict:
    """`armgym_rl::evaluate` (one episode per copy of a batch of `targets` seeded with `seed`)
    and `Scores::write_into`, in Python on the bindings."""
    envs = policy.make_vec(targets, seed=seed)
    obs, _ = envs.reset(seed=seed)
    rows = [None] * targets
    ret = np.zeros(targets)
    length = np.zeros(targets, dtype=int)
    while any(r is None for r in rows):
        actions = policy.predict(obs)
        assert actions.shape == (targets, 3) and actions.dtype == np.float32
        obs, reward, terminated, truncated, info = envs.step(actions)
        fi = info.get("final_info", {})
        for i in range(targets):
            if rows[i] is not None:
                continue
            ret[i] += np.float64(np.float32(reward[i]))
            length[i] += 1
            if terminated[i] or truncated[i]:
                rows[i] = (bool(fi["is_success"][i]), ret[i], int(length[i]), float(fi["distance"][i]))
    ok = [r for r in rows if r[0]]
    n = float(targets)
    return {
        "successes": len(ok),
        "success_rate": len(ok) / n,
        "mean_reward": (sum(r[1] for r in ok) + 0.0) / n,
        "mean_episode_length": (sum(r[2] for r in ok) + 0.0) / n,
        "mean_abs_position_error": (sum(r[3] for r in ok) + 0.0) / n,
        "mean_reward_all": sum(r[1] for r in rows) / n,
        "mean_episode_length_all": sum(r[2] for r in rows) / n,
    }


@pytest.mark.parametrize("run", ["tiny", "committed"])
@pytest.mark.parametrize("actor", ["online", "target"])
def test_predict_gives_what_armgym_eval_gives(tiny_run, run, actor):
    run_dir = tiny_run if run == "tiny" else COMMITTED
    targets, seed = (40, 77) if run == "tiny" else (20, 5)
    cli = json_head(armgym_cli("eval", run_dir, "--targets", targets, "--seed", seed, "--actor", actor))
    policy = armgym.load_policy(run_dir, actor=actor)
    assert policy.actor == actor == cli["actor"] and policy.algorithm == cli["algorithm"] == "TD3"
    mine = python_eval(policy, targets, seed)
    for key, value in mine.items():
        assert value == pytest.approx(cli[key], abs=1e-6), key
    if run == "committed":
        assert mine["success_rate"] >= 0.9  # a trained policy: the comparison covers successes


@pytest.mark.parametrize("run", ["tiny", "committed"])
@pytest.mark.parametrize("actor", ["online", "target"])
def test_predict_reproduces_the_armgym_predict_path(tiny_run, tmp_path, run, actor):
    run_dir = tiny_run if run == "tiny" else COMMITTED
    out = json.loads(armgym_cli("predict", run_dir, "--actor", actor, "--out", tmp_path))
    policy = armgym.load_policy(run_dir, actor=actor)
    env = policy.make_env(seed=12345)
    obs, _ = env.reset(options={"target": out["target"]})
    path = [env.position]
    for _ in range(out["steps"]):
        obs, r, terminated, truncated, info = env.step(policy.predict(obs))
        path.append(env.position)
        if terminated or truncated:
            break
    assert len(path) == len(out["path"])
    np.testing.assert_allclose(np.array(path), np.array(out["path"]), rtol=0, atol=1e-6)
    assert (terminated or truncated) and info["is_success"] == out["success"]


def test_online_and_target_actors_differ_and_auto_is_the_target(tiny_run):
    online = armgym.load_policy(tiny_run, actor="online")
    target = armgym.load_policy(tiny_run, actor="target")
    auto = armgym.load_policy(tiny_run)
    assert auto.actor == "target"
    obs, _ = armgym.make_vec(online.robot_file, num_envs=8, seed=1, **online.environment).reset()
    a_on, a_t, a_auto = online.predict(obs), target.predict(obs), auto.predict(obs)
    assert not np.allclose(a_on, a_t)
    np.testing.assert_array_equal(a_t, a_auto)
    # One observation in, one action out; flat rows equal the dict form.
    flat = armgym.flatten_obs(obs)
    np.testing.assert_array_equal(online.predict(flat[3]), a_on[3])
    assert np.all(np.abs(a_on) <= 1)


def test_policy_errors(tiny_run, tmp_path):
    with pytest.raises(FileNotFoundError, match="not a directory"):
        armgym.load_policy(tmp_path / "nothing")
    with pytest.raises(FileNotFoundError, match="config.toml"):
        armgym.load_policy(tmp_path)
    with pytest.raises(ValueError, match="actor"):
        armgym.load_policy(tiny_run, actor="best")
    policy = armgym.load_policy(tiny_run)
    with pytest.raises(ValueError, match=r"obs: expected shape \(N, 12\)"):
        policy.predict(np.zeros((2, 11), np.float32))


def test_sac_acts_with_its_mean_action_by_default_and_samples_on_request(tiny_sac_run):
    targets, seed = 40, 77
    cli = json_head(armgym_cli("eval", tiny_sac_run, "--targets", targets, "--seed", seed))
    assert cli["algorithm"] == "SAC" and cli["actions"] == "deterministic"
    policy = armgym.load_policy(tiny_sac_run)
    # Both default to the delivered policy: the averaged actor's mean action.
    assert cli["actor"] == "target" and policy.actor == "target"
    # `predict`'s default is `armgym eval`'s: the mean action, reproduced to 1e-6.
    mine = python_eval(policy, targets, seed)
    for key, value in mine.items():
        assert value == pytest.approx(cli[key], abs=1e-6), key
    # `deterministic=False` (`armgym eval --sample`, the thesis's way) samples: two calls on
    # the same observations differ from each other and from the mean action.
    sampled = json_head(
        armgym_cli("eval", tiny_sac_run, "--targets", targets, "--seed", seed, "--sample")
    )
    assert sampled["actions"] == "predict"
    obs, _ = policy.make_vec(8, seed=1).reset(seed=1)
    mean = policy.predict(obs)
    np.testing.assert_array_equal(mean, policy.predict(obs, deterministic=True))
    a, b = policy.predict(obs, deterministic=False), policy.predict(obs, deterministic=False)
    assert not np.allclose(a, b) and not np.allclose(a, mean)
    assert np.all(np.abs(a) <= 1)
