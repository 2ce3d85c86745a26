"""The README's tables: one row per run of SB3 (`SEED/result.json`, its training figures computed
from SB3's progress.csv) and of armgym (`summary.json`, `eval_prediction.txt` and
`eval_prediction_target.txt` of a committed run), THESIS_CODE.md §2.2/§2.3's figures.
Cells: first step at the 0.80 criterion, share of logged rows at it, highest rolling success,
mean reward and length from the criterion on; prediction tests as success · mean reward ·
mean length · position error (sums over the successes divided by 100).
With `--sac` first the two prediction columns are SAC's: sampled actions (the thesis's way;
armgym's `eval_prediction.txt`) and the mean action (`eval_prediction_deterministic.txt`).
Usage: python3 table.py [--sac] SB3_RUN... -- ARMGYM_RUN..."""
import csv, json, sys


def prediction(p):
    return (f"{p['success_rate']:.2f} · {p['mean_reward']:.3f} · {p['mean_episode_length']:.2f} · "
            f"{1000 * p['mean_abs_position_error']:.1f} mm")


def highest(run):
    return max(float(r["rollout/success_rate"]) for r in csv.DictReader(open(f"{run}/progress.csv"))
               if r.get("rollout/success_rate"))


def row(name, first, share, high, rew, length, trained, target):
    first = f"{first:,}".replace(",", " ") if first is not None else "never"
    rew = f"{rew:.3f}" if rew is not None else "—"
    length = f"{length:.3f}" if length is not None else "—"
    line = f"| {name} | {first} | {100 * share:.2f} % | {high:.2f} | {rew} | {length} | {trained} | {target} |"
    print(line.replace("-", "\u2212"))


sac = len(sys.argv) > 1 and sys.argv[1] == "--sac"
if sac:
    sys.argv.pop(1)
SB3_TESTS = ("prediction_sampled", "prediction_mean_action") if sac else ("prediction_trained", "prediction_target")
FILES = (("eval_prediction.txt", "eval_prediction_deterministic.txt") if sac
         else ("eval_prediction.txt", "eval_prediction_target.txt"))
split = sys.argv.index("--") if "--" in sys.argv else len(sys.argv)
for run in sys.argv[1:split]:
    r = json.load(open(f"{run}/result.json"))
    t = r["training"]
    row(f"SB3 seed {r['seed']}", t.get("first_step_at_criterion"), t["fraction_at_criterion"],
        t["max_success"], t.get("mean_reward_from_criterion"), t.get("mean_length_from_criterion"),
        *(prediction(r[k]) for k in SB3_TESTS))
for run in sys.argv[split + 1:]:
    s = json.load(open(f"{run}/summary.json"))
    tests = []
    for f in FILES:
        text = open(f"{run}/{f}").read()
        tests.append(prediction(json.loads(text[: text.index("\n}") + 2])))
    seed = run.rstrip("/").rsplit("seed", 1)[-1]
    row(f"armgym seed {seed}", s.get("first_step_at_criterion"), s["fraction_at_criterion"],
        highest(run), s.get("mean_reward_from_criterion"), s.get("mean_length_from_criterion"), *tests)
