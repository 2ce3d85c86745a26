"""Share of logged rows at the criterion and mean rolling success per 20 000-step window, for
armgym's and SB3's `progress.csv` files (the same column names).
Usage: python3 windows.py CRITERION RUN_DIR...   (one line per run)"""
import csv, sys

criterion, runs = float(sys.argv[1]), sys.argv[2:]
for run in runs:
    rows = [(int(float(r["time/total_timesteps"])), float(r["rollout/success_rate"]))
            for r in csv.DictReader(open(f"{run}/progress.csv")) if r.get("rollout/success_rate")]
    cells = []
    for lo in range(0, 100000, 20000):
        w = [s for t, s in rows if lo <= t < lo + 20000 or (lo == 80000 and t >= 100000)]
        cells.append(f"{lo // 1000}k: {sum(s >= criterion for s in w) / len(w):.2f} / {sum(w) / len(w):.3f}")
    print(run, len(rows), " · ".join(cells))
