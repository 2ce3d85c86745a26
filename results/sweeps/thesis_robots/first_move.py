"""Where a run's target actor fails and its trained actor does not: the first move of each.

Runs both actors of a run (`armgym train` output) from the home towards `--targets` random
targets of the run's environment (`armgym.make(..., seed=--seed)`), at most 60 steps each, and
prints how the target actor's episodes end, the targets it fails (their range) and, for the
first few, both actors' first actions.

    python3 results/sweeps/thesis_robots/first_move.py RUN_DIR [--targets 200] [--seed 7]

Needs the Python package (crates/python/README.md); run from the repository root (the run's
`robot.file` is relative to it).
"""
import argparse
import tomllib
from collections import Counter
from pathlib import Path

import numpy as np

import armgym


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--targets", type=int, default=200)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    cfg = tomllib.loads((Path(a.run) / "config.toml").read_text())
    env_cfg = dict(cfg["environment"])
    task = env_cfg.pop("task")
    target = armgym.load_policy(a.run, actor="target")
    online = armgym.load_policy(a.run, actor="online")
    env = armgym.make(cfg["robot"]["file"], task=task, seed=a.seed, **env_cfg)
    ends, fails = Counter(), []
    for _ in range(a.targets):
        obs, _ = env.reset()
        goal = obs["desired_goal"].copy()
        first = [np.asarray(p.predict(obs)).reshape(-1) for p in (target, online)]
        end = "still going after 60 steps"
        for t in range(60):
            obs, _, term, trunc, info = env.step(np.asarray(target.predict(obs)).reshape(-1))
            if term or trunc:
                reason = "success" if info["is_success"] else info.get("truncation_reason")
                end = f"{reason} after {t + 1} steps"
                break
        ends[end] += 1
        if not end.startswith("success"):
            fails.append((goal, *first))
    print(a.run, "target actor:", dict(sorted(ends.items())))
    if fails:
        goals = np.array([f[0] for f in fails])
        print(f"  {len(fails)} failed targets in x {goals[:, 0].min():.3f}..{goals[:, 0].max():.3f}, "
              f"y {goals[:, 1].min():.3f}..{goals[:, 1].max():.3f}, "
              f"z {goals[:, 2].min():.3f}..{goals[:, 2].max():.3f}")
        for goal, t, o in fails[:8]:
            print(f"  target {np.round(goal, 3)}: first action, target actor {np.round(t, 2)}, "
                  f"trained actor {np.round(o, 2)}")


if __name__ == "__main__":
    main()
