"""Stable-Baselines3's TD3 trained on armgym's UR3 E1 environment through the Python package
(not run by CI: it needs PyTorch), then the thesis's prediction test.

The environment is ``experiments/ur3_e1_td3.toml``'s (task e1, step 0.04 m, 100 steps, quintic
profile, zero velocity, thesis IK preset), one copy from ``armgym.make`` in SB3's ``Monitor`` and
``DummyVecEnv`` as the thesis's training scripts wrapped theirs. The agent has the published
settings (THESIS_CODE.md §2.1): ``MultiInputPolicy``, gamma 0.95, learning rate 1e-3, batch 256,
``net_arch`` [256, 256, 256], Gaussian action noise sigma 0.1, and SB3 2.2.1's defaults that
later SB3 releases changed: ``train_freq = (1, "episode")``, ``gradient_steps = -1``. With
``--her`` (the default) the replay buffer is ``HerReplayBuffer`` (``future``, 4 sampled goals,
``copy_info_dict = False``, ``n_critics = 2``: the thesis's TD3+HER variant), which relabels
through the environment's batch ``compute_reward``; ``--no-her`` is the published TD3 row.

After training, the prediction test (THESIS_CODE.md §2.3): 100 episodes on targets drawn by a
fresh environment seeded 12345, acting with ``model.predict`` (deterministic for TD3) and with
SB3's target actor; success rate, and the mean reward, length and final distance over the
successful episodes divided by 100. One JSON line on stdout; SB3's ``progress.csv`` in OUT.

Usage:
    python crates/python/examples/sb3_td3_her.py [--steps 5000] [--seed 0] [--no-her] [--out DIR]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import TD3, HerReplayBuffer
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import NormalActionNoise

import armgym

ROOT = Path(__file__).resolve().parents[3]
ROBOT = ROOT / "robots" / "ur3.toml"
# experiments/ur3_e1_td3.toml's [environment].
ENVIRONMENT = dict(task="e1", step_size=0.04, max_steps=100, profile="quintic", velocity="final",
                   ik={"preset": "thesis"})


def prediction_test(act, n: int = 100, seed: int = 12345) -> dict:
    env = armgym.make(ROBOT, seed=seed, **ENVIRONMENT)
    succ = rew = length = ape = 0.0
    for _ in range(n):
        obs, _ = env.reset()
        total, steps, done = 0.0, 0, False
        while not done:
            obs, r, terminated, truncated, info = env.step(act(obs))
            total += r
            steps += 1
            done = terminated or truncated
        if info["is_success"]:
            succ += 1
            rew += total
            length += steps
            ape += info["distance"]
    return {"success_rate": succ / n, "mean_reward": rew / n, "mean_episode_length": length / n,
            "mean_abs_position_error": ape / n}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=5000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--her", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--out", default="sb3_td3_run")
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    os.makedirs(args.out, exist_ok=True)

    env = Monitor(armgym.make(ROBOT, seed=args.seed, **ENVIRONMENT))
    kwargs = dict(gamma=0.95, learning_rate=0.001, batch_size=256,
                  policy_kwargs={"net_arch": [256, 256, 256]},
                  train_freq=(1, "episode"), gradient_steps=-1,
                  action_noise=NormalActionNoise(np.zeros(3), 0.1 * np.ones(3)),
                  seed=args.seed, device="cpu")
    if args.her:
        kwargs["replay_buffer_class"] = HerReplayBuffer
        kwargs["replay_buffer_kwargs"] = {"goal_selection_strategy": "future", "n_sampled_goal": 4,
                                          "copy_info_dict": False}
        kwargs["policy_kwargs"]["n_critics"] = 2
    model = TD3("MultiInputPolicy", env, **kwargs)
    model.set_logger(configure(args.out, ["csv"]))
    t0 = time.time()
    model.learn(total_timesteps=args.steps, log_interval=10)
    wall = time.time() - t0
    rows = list(csv.DictReader(open(os.path.join(args.out, "progress.csv"))))
    first = next((int(r["time/total_timesteps"]) for r in rows
                  if r.get("rollout/success_rate") and float(r["rollout/success_rate"]) >= 0.98), None)

    def target_actor(obs):
        t, _ = model.policy.obs_to_tensor(obs)
        with torch.no_grad():
            return model.actor_target(t).cpu().numpy()[0]

    t1 = time.time()
    trained = prediction_test(lambda o: model.predict(o, deterministic=True)[0])
    target = prediction_test(target_actor)
    import stable_baselines3, gymnasium  # noqa: E401
    print(json.dumps({
        "seed": args.seed, "steps": args.steps, "her": args.her, "first_at_0.98": first,
        "train_wall_s": round(wall, 1), "prediction_wall_s": round(time.time() - t1, 1),
        "final_success_rate": rows[-1].get("rollout/success_rate") if rows else None,
        "episodes": rows[-1].get("time/episodes") if rows else None,
        "trained_actor": trained, "target_actor": target,
        "versions": {"stable_baselines3": stable_baselines3.__version__, "torch": torch.__version__,
                     "gymnasium": gymnasium.__version__, "python": sys.version.split()[0]},
    }), flush=True)


if __name__ == "__main__":
    main()
