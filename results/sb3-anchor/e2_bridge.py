"""Cross-check, not part of armgym: Stable-Baselines3's DDPG (or TD3, with or without HER, flags
below) trained on armgym's own E2 UR3 environment, so that only the agent differs from `armgym
train experiments/ur3_e2_ddpg.toml`.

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

Then runs the prediction test (THESIS_CODE.md §2.3: 100 targets, environment seed 12345, the
targets `armgym eval` tests: copy i's first episode for target i) of the trained actor (SB3's `predict`, the thesis's way) and of DDPG's Polyak-averaged
target actor, and prints one JSON line.

It writes OUTDIR/result.json: THESIS_CODE.md §2.2's training metrics computed from SB3's own
progress.csv (first step at the 0.80 criterion, share of logged rows at it, highest rolling
success, mean ep_rew_mean and ep_len_mean from the first row at it on) and the two prediction
tests.

With `--her` first it trains DDPG+HER instead (THESIS_CODE.md §2.1: HerReplayBuffer, goal
selection "future", n_sampled_goal 4, n_critics 2, copy_info_dict False), the relabelled
rewards answered by armgym itself (the server's `reward` request: `EnvSpec::compute_reward`,
E2's −(d + γ_O/(1 + ‖p − p_O‖)) from the achieved position), the experiment defaulting to
experiments/ur3_e2_ddpg_her.toml.

With `--td3` it trains TD3 (SB3 2.2.1's defaults: policy delay 2, target noise 0.2 clipped at
0.5; two critics, as every TD3), with or without `--her`; the experiment then defaults to
experiments/ur3_e2_td3.toml or experiments/ur3_e2_td3_her.toml.

With `--sac` it trains SAC (THESIS_CODE.md §2.1: the Gaussian action noise 0.1 added to SAC's
sample too, n_critics 2, train_freq 1, gradient_steps 1, ent_coef and target_entropy 'auto',
log_std_init -3; SB3 2.2.1's defaults otherwise), with or without `--her`; the experiment then
defaults to experiments/ur3_e2_sac.toml or experiments/ur3_e2_sac_her.toml. SAC keeps no target
actor, so its prediction tests are the sampled actions (`predict`'s default for SAC, the
thesis's way) and the mean action.

Usage: python e2_bridge.py [--td3|--sac] [--her] SEED STEPS OUTDIR [SERVER] [EXPERIMENT]   (see README.md beside this file)
       python e2_bridge.py --metrics OUTDIR...   (the training metrics of finished runs, JSON lines)
       python e2_bridge.py [--td3|--sac] [--her] --predict OUTDIR SERVER EXPERIMENT   (the prediction tests of OUTDIR/model.zip)
EXPERIMENT defaults to experiments/ur3_e2_ddpg.toml; any E2 DDPG experiment of the same action
and observation sizes works (for instance experiments/irb14000_left_e2_ddpg.toml).
"""
import os, sys, time, csv, json
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import DDPG, SAC, TD3, HerReplayBuffer
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bridge_env import Bridge, SERVER, published, prediction_test, training_metrics

CRITERION = 0.80


def read_rows(out):
    return list(csv.DictReader(open(os.path.join(out, "progress.csv"))))


flags = set()
while len(sys.argv) > 1 and sys.argv[1] in ("--td3", "--sac", "--her"):
    flags.add(sys.argv.pop(1))
if {"--td3", "--sac"} <= flags:
    sys.exit("e2_bridge.py: --td3 and --sac exclude each other")
ALGO = TD3 if "--td3" in flags else SAC if "--sac" in flags else DDPG

if sys.argv[1] == "--metrics":
    for d in sys.argv[2:]:
        print(json.dumps({"run": d, **training_metrics(read_rows(d), CRITERION)}), flush=True)
    sys.exit(0)


