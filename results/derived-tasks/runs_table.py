#!/usr/bin/env python3
"""Markdown table of runs (sweep outputs or run directories): training summary and the prediction test of
both actors beside the straight-line controller on the same 100 targets.

    python3 results/derived-tasks/runs_table.py results/sweeps/new_arms [more outputs or run dirs]
    python3 results/derived-tasks/runs_table.py --collision RUN_DIR...   # with a collision column
"""
import glob
import json
import os
import sys
import tomllib


def prediction(path):
    """The JSON object at the head of an `armgym eval` file, or None."""
    try:
        with open(path) as f:
            return json.JSONDecoder().raw_decode(f.read())[0]
    except (OSError, ValueError):
        return None


def cell(p):
    if p is None:
        return "–"
    return "%.2f · %.1f mm · %.2f" % (
        p["success_rate"],
        1000 * p["mean_abs_position_error"],
        p["mean_episode_length"],
    )


def rule(c, key):
    """`environment.KEY` and `KEY_penalty` as the run resolved them: the run's own values, else the
    robot file's task's (marked "task"), else the thesis's truncation without penalty (also what
    runs from before the keys did)."""
    env = c["environment"]
    if key in env or key + "_penalty" in env:
        return "%s, %g" % (env.get(key, "truncate"), env.get(key + "_penalty", 0.0))
    try:
        with open(c["robot"]["file"], "rb") as f:
            task = tomllib.load(f).get("tasks", {}).get(env["task"], {})
    except OSError:
        task = {}
    if key in task or key + "_penalty" in task:
        return "%s, %g (task)" % (task.get(key, "truncate"), task.get(key + "_penalty", 0.0))
    return "truncate, 0"


def collision(c):
    """The collision rule, and the failure rule where it is not the thesis's."""
    out = rule(c, "collision")
    failure = rule(c, "failure")
    if failure != "truncate, 0":
        out += "; failure: " + failure
    return out


def main():
    args = sys.argv[1:]
    with_collision = "--collision" in args
    args = [a for a in args if a != "--collision"]
    print(
        "| robot file | task | algorithm | seed | steps |"
        + (" collision, penalty |" if with_collision else "")
        + " first step at criterion | final success"
        " | share of rows at criterion | prediction, trained actor | target actor |"
        " straight line |"
    )
    print("|---|---|---|---:|---:|" + ("---|" if with_collision else "") + "---:|---:|---:|---|---|---|")
    for root in args:
        # A sweep's output (<out>/<experiment>/<variant>/seed<S>) or a run directory itself.
        if os.path.isfile(os.path.join(root, "summary.json")):
            dirs = [root]
        else:
            dirs = sorted(glob.glob(os.path.join(root, "*", "*", "seed*")))
        for d in dirs:
            if not os.path.isfile(os.path.join(d, "summary.json")):
                continue
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            with open(os.path.join(d, "config.toml"), "rb") as f:
                c = tomllib.load(f)
            online = prediction(os.path.join(d, "eval_prediction.txt"))
            target = prediction(os.path.join(d, "eval_prediction_target.txt"))
            straight = online["straight_line"] if online else None
            first = s["first_step_at_criterion"]
            print(
                "| %s | %s | %s | %d | %d |" % (
                    c["robot"]["file"],
                    c["environment"]["task"],
                    c["agent"]["algorithm"].upper(),
                    c["training"]["seed"],
                    s["total_timesteps"],
                )
                + (" %s |" % collision(c) if with_collision else "")
                + " %s | %.2f | %.1f %% | %s | %s | %s |"
                % (
                    "never" if first is None else str(first),
                    s["final_success_rate"],
                    100 * s["fraction_at_criterion"],
                    cell(online),
                    cell(target),
                    cell(straight),
                )
            )


if __name__ == "__main__":
    main()
