"""How the straight-line controller's episodes on a task end, counting arrivals in contact.

A step can end within the success distance and touch the sphere (or the arm itself) at once.
The thesis's code calls that a success (its `is_success` is the distance alone); since the
fix of the derivation's check it counts as a failure for `armgym task derive`, and under
`collision = "terminate"` for the environment too. This script counts, over random targets,
how the proportional controller's episodes end: `success+None` (reached, no contact),
`success+obstacle` / `success+self_collision` (reached in contact: under the thesis's rule
only), `fail+REASON`.

    python3 results/derived-e2-collision/arrivals.py robots/ARM.toml [TASK] [--rule thesis|task]

`--rule thesis` (default) steps under the thesis's truncation, which shows the arrivals in
contact; `--rule task` under the task's own rule. Needs the Python package
(crates/python/README.md).
"""

import argparse
from collections import Counter

import numpy as np

import armgym


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("robot")
    ap.add_argument("task", nargs="?", default="e2")
    ap.add_argument("--rule", choices=["thesis", "task"], default="thesis")
    ap.add_argument("--targets", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=11)
    a = ap.parse_args()
    opts = {}
    if a.rule == "thesis":
        opts = {"collision": "truncate", "collision_penalty": 0.0}
    env = armgym.make(a.robot, task=a.task, seed=a.seed, **opts)
    step = env.unwrapped.description["options"]["step_size"]
    counts = Counter()
    for _ in range(a.targets):
        obs, info = env.reset()
        while True:
            act = np.clip((obs["desired_goal"] - obs["achieved_goal"]) / step, -1.0, 1.0)
            obs, _, term, trunc, info = env.step(act)
            if term or trunc:
                break
        counts[("success" if info["is_success"] else "fail") + "+" + str(info.get("truncation_reason"))] += 1
    print(a.robot, a.task, a.rule, dict(sorted(counts.items())))


if __name__ == "__main__":
    main()
