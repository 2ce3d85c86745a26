"""Mean episode length of a run's logged rows in two phases after its first row at the
criterion: the settling phase up to step SPLIT, and from SPLIT on; and over both (THESIS_CODE.md
§2.2's "mean length from the criterion on"). Reads armgym's and SB3's `progress.csv` alike (the
same column names).
Usage: python3 phases.py CRITERION SPLIT RUN_DIR...   (one line per run)"""
import csv, sys

criterion, split, runs = float(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]
for run in runs:
    rows = [(int(float(r["time/total_timesteps"])), float(r["rollout/success_rate"]),
             float(r["rollout/ep_len_mean"]))
            for r in csv.DictReader(open(f"{run}/progress.csv")) if r.get("rollout/success_rate")]
    first = next((i for i, (_, s, _) in enumerate(rows) if s >= criterion), None)
    if first is None:
        print(run, "never at the criterion")
        continue
    after = rows[first:]
    settling = [n for t, _, n in after if t < split]
    late = [n for t, _, n in after if t >= split]
    mean = lambda xs: f"{sum(xs) / len(xs):.3f}" if xs else "—"
    print(f"{run} first {rows[first][0]} · to {split}: {len(settling)} rows {mean(settling)} · "
          f"from {split}: {len(late)} rows {mean(late)} · all after: {len(after)} rows "
          f"{mean([n for _, _, n in after])}")
