"""Share of logged rows at the criterion and mean rolling success per 20 000-step window, for
armgym's and SB3's `progress.csv` files (the same column names); with `--length`, also the mean
`rollout/ep_len_mean` of each window's rows.
Usage: python3 windows.py [--length] CRITERION RUN_DIR...   (one line per run)"""
import csv, sys

args = sys.argv[1:]
length = args[0] == "--length"
if length:
    args = args[1:]
criterion, runs = float(args[0]), args[1:]
for run in runs:
    rows = [(int(float(r["time/total_timesteps"])), float(r["rollout/success_rate"]),
             float(r["rollout/ep_len_mean"]))
            for r in csv.DictReader(open(f"{run}/progress.csv")) if r.get("rollout/success_rate")]
    cells = []
    for lo in range(0, 100000, 20000):
        w = [(s, n) for t, s, n in rows if lo <= t < lo + 20000 or (lo == 80000 and t >= 100000)]
        if not w:  # a run still going, or stopped early
            continue
        cell = (f"{lo // 1000}k: {sum(s >= criterion for s, _ in w) / len(w):.2f} / "
                f"{sum(s for s, _ in w) / len(w):.3f}")
        if length:
            cell += f" / {sum(n for _, n in w) / len(w):.3f}"
        cells.append(cell)
    print(run, len(rows), " · ".join(cells))
