"""Cross-check, not part of armgym: Stable-Baselines3's TD3 on a numpy reimplementation of E1 UR3.

The environment follows THESIS_CODE.md §1 with the kinematics idealised: the end-effector moves
exactly to p + 0.04 * clip(a, -1, 1) when that point lies in the Search box (IK assumed to
succeed, which armgym's E1 UR3 environment confirms: 2 000 random-action episodes ended 1 999
times outside the Search box and once in a self-collision), else it stays and the episode is
truncated; reward -||p - target||, success (terminated) below 0.01 m, time limit 100 steps,
targets uniform in the Target box, home (0.35, 0, 0.28). The velocity entries of the
observation are zero ("zero", armgym's velocity = "final") or the step's mean velocity
Δp / 0.1 s ("mean", armgym's velocity = "mean"). Agent: SB3 2.2.1 TD3 at the published settings
(THESIS_CODE.md §2.1: gamma 0.95, lr 1e-3, batch 256, [256, 256, 256], Gaussian action noise
0.1, SB3 < 2.3 defaults train_freq = (1, "episode"), gradient_steps = -1), one torch thread.
Prints the first logged time step at which SB3's rollout/success_rate reached 0.98
(log_interval = 10 episodes), as THESIS_CODE.md §2.2 computes it.

Usage: python anchor.py SEED zero|mean STEPS OUTDIR   (see README.md beside this file)
"""
import sys, os, numpy as np, gymnasium as gym
from gymnasium import spaces
import torch
torch.set_num_threads(1)
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

SEARCH_LO = np.array([0.225, -0.175, 0.02]); SEARCH_HI = np.array([0.425, 0.175, 0.32])
TGT_LO = np.array([0.2625, -0.125, 0.045]); TGT_HI = np.array([0.3875, 0.125, 0.145])
HOME = np.array([0.35, 0.0, 0.28])

class E1(gym.Env):
    def __init__(self, vel):
        self.vel = vel
        b = spaces.Box(-1, 1, (3,), np.float32)
        self.action_space = spaces.Box(-1, 1, (3,), np.float32)
        self.observation_space = spaces.Dict({"observation": spaces.Box(-1, 1, (6,), np.float32),
                                              "achieved_goal": b, "desired_goal": b})
    def _obs(self):
        return {"observation": np.concatenate([self.p, self.v]).astype(np.float32),
                "achieved_goal": self.p.astype(np.float32), "desired_goal": self.g.astype(np.float32)}
    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.g = self.np_random.uniform(TGT_LO, TGT_HI)
        self.p = HOME.copy(); self.v = np.zeros(3)
        return self._obs(), {"is_success": bool(np.linalg.norm(self.p - self.g) < 0.01)}
    def step(self, a):
        a = np.clip(a, -1, 1).astype(np.float64)
        cmd = self.p + a * 0.04
        trunc = False
        if np.all(cmd >= SEARCH_LO) and np.all(cmd <= SEARCH_HI):
            self.v = (cmd - self.p) / 0.1 if self.vel == "mean" else np.zeros(3)
            self.p = cmd
        else:
            trunc = True; self.v = np.zeros(3)
        d = np.linalg.norm(self.p - self.g)
        term = bool(d < 0.01)
        return self._obs(), float(-d), term, trunc, {"is_success": term}
    def compute_reward(self, ag, dg, info):
        return -np.linalg.norm(ag - dg, axis=-1)

seed, vel, steps, out = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), sys.argv[4]
os.makedirs(out, exist_ok=True)
env = Monitor(gym.wrappers.TimeLimit(E1(vel), max_episode_steps=100))
model = TD3("MultiInputPolicy", env, gamma=0.95, learning_rate=0.001, batch_size=256,
            policy_kwargs={"net_arch": [256, 256, 256]},
            train_freq=(1, "episode"), gradient_steps=-1,
            action_noise=NormalActionNoise(np.zeros(3), 0.1 * np.ones(3)), seed=seed, device="cpu")
model.set_logger(configure(out, ["csv"]))
import time; t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
import csv
rows = list(csv.DictReader(open(os.path.join(out, "progress.csv"))))
first = next((int(r["time/total_timesteps"]) for r in rows
              if r.get("rollout/success_rate") and float(r["rollout/success_rate"]) >= 0.98), None)
print(f"sb3 {vel} seed {seed} first {first} wall {time.time()-t0:.0f}s final {rows[-1]['rollout/success_rate']}", flush=True)
