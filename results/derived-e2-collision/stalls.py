"""Where a trained E2 policy stalls, and whether the target was reachable from there.

Runs a run's policy (`armgym train` output) for 60 steps towards each of `--targets` random
targets, in the environment of the run's `config.toml`. Episodes still going after 60 steps
are *stalls*: the policy has come to rest short of the target. From each stall the
straight-line controller takes over for up to 40 steps, under the thesis's truncation so that
an arrival in contact shows: `success+None` (the target was reachable from there, the policy
stopped short), `success+obstacle` (reaching it from there touches the sphere: stopping short
is what a terminal collision teaches), `fail+REASON`.

    python3 results/derived-e2-collision/stalls.py RUN_DIR [--actor target|online]

Needs the Python package (crates/python/README.md); run from the repository root (the run's
`robot.file` is relative to it).
"""

import argparse
import tomllib
from collections import Counter
from pathlib import Path

import numpy as np

import armgym


def end(info):
    return ("success" if info["is_success"] else "fail") + "+" + str(info.get("truncation_reason"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--actor", default="target")
    ap.add_argument("--targets", type=int, default=100)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    cfg = tomllib.loads((Path(a.run) / "config.toml").read_text())
    env_cfg = dict(cfg["environment"])
    task = env_cfg.pop("task")
    robot = cfg["robot"]["file"]
    policy = armgym.load_policy(a.run, actor=a.actor)
    runs = armgym.make(robot, task=task, seed=a.seed, **env_cfg)
    thesis = dict(env_cfg, collision="truncate", collision_penalty=0.0)
    step = runs.unwrapped.description["options"]["step_size"]
    outcomes, after, offsets = Counter(), Counter(), []
    for _ in range(a.targets):
        obs, info = runs.reset()
        done = False
        for _ in range(60):
            obs, _, term, trunc, info = runs.step(np.asarray(policy.predict(obs)).reshape(-1))
            if term or trunc:
                outcomes[end(info)] += 1
                done = True
                break
        if done:
            continue
        outcomes["stalled"] += 1
        offsets.append(float(np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"])))
        # Replay the same episode under the thesis's rule and hand over at the stall.
        probe = armgym.make(robot, task=task, seed=a.seed, **thesis)
        after[handover(probe, policy, obs["desired_goal"], step)] += 1
    print(a.run, a.actor, dict(sorted(outcomes.items())))
    if offsets:
        print(f"  stalls end {np.mean(offsets) * 100:.2f} cm from the target on average "
              f"({min(offsets) * 100:.2f}..{max(offsets) * 100:.2f})")
    print("  from the stall, the straight line:", dict(sorted(after.items())))


def handover(env, policy, goal, step):
    """The policy for 60 steps towards `goal` from the home, then the straight line."""
    obs, _ = env.reset(options={"target": goal})
    for _ in range(60):
        obs, _, term, trunc, info = env.step(np.asarray(policy.predict(obs)).reshape(-1))
        if term or trunc:
            return "ended before the stall: " + end(info)
    for _ in range(40):
        act = np.clip((obs["desired_goal"] - obs["achieved_goal"]) / step, -1.0, 1.0)
        obs, _, term, trunc, info = env.step(act)
        if term or trunc:
            return end(info)
    return "still going"


if __name__ == "__main__":
    main()
