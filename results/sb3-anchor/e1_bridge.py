"""Cross-check, not part of armgym: Stable-Baselines3's TD3 trained for the full run on armgym's
own E1 UR3 environment, then the thesis's prediction test — to see where SB3's trained actor's
position error falls on the very environment armgym's TD3 trains on.

The environment is `experiments/ur3_e1_td3.toml`'s, served by the `stdio_server` example
(`bridge_env.py`). The agent is SB3 2.2.1 TD3 at the published settings (THESIS_CODE.md §2.1:
gamma 0.95, lr 1e-3, batch 256, [256, 256, 256], Gaussian action noise 0.1, SB3 < 2.3 defaults
train_freq = (1, "episode"), gradient_steps = -1, policy_delay 2, target noise 0.2 / 0.5),
MultiInputPolicy on the dict observation, one torch thread. After training, the prediction test
(THESIS_CODE.md §2.3): 100 episodes of `model.predict` (deterministic for TD3) on targets drawn
by a fresh environment seeded 12345, and the same with SB3's target actor; the mean reward,
length and final distance over the successful episodes, divided by 100.

Usage: python e1_bridge.py SEED STEPS OUTDIR [SERVER] [EXPERIMENT]   (see README.md beside this
file; EXPERIMENT, relative to the checkout, defaults to UR3 E1 TD3)
"""
import os, sys, time, csv, json
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import TD3
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bridge_env import Bridge, SERVER, published, prediction_test

EXPERIMENT = "experiments/ur3_e1_td3.toml"


seed, steps, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
server = sys.argv[4] if len(sys.argv) > 4 else SERVER
EXPERIMENT = sys.argv[5] if len(sys.argv) > 5 else EXPERIMENT
os.makedirs(out, exist_ok=True)
env = Monitor(Bridge(server, seed, EXPERIMENT))
model = TD3("MultiInputPolicy", env, **published(seed))
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
wall = time.time() - t0
rows = list(csv.DictReader(open(os.path.join(out, "progress.csv"))))
first = next((int(r["time/total_timesteps"]) for r in rows
              if r.get("rollout/success_rate") and float(r["rollout/success_rate"]) >= 0.98), None)


def target_actor(obs):
    t, _ = model.policy.obs_to_tensor(obs)
    with torch.no_grad():
        return model.actor_target(t).cpu().numpy()[0]


trained = prediction_test(lambda o: model.predict(o, deterministic=True)[0], EXPERIMENT, server)
target = prediction_test(target_actor, EXPERIMENT, server)
print(json.dumps({"seed": seed, "first": first, "wall_s": round(wall), "final": rows[-1]["rollout/success_rate"],
                  "trained": trained, "target": target}), flush=True)
