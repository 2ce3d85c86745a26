#!/usr/bin/env python3
"""Markdown table of runs (sweep outputs or run directories): training summary and the prediction test of
both actors beside the straight-line controller on the same 100 targets.

    python3 results/derived-tasks/runs_table.py results/sweeps/new_arms [more outputs or run dirs]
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


def main():
    print(
        "| robot file | task | algorithm | seed | steps | first step at criterion | final success"
        " | share of rows at criterion | prediction, trained actor | target actor |"
        " straight line |"
    )
    print("|---|---|---|---:|---:|---:|---:|---:|---|---|---|")
    for root in sys.argv[1:]:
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
                "| %s | %s | %s | %d | %d | %s | %.2f | %.1f %% | %s | %s | %s |"
                % (
                    c["robot"]["file"],
                    c["environment"]["task"],
                    c["agent"]["algorithm"].upper(),
                    c["training"]["seed"],
                    s["total_timesteps"],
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