class GoalBridge(Bridge):
    """The bridge with HER's relabelling query, answered by armgym's own reward formula."""

    def compute_reward(self, achieved_goal, desired_goal, info):
        a = np.asarray(achieved_goal, np.float32).reshape(-1, 3)
        d = np.asarray(desired_goal, np.float32).reshape(-1, 3)
        pairs = np.concatenate([a, d], axis=1).ravel()
        r = np.asarray(self._call("reward " + " ".join(repr(float(x)) for x in pairs)), np.float32)
        return r if np.ndim(achieved_goal) > 1 else r[0]


def target_actor_of(model):
    def act(obs):
        t, _ = model.policy.obs_to_tensor(obs)
        with torch.no_grad():
            return model.actor_target(t).cpu().numpy()[0]
    return act


def prediction_tests(model, experiment, server):
    if ALGO is SAC:
        sampled = prediction_test(lambda o: model.predict(o, deterministic=False)[0], experiment,
                                  server, as_armgym_eval=True)
        mean = prediction_test(lambda o: model.predict(o, deterministic=True)[0], experiment,
                               server, as_armgym_eval=True)
        return {"prediction_sampled": sampled, "prediction_mean_action": mean}
    trained = prediction_test(lambda o: model.predict(o, deterministic=True)[0], experiment, server,
                              as_armgym_eval=True)
    target = prediction_test(target_actor_of(model), experiment, server, as_armgym_eval=True)
    return {"prediction_trained": trained, "prediction_target": target}


if sys.argv[1] == "--predict":
    out, server, experiment = sys.argv[2:5]
    # A HER model loads only with an environment (its buffer's relabelling needs one).
    env = GoalBridge(server, 0, experiment) if "--her" in flags else None
    model = ALGO.load(os.path.join(out, "model.zip"), env=env, device="cpu")
    print(json.dumps({"run": out, "experiment": experiment, **prediction_tests(model, experiment, server)}),
          flush=True)
    sys.exit(0)


her = "--her" in flags
algo = {TD3: "td3", SAC: "sac", DDPG: "ddpg"}[ALGO] + ("_her" if her else "")
args = sys.argv[1:]
seed, steps, out = int(args[0]), int(args[1]), args[2]
server = args[3] if len(args) > 3 else SERVER
EXPERIMENT = args[4] if len(args) > 4 else f"experiments/ur3_e2_{algo}.toml"
os.makedirs(out, exist_ok=True)
kw = published(seed)
if ALGO is SAC:
    # SB3 2.2.1's SAC defaults, which the thesis's scripts did not change (THESIS_CODE.md §2.1).
    kw.update(train_freq=1, gradient_steps=1, ent_coef="auto", target_entropy="auto")
    kw["policy_kwargs"] = {"net_arch": [256, 256, 256], "n_critics": 2, "log_std_init": -3}
if her:
    env = Monitor(GoalBridge(server, seed, EXPERIMENT))
    # n_critics 2: the thesis's HER runs pass it (DDPG's default is one; TD3's is two anyway).
    kw["policy_kwargs"] = {**kw["policy_kwargs"], "n_critics": 2}
    kw["replay_buffer_class"] = HerReplayBuffer
    kw["replay_buffer_kwargs"] = {"goal_selection_strategy": "future", "n_sampled_goal": 4}
else:
    env = Monitor(Bridge(server, seed, EXPERIMENT))
model = ALGO("MultiInputPolicy", env, **kw)
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
wall = time.time() - t0
model.save(os.path.join(out, "model.zip"))
rows = read_rows(out)
metrics = training_metrics(rows, CRITERION)
print(f"sb3 {algo} e2 seed {seed} first {metrics.get('first_step_at_criterion')} wall {wall:.0f}s "
      f"final {rows[-1]['rollout/success_rate']}", flush=True)
result = {"lib": "sb3-2.2.1", "algo": algo, "experiment": EXPERIMENT, "seed": seed, "steps": steps,
          "wall_s": round(wall), "training": metrics, **prediction_tests(model, EXPERIMENT, server)}
with open(os.path.join(out, "result.json"), "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result), flush=True)
