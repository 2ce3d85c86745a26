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

Then runs the prediction test (THESIS_CODE.md §2.3: 100 targets, environment seed 12345, the
targets `armgym eval` tests: copy i's first episode for target i) of the trained actor (SB3's `predict`, the thesis's way) and of DDPG's Polyak-averaged
target actor, and prints one JSON line.

It writes OUTDIR/result.json: THESIS_CODE.md §2.2's training metrics computed from SB3's own
progress.csv (first step at the 0.80 criterion, share of logged rows at it, highest rolling
success, mean ep_rew_mean and ep_len_mean from the first row at it on) and the two prediction
tests.

Usage: python e2_bridge.py SEED STEPS OUTDIR [SERVER] [EXPERIMENT]   (see README.md beside this file)
       python e2_bridge.py --metrics OUTDIR...   (the training metrics of finished runs, JSON lines)
       python e2_bridge.py --predict OUTDIR SERVER EXPERIMENT   (the prediction tests of OUTDIR/model.zip)
EXPERIMENT defaults to experiments/ur3_e2_ddpg.toml; any E2 DDPG experiment of the same action
and observation sizes works (for instance experiments/irb14000_left_e2_ddpg.toml).
"""
import os, sys, time, csv, json
import numpy as np
import torch
torch.set_num_threads(1)
from stable_baselines3 import DDPG
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.logger import configure

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bridge_env import Bridge, SERVER, published, prediction_test, training_metrics

CRITERION = 0.80


def read_rows(out):
    return list(csv.DictReader(open(os.path.join(out, "progress.csv"))))


if sys.argv[1] == "--metrics":
    for d in sys.argv[2:]:
        print(json.dumps({"run": d, **training_metrics(read_rows(d), CRITERION)}), flush=True)
    sys.exit(0)


def target_actor_of(model):
    def act(obs):
        t, _ = model.policy.obs_to_tensor(obs)
        with torch.no_grad():
            return model.actor_target(t).cpu().numpy()[0]
    return act


def prediction_tests(model, experiment, server):
    trained = prediction_test(lambda o: model.predict(o, deterministic=True)[0], experiment, server,
                              as_armgym_eval=True)
    target = prediction_test(target_actor_of(model), experiment, server, as_armgym_eval=True)
    return {"prediction_trained": trained, "prediction_target": target}


if sys.argv[1] == "--predict":
    out, server, experiment = sys.argv[2:5]
    model = DDPG.load(os.path.join(out, "model.zip"), device="cpu")
    print(json.dumps({"run": out, "experiment": experiment, **prediction_tests(model, experiment, server)}),
          flush=True)
    sys.exit(0)

seed, steps, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
server = sys.argv[4] if len(sys.argv) > 4 else SERVER
EXPERIMENT = sys.argv[5] if len(sys.argv) > 5 else "experiments/ur3_e2_ddpg.toml"
os.makedirs(out, exist_ok=True)
env = Monitor(Bridge(server, seed, EXPERIMENT))
model = DDPG("MultiInputPolicy", env, **published(seed))
model.set_logger(configure(out, ["csv"]))
t0 = time.time()
model.learn(total_timesteps=steps, log_interval=10)
wall = time.time() - t0
model.save(os.path.join(out, "model.zip"))
rows = read_rows(out)
metrics = training_metrics(rows, CRITERION)
print(f"sb3 ddpg e2 seed {seed} first {metrics.get('first_step_at_criterion')} wall {wall:.0f}s "
      f"final {rows[-1]['rollout/success_rate']}", flush=True)
result = {"lib": "sb3-2.2.1", "algo": "ddpg", "experiment": EXPERIMENT, "seed": seed, "steps": steps,
          "wall_s": round(wall), "training": metrics, **prediction_tests(model, EXPERIMENT, server)}
with open(os.path.join(out, "result.json"), "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result), flush=True)
