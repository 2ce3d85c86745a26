"""Where a trained policy's final position error lies: short of the target along the last
step's direction, or beside it.

For N targets drawn uniformly from the run's Target box (Python's `random`, seed S), runs
`armgym predict RUN --target x,y,z [--actor A]` and splits the final error e = p_n - g into
  along  = e . u, u = (g - p_{n-1}) / |g - p_{n-1}|  (negative: the arm stopped short),
  across = |e - along u|,
and reports the means, with the per-axis ratio of the last step's move to what was needed
(axes that needed more than 5 mm). Python is tooling here: armgym does all the work.

    python results/final-step/final_step_error.py RUN [--actor online|target] [--targets 60] [--seed 7]
"""
import argparse, csv, json, math, os, random, subprocess, tempfile, tomllib

p = argparse.ArgumentParser()
p.add_argument("run")
p.add_argument("--actor", default="online")
p.add_argument("--targets", type=int, default=60)
p.add_argument("--seed", type=int, default=7)
p.add_argument("--armgym", default=os.environ.get("ARMGYM", "target/release/armgym"))
a = p.parse_args()

cfg = tomllib.load(open(os.path.join(a.run, "config.toml"), "rb"))
robot = tomllib.load(open(cfg["robot"]["file"], "rb"))
box = robot["tasks"][cfg["environment"]["task"]]["target"]
c, size = box["center"], box["size"]

random.seed(a.seed)
along, across, err, ratio = [], [], [], []
with tempfile.TemporaryDirectory() as tmp:
    for k in range(a.targets):
        g = [c[i] + (random.random() - 0.5) * size[i] for i in range(3)]
        out = os.path.join(tmp, str(k))
        subprocess.run([a.armgym, "predict", a.run, "--target", ",".join(map(repr, g)),
                        "--actor", a.actor, "--out", out], check=True, capture_output=True)
        path = [[float(r[x]) for x in "xyz"] for r in csv.DictReader(open(os.path.join(out, "path.csv")))]
        prev, last = path[-2], path[-1]
        need = [g[i] - prev[i] for i in range(3)]
        n = math.sqrt(sum(x * x for x in need))
        u = [x / n for x in need]
        e = [last[i] - g[i] for i in range(3)]
        al = sum(e[i] * u[i] for i in range(3))
        along.append(al)
        across.append(math.sqrt(max(0.0, sum(x * x for x in e) - al * al)))
        err.append(math.sqrt(sum(x * x for x in e)))
        ratio += [(last[i] - prev[i]) / need[i] for i in range(3) if abs(need[i]) > 0.005]

mean = lambda v: sum(v) / len(v)
print(json.dumps({
    "run": a.run, "actor": a.actor, "targets": a.targets, "seed": a.seed,
    "mean_error": mean(err), "mean_along": mean(along),
    "fraction_short": sum(1 for x in along if x < 0) / len(along),
    "mean_across": mean(across), "mean_move_over_need": mean(ratio),
}))
