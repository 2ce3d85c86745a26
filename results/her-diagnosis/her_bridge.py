"""Cross-check, not part of armgym: Stable-Baselines3 2.2.1's TD3 or SAC with HerReplayBuffer on
armgym's own E1 UR3 environment (served by the `stdio_server` example, `bridge_env.py`), at the
published settings (THESIS_CODE.md §2.1: gamma 0.95, lr 1e-3, batch 256, [256, 256, 256],
n_critics 2, NormalActionNoise sigma 0.1 — SAC included —, HER future with n_sampled_goal 4,
copy_info_dict False, handle_timeout_termination True; SB3 2.2.1 defaults otherwise:
TD3 train_freq (1, "episode"), gradient_steps -1; SAC train_freq 1, gradient_steps 1,
ent_coef/target_entropy 'auto', log_std_init -3). MultiInputPolicy, one torch thread.
compute_reward is E1's, -||achieved - desired|| (the environment does not normalise E1).

Prints the first logged step at which rollout/success_rate reached 0.98, the success rate and
mean episode length at the last logged row, and the mean episode length over the rows.

Usage: python her_bridge.py td3|sac SEED STEPS OUTDIR [EXPERIMENT]
"""
import os, sys, time, csv, json
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import TD3, SAC, HerReplayBuffer
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "sb3-anchor"))
from bridge_env import Bridge, SERVER, published


class GoalBridge(Bridge):
    def compute_reward(self, achieved_goal, desired_goal, info):
        return -np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)


algo, seed, steps, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
experiment = sys.argv[5] if len(sys.argv) > 5 else f"experiments/ur3_e1_{algo}_her.toml"
os.makedirs(out, exist_ok=True)
env = Monitor(GoalBridge(SERVER, seed, experiment))
kw = published(seed)
kw["policy_kwargs"] = {"net_arch": [256, 256, 256], "n_critics": 2}
kw["replay_buffer_class"] = HerReplayBuffer
kw["replay_buffer_kwargs"] = {"goal_selection_strategy": "future", "n_sampled_goal": 4}
if algo == "sac":
    # SB3 2.2.1 SAC defaults: train_freq 1, gradient_steps 1.
    kw["train_freq"], kw["gradient_steps"] = 1, 1
    model = SAC("MultiInputPolicy", env, **kw)
else:
    model = TD3("MultiInputPolicy", env, **kw)
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
rows = list(csv.DictReader(open(os.path.join(out, "progress.csv"))))
rows = [r for r in rows if r.get("rollout/success_rate")]
first = next((int(r["time/total_timesteps"]) for r in rows
              if float(r["rollout/success_rate"]) >= 0.98), None)
lens = [float(r["rollout/ep_len_mean"]) for r in rows]
print(json.dumps({"lib": "sb3-2.2.1", "algo": algo + "_her", "seed": seed, "steps": steps,
                  "first_0.98": first, "final_success": float(rows[-1]["rollout/success_rate"]),
                  "final_ep_len": lens[-1], "min_ep_len": min(lens),
                  "wall_s": round(time.time() - t0)}), flush=True)
