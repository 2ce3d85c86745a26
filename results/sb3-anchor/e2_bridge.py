"""Cross-check, not part of armgym: Stable-Baselines3's DDPG trained on armgym's own E2 UR3
environment, so that only the agent differs from `armgym train experiments/ur3_e2_ddpg.toml`.

The environment runs in armgym (`cargo run --release -p armgym-env --example stdio_server --
experiments/ur3_e2_ddpg.toml SEED`: informed IK, self-collision, the obstacle with its 2 mm
margin, the reward with its obstacle term) and is stepped over a pipe, one line per call.
The agent is SB3 2.2.1 DDPG at the published settings (THESIS_CODE.md §2.1: gamma 0.95, lr
1e-3, batch 256, [256, 256, 256], Gaussian action noise 0.1, SB3 < 2.3 defaults
train_freq = (1, "episode"), gradient_steps = -1, learning_starts 100, tau 0.005), the dict
observation (observation = p, v; achieved_goal = p; desired_goal = target) through
MultiInputPolicy, one torch thread, time limit 100 steps (armgym's own truncation).
Prints the first logged time step at which SB3's rollout/success_rate reached 0.80
(log_interval = 10 episodes), as THESIS_CODE.md §2.2 computes it.

Usage: python e2_bridge.py SEED STEPS OUTDIR [SERVER]   (see README.md beside this file)
"""
import os, sys, time, csv
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import DDPG
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bridge_env import Bridge, SERVER, published

seed, steps, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
server = sys.argv[4] if len(sys.argv) > 4 else SERVER
os.makedirs(out, exist_ok=True)
env = Monitor(Bridge(server, seed, "experiments/ur3_e2_ddpg.toml"))
model = DDPG("MultiInputPolicy", env, **published(seed))
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
rows = list(csv.DictReader(open(os.path.join(out, "progress.csv"))))
first = next((int(r["time/total_timesteps"]) for r in rows
              if r.get("rollout/success_rate") and float(r["rollout/success_rate"]) >= 0.80), None)
print(f"sb3 ddpg e2 seed {seed} first {first} wall {time.time()-t0:.0f}s final {rows[-1]['rollout/success_rate']}", flush=True)
