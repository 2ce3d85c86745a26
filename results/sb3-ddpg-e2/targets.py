"""Which prediction targets each armgym policy misses, beside the straight-line controller
(`a = clip((p_d − p) / step)`) on the same targets, and why each miss ended (the environment's
truncation or termination reason). Targets as `armgym eval --seed S --targets N` draws them:
copy i of N environments seeded S, its first episode (the targets of `e2_bridge.py`'s
prediction tests too). Needs the armgym Python package (`pip install ./crates/python`).

Usage: python targets.py S N RUN...   (runs of one experiment; JSON on stdout)"""
import sys, json, numpy as np, armgym

tseed, n, runs = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]

def first_episodes(envs, act):
    obs, info = envs.reset()
    done = np.zeros(envs.num_envs, bool)
    success = np.zeros(envs.num_envs, bool)
    reason = np.array(["?"] * envs.num_envs, dtype=object)
    while not done.all():
        obs, r, term, trunc, info = envs.step(act(obs))
        ended = (term | trunc) & ~done
        if ended.any():
            fin = info["final_info"]["is_success"]
            success[ended] = np.asarray(fin)[ended]
            fi = info["final_info"]
            why = fi.get("truncation_reason", fi.get("termination_reason"))
            if why is not None:
                reason[ended] = np.asarray(why, dtype=object)[ended]
            done |= ended
    first_episodes.reason = reason
    return success

pol0 = armgym.load_policy(runs[0], actor="online")
step = pol0.environment.get("step_size", 0.04)
straight = first_episodes(pol0.make_vec(n, seed=tseed),
    lambda o: np.clip((o["desired_goal"] - o["achieved_goal"]) / step, -1, 1).astype(np.float32))
res = {"targets_seed": tseed, "n": n, "straight": float(straight.mean()),
       "straight_failed": [int(i) for i in np.flatnonzero(~straight)],
       "blocked": int((~straight).sum()), "runs": {}}
for run in runs:
    for actor in ("online", "target"):
        p = armgym.load_policy(run, actor=actor)
        s = first_episodes(p.make_vec(n, seed=tseed), lambda o: np.asarray(p.predict(o), np.float32))
        res["runs"][f"{run.rstrip('/').split('/')[-1]} {actor}"] = {
            "success": float(s.mean()),
            "on_blocked": f"{int(s[~straight].sum())}/{int((~straight).sum())}",
            "missed_reachable": int((~s & straight).sum()),
            "failed_targets": [int(i) for i in np.flatnonzero(~s)],
            "miss_reasons": dict(zip(*np.unique(first_episodes.reason[~s].astype(str), return_counts=True)))}
print(json.dumps(res, indent=1, default=int))
