"""Cross-check, not part of armgym: Stable-Baselines3 2.2.1's SAC trained for the full published
run on armgym's own E1 UR3 environment, to see whether the 0.03-step longer episodes of armgym's
SAC after the criterion (results/sweeps/thesis_ur3/README.md, "Where Table 5.4 (E1) stands") are
armgym's or the algorithm's on this environment.

The environment is `experiments/ur3_e1_sac.toml`'s, served by the `stdio_server` example
(`results/sb3-anchor/bridge_env.py`). The agent is SB3 2.2.1 SAC at the published settings
(THESIS_CODE.md §2.1: gamma 0.95, lr 1e-3, batch 256, [256, 256, 256], n_critics 2,
NormalActionNoise sigma 0.1 — SAC included —, train_freq 1, gradient_steps 1, ent_coef and
target_entropy 'auto', log_std_init -3; SB3 2.2.1's defaults otherwise), MultiInputPolicy, one
torch thread. Then THESIS_CODE.md §2.2's training metrics from SB3's own progress.csv (first step
at 0.98, share of rows at it, mean ep_rew_mean and ep_len_mean from that row on) and §2.3's
prediction test: 100 episodes on targets drawn by a fresh environment seeded 12345, sampled
(`predict`'s default for SAC, the thesis's way) and with the mean action; sums over the
successful episodes divided by 100.

Usage: python sac_bridge.py SEED STEPS OUTDIR   (see README.md beside this file)
"""
import os, sys, time, csv, json
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import SAC
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure
from stable_baselines3.common.noise import NormalActionNoise

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "sb3-anchor"))
from bridge_env import Bridge, SERVER, prediction_test, training_metrics

EXPERIMENT = "experiments/ur3_e1_sac.toml"
CRITERION = 0.98


seed, steps, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
os.makedirs(out, exist_ok=True)
env = Monitor(Bridge(SERVER, seed, EXPERIMENT))
model = SAC("MultiInputPolicy", env, gamma=0.95, learning_rate=0.001, batch_size=256,
            policy_kwargs={"net_arch": [256, 256, 256], "n_critics": 2, "log_std_init": -3},
            train_freq=1, gradient_steps=1, ent_coef="auto", target_entropy="auto",
            action_noise=NormalActionNoise(np.zeros(3), 0.1 * np.ones(3)), seed=seed, device="cpu")
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
wall = time.time() - t0
metrics = training_metrics(list(csv.DictReader(open(os.path.join(out, "progress.csv")))), CRITERION)
sampled = prediction_test(lambda o: model.predict(o, deterministic=False)[0], EXPERIMENT)
mean_action = prediction_test(lambda o: model.predict(o, deterministic=True)[0], EXPERIMENT)
result = {"lib": "sb3-2.2.1", "algo": "sac", "experiment": EXPERIMENT, "seed": seed, "steps": steps,
          "wall_s": round(wall), "training": metrics, "prediction_sampled": sampled,
          "prediction_mean_action": mean_action}
with open(os.path.join(out, "result.json"), "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result), flush=True)
