"""Time of one gradient update of Stable-Baselines3 (PyTorch) or SBX (JAX) at armgym's published
settings, for tests/speed/compare.sh. Not part of armgym, not run by CI.

The settings are the thesis's (THESIS_CODE.md §2.1): batch 256, [256, 256, 256] ReLU, two critics
(TD3, SAC), gamma 0.95, lr 1e-3, tau 0.005, Gaussian action noise sigma 0.1 (TD3, DDPG), SAC's
automatic entropy coefficient. The reaching task's sizes: flat observation 12, action 3.

What is timed is the update alone, as `armgym bench train` reports it: the replay buffer is first
filled with `--fill` random transitions of a stand-in environment with those sizes (no update),
then `train(gradient_steps=CHUNK, batch_size=256)` is called once untimed (PyTorch's first
allocations, XLA's compilation for that chunk size) and `--updates / CHUNK` times timed. Wall
time and this process's CPU time (user + system, every thread) are both reported per update.

Usage: python python_update.py sb3|sbx td3|ddpg|sac THREADS [--updates N] [--chunk C] [--fill F]
Prints one JSON line.
"""
import argparse
import json
import os
import sys
import time

p = argparse.ArgumentParser()
p.add_argument("lib", choices=["sb3", "sbx"])
p.add_argument("algo", choices=["td3", "ddpg", "sac"])
p.add_argument("threads", type=int)
p.add_argument("--updates", type=int, default=1000)
p.add_argument("--chunk", type=int, default=100)
p.add_argument("--fill", type=int, default=2000)
p.add_argument("--seed", type=int, default=0)
a = p.parse_args()

if a.lib == "sbx" and a.threads == 1:
    # Before jax is imported: XLA's CPU client on one thread (compare.sh also pins the process
    # to the given number of CPUs with taskset, which is what really bounds XLA).
    os.environ["XLA_FLAGS"] = (
        os.environ.get("XLA_FLAGS", "")
        + " --xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"
    )

import numpy as np
import gymnasium as gym

if a.lib == "sb3":
    import torch

    torch.set_num_threads(a.threads)
    torch.set_num_interop_threads(1)
    import stable_baselines3 as lib
    from stable_baselines3 import DDPG, SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise

    versions = {"stable_baselines3": lib.__version__, "torch": torch.__version__}
else:
    import jax
    import sbx as lib
    from sbx import DDPG, SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise

    versions = {"sbx": lib.__version__, "jax": jax.__version__}


class Reach(gym.Env):
    """A stand-in with the reaching task's sizes: the update's cost depends on them only."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (12,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)
        self.t = 0

    def _obs(self):
        return self.rng.uniform(-1, 1, 12).astype(np.float32)

    def reset(self, seed=None, options=None):
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        self.t += 1
        obs = self._obs()
        reward = -float(np.linalg.norm(obs[:3] - obs[3:6]))
        return obs, reward, False, self.t >= 100, {}


env = Reach(a.seed)
kw = dict(
    learning_rate=1e-3,
    buffer_size=a.fill + 1000,
    learning_starts=a.fill,
    batch_size=256,
    tau=0.005,
    gamma=0.95,
    seed=a.seed,
    verbose=0,
)
if a.algo == "sac":
    kw["policy_kwargs"] = {"net_arch": [256, 256, 256], "n_critics": 2}
    kw["train_freq"], kw["gradient_steps"] = 1, 1
    model = SAC("MlpPolicy", env, **kw)
else:
    kw["action_noise"] = NormalActionNoise(np.zeros(3), 0.1 * np.ones(3))
    if a.algo == "td3":
        kw["policy_kwargs"] = {"net_arch": [256, 256, 256], "n_critics": 2}
        model = TD3("MlpPolicy", env, **kw)
    else:
        kw["policy_kwargs"] = {"net_arch": [256, 256, 256]}
        model = DDPG("MlpPolicy", env, **kw)

# learning_starts = fill: learn() only collects random transitions (and sets up the logger).
model.learn(total_timesteps=a.fill)
assert model.replay_buffer.size() >= a.fill - 1, model.replay_buffer.size()

model.train(gradient_steps=a.chunk, batch_size=256)  # warm-up / compilation, untimed
rounds = max(1, a.updates // a.chunk)
wall0, cpu0 = time.perf_counter(), time.process_time()
for _ in range(rounds):
    model.train(gradient_steps=a.chunk, batch_size=256)
wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
n = rounds * a.chunk
print(
    json.dumps(
        {
            "lib": a.lib,
            "algo": a.algo,
            "threads": a.threads,
            "updates": n,
            "ms_per_update": 1e3 * wall / n,
            "cpu_ms_per_update": 1e3 * cpu / n,
            "versions": versions,
        }
    ),
    flush=True,
)
