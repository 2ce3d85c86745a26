"""The Gymnasium side of armgym's stdio protocol (`armgym_env::stdio`): one armgym environment
in a child process (`stdio_server EXPERIMENT SEED [INDEX]`), as a goal-conditioned `gym.Env` with the
dict observation (observation = p, v; achieved_goal = p; desired_goal = target).
A test tool, not part of armgym."""
import os, subprocess
import numpy as np, gymnasium as gym
from gymnasium import spaces

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SERVER = os.path.join(ROOT, "target/release/examples/stdio_server")


class Bridge(gym.Env):
    def __init__(self, server, seed, experiment, index=0):
        b = spaces.Box(-10, 10, (3,), np.float32)
        self.action_space = spaces.Box(-1, 1, (3,), np.float32)
        self.observation_space = spaces.Dict({"observation": spaces.Box(-10, 10, (6,), np.float32),
                                              "achieved_goal": b, "desired_goal": b})
        self.proc = subprocess.Popen([server, os.path.join(ROOT, experiment), str(seed), str(index)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1,
                                     cwd=ROOT)

    def _call(self, line):
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        reply = self.proc.stdout.readline().split()
        if not reply or reply[0] == "error:":
            raise RuntimeError(f"server: {' '.join(reply)} (request {line!r})")
        return [float(x) for x in reply]

    def observe(self):
        """The current state without a reset: on a fresh server, copy INDEX's first episode."""
        r = self._call("observe")
        return self._obs(r), {"is_success": bool(r[12])}

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.write("quit\n")
            self.proc.stdin.close()
            self.proc.wait()

    @staticmethod
    def _obs(v):
        v = np.asarray(v[:12], np.float32)
        return {"observation": v[:6], "achieved_goal": v[6:9], "desired_goal": v[9:12]}

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        r = self._call("reset")
        return self._obs(r), {"is_success": bool(r[12])}

    def step(self, a):
        a = np.clip(a, -1, 1)
        r = self._call("step " + " ".join(repr(float(x)) for x in a))
        return self._obs(r), r[12], bool(r[13]), bool(r[14]), {"is_success": bool(r[15])}


def published(seed):
    """SB3 keyword arguments of the published runs (THESIS_CODE.md §2.1) for TD3 and DDPG:
    gamma 0.95, lr 1e-3, batch 256, [256, 256, 256], Gaussian action noise 0.1, and SB3 < 2.3's
    train_freq = (1, "episode"), gradient_steps = -1."""
    from stable_baselines3.common.noise import NormalActionNoise
    return dict(gamma=0.95, learning_rate=0.001, batch_size=256,
                policy_kwargs={"net_arch": [256, 256, 256]},
                train_freq=(1, "episode"), gradient_steps=-1,
                action_noise=NormalActionNoise(np.zeros(3), 0.1 * np.ones(3)), seed=seed, device="cpu")


def prediction_test(act, experiment, server=SERVER, n=100, seed=12345, as_armgym_eval=False):
    """THESIS_CODE.md §2.3's prediction test of a policy `act(obs) -> action`: `n` episodes on
    targets drawn by a fresh environment of `experiment` seeded `seed`; the success rate, and the
    mean reward, length and final distance summed over the successful episodes, divided by `n`.
    By default the `n` targets are one environment's first `n` episodes; with `as_armgym_eval`
    they are the first episode of copies 0…n−1 (a server each), the targets `armgym eval --seed
    SEED --targets N` tests, so that the two libraries' policies meet the same targets."""
    env = None if as_armgym_eval else Bridge(server, seed, experiment)
    succ = rew = length = ape = 0.0
    failed = []
    for i in range(n):
        if as_armgym_eval:
            env = Bridge(server, seed, experiment, index=i)
            obs, _ = env.observe()
        else:
            obs, _ = env.reset()
        total, steps, done = 0.0, 0, False
        while not done:
            obs, r, term, trunc, info = env.step(act(obs))
            total += r; steps += 1; done = term or trunc
        if info["is_success"]:
            succ += 1; rew += total; length += steps
            ape += float(np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]))
        else:
            failed.append(i)
        if as_armgym_eval:
            env.close()
    if not as_armgym_eval:
        env.close()
    return {"success_rate": succ / n, "mean_reward": rew / n, "mean_episode_length": length / n,
            "mean_abs_position_error": ape / n, "failed_targets": failed}


def training_metrics(rows, criterion):
    """THESIS_CODE.md §2.2 on logged rows (SB3's `progress.csv`, every 10 episodes; armgym's has
    the same columns): rows, share of rows at `criterion`, highest and final rolling success,
    the last step, and from the first row at the criterion on its step and the mean
    `ep_rew_mean` and `ep_len_mean`."""
    rows = [r for r in rows if r.get("rollout/success_rate")]
    sr = [float(r["rollout/success_rate"]) for r in rows]
    first = next((i for i, s in enumerate(sr) if s >= criterion), None)
    out = {"rows": len(rows), "fraction_at_criterion": sum(s >= criterion for s in sr) / len(rows),
           "max_success": max(sr), "final_success": sr[-1],
           "total_timesteps": int(float(rows[-1]["time/total_timesteps"]))}
    if first is not None:
        after = rows[first:]
        out["first_step_at_criterion"] = int(float(rows[first]["time/total_timesteps"]))
        out["mean_reward_from_criterion"] = float(np.mean([float(r["rollout/ep_rew_mean"]) for r in after]))
        out["mean_length_from_criterion"] = float(np.mean([float(r["rollout/ep_len_mean"]) for r in after]))
    return out
