"""Diagnostic: SB3 TD3 (published settings) on the stdio bridge vs on the armgym package, same
SB3 seed and the same environment stream (the package env pre-reset once and unseeded, as the
bridge's server is): the progress.csv rows must agree but for time columns."""
import sys, os, csv, json
import numpy as np, torch, gymnasium as gym
torch.set_num_threads(1)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "sb3-anchor"))
from bridge_env import Bridge, SERVER, published
from stable_baselines3 import TD3
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure
import armgym

# Usage: python results/python/same_curve.py bridge|package STEPS OUTDIR (the stdio_server example built)
which, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]

class Unseeded(gym.Wrapper):
    def reset(self, *, seed=None, options=None):
        return self.env.reset()

if which == "bridge":
    env = Bridge(SERVER, 0, "experiments/ur3_e1_td3.toml")
else:
    e = armgym.make(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "robots", "ur3.toml"), seed=0, task="e1", step_size=0.04, max_steps=100,
                    profile="quintic", velocity="final", ik={"preset": "thesis"})
    e.reset()
    env = Unseeded(e)
model = TD3("MultiInputPolicy", Monitor(env), **published(0))
model.set_logger(configure(out, ["csv"]))
model.learn(total_timesteps=steps, log_interval=10)
