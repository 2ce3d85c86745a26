#!/usr/bin/env bash
# Side by side, on this machine, in one invocation: the time of one gradient update of armgym
# (`armgym bench train`), Stable-Baselines3 (PyTorch) and SBX (JAX) at the published settings
# (batch 256, [256, 256, 256], two critics), for TD3, DDPG and SAC on one and two threads, in
# interleaved rounds (every cell once per round, so that the host's drift hits all alike).
# Writes a Markdown table with the CPU's name and flags. Not run by CI (issue 21).
#
#   bash tests/speed/compare.sh [--rounds R] [--steps N] [--updates U] [--algos "td3 ddpg sac"]
#        [--threads "1 2"] [--venv DIR] [--armgym BIN] [--baseline BIN] [--out FILE] [--note TEXT]
#
# --steps: environment steps of `armgym bench train` (about as many updates after the first 100);
# --updates: the Python libraries' timed gradient steps (after an untimed warm-up / compilation);
# --baseline: a second armgym binary (e.g. an older commit's) timed in the same rounds;
# --venv: where the Python side lives (default ~/.cache/armgym-speed-venv; created and
#   filled from tests/speed/requirements.txt when it lacks the libraries).
# Every process is pinned with taskset to as many CPUs as it has threads (CPUs 0 or 0-1), so a
# "one thread" library cannot use a second core behind its flags (XLA does otherwise). Per
# update: wall time (median and range over the rounds) and CPU time (user + system of every
# thread: for armgym the whole process's over its updates, for Python the timed train() calls').
set -euo pipefail

ARGS="$*"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
ROUNDS=3
STEPS=3000
UPDATES=1000
ALGOS="td3 ddpg sac"
THREADS="1 2"
VENV="${ARMGYM_SPEED_VENV:-$HOME/.cache/armgym-speed-venv}"
ARMGYM="$ROOT/target/release/armgym"
BASELINE=""
OUT="$ROOT/results/bench/speed_compare.md"
NOTE=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) ROUNDS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --updates) UPDATES="$2"; shift 2 ;;
    --algos) ALGOS="$2"; shift 2 ;;
    --threads) THREADS="$2"; shift 2 ;;
    --venv) VENV="$2"; shift 2 ;;
    --armgym) ARMGYM="$2"; shift 2 ;;
    --baseline) BASELINE="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --note) NOTE="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "compare.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

[ -x "$ARMGYM" ] || { echo "compare.sh: no armgym binary at $ARMGYM (cargo build --release --workspace)" >&2; exit 2; }
[ -z "$BASELINE" ] || [ -x "$BASELINE" ] || { echo "compare.sh: --baseline $BASELINE is not executable" >&2; exit 2; }
command -v taskset >/dev/null || { echo "compare.sh: taskset (util-linux) is needed" >&2; exit 2; }

PY="$VENV/bin/python"
if ! { [ -x "$PY" ] && "$PY" -c "import stable_baselines3, sbx, torch, jax" 2>/dev/null; }; then
  echo "compare.sh: installing the Python side into $VENV (tests/speed/requirements.txt)" >&2
  [ -x "$PY" ] || python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q -r "$HERE/requirements.txt"
fi

experiment() {
  case "$1" in
    td3) echo "$ROOT/experiments/ur3_e1_td3.toml" ;;
    ddpg) echo "$ROOT/experiments/ur3_e1_ddpg.toml" ;;
    sac) echo "$ROOT/experiments/ur3_e1_sac.toml" ;;
    *) echo "compare.sh: unknown algorithm '$1' (td3, ddpg, sac)" >&2; exit 2 ;;
  esac
}
cpus() { if [ "$1" = 1 ]; then echo 0; else echo "0-$(( $1 - 1 ))"; fi; }

RAW="$(mktemp)"
trap 'rm -f "$RAW" "$RAW.out" "$RAW.time"' EXIT

# One armgym measurement: the bench's JSON (ms per update) and the process's CPU time.
run_armgym() { # label bin algo threads
  local label="$1" bin="$2" algo="$3" t="$4"
  taskset -c "$(cpus "$t")" /usr/bin/time -f '%U %S' -o "$RAW.time" \
    "$bin" bench train "$(experiment "$algo")" --steps "$STEPS" --threads "$t" > "$RAW.out"
  "$PY" - "$label" "$algo" "$t" "$RAW.out" "$RAW.time" >> "$RAW" <<'EOF'
import json, sys
label, algo, t, out, tim = sys.argv[1:]
j, _ = json.JSONDecoder().raw_decode(open(out).read())
user, sys_ = map(float, open(tim).read().split()[-2:])
print(json.dumps({"lib": label, "algo": algo, "threads": int(t), "updates": j["updates"],
                  "ms_per_update": j["ms_per_update"],
                  "cpu_ms_per_update": 1e3 * (user + sys_) / max(1, j["updates"]),
                  "parts_ms": {k: 1e3 * v / max(1, j["updates"])
                               for k, v in j["seconds"].get("update", {}).items()}}))
EOF
}

for round in $(seq 1 "$ROUNDS"); do
  for algo in $ALGOS; do
    for t in $THREADS; do
      echo "round $round: $algo, $t thread(s)" >&2
      run_armgym armgym "$ARMGYM" "$algo" "$t"
      [ -z "$BASELINE" ] || run_armgym baseline "$BASELINE" "$algo" "$t"
      for lib in sb3 sbx; do
        taskset -c "$(cpus "$t")" "$PY" "$HERE/python_update.py" "$lib" "$algo" "$t" \
          --updates "$UPDATES" | tail -n 1 >> "$RAW"
      done
    done
  done
done

mkdir -p "$(dirname "$OUT")"
ARMGYM_ROOT="$ROOT" "$PY" - "$RAW" "$OUT" "$ROUNDS" "$STEPS" "$UPDATES" "$ARMGYM" "$BASELINE" "$NOTE" "$ARGS" <<'EOF'
import json, os, statistics, subprocess, sys, datetime
raw, out, rounds, steps, updates, armgym, baseline, note, _ = sys.argv[1:]
rows = [json.loads(l) for l in open(raw) if l.strip()]
lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
info = dict(l.split(":", 1) for l in lscpu.splitlines() if ":" in l)
name = info.get("Model name", "?").strip()
flags = info.get("Flags", "").split()
simd = [f for f in flags if f.startswith(("avx", "fma", "sse4", "f16c"))]
try:
    commit = subprocess.run(["git", "-C", os.environ["ARMGYM_ROOT"], "rev-parse",
                             "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
except OSError:
    commit = "?"
load = open("/proc/loadavg").read().split()[:3] if os.path.exists("/proc/loadavg") else ["?"]
versions = {}
for r in rows:
    versions.update(r.get("versions", {}))
libs = ["armgym"] + (["baseline"] if baseline else []) + ["sb3", "sbx"]
names = {"armgym": "armgym", "baseline": "armgym (baseline binary)",
         "sb3": "SB3 (PyTorch)", "sbx": "SBX (JAX)"}
def cell(lib, algo, t, key):
    v = [r[key] for r in rows if r["lib"] == lib and r["algo"] == algo and r["threads"] == t]
    if not v:
        return None, ""
    med = statistics.median(v)
    return med, (f"{med:.2f} ({min(v):.2f}–{max(v):.2f})" if len(v) > 1 else f"{med:.2f}")
algos = sorted({r["algo"] for r in rows}, key=["td3", "ddpg", "sac"].index)
threads = sorted({r["threads"] for r in rows})
L = []
L.append("# armgym vs Stable-Baselines3 vs SBX: time of one gradient update\n")
L.append(f"Written by `{('bash tests/speed/compare.sh ' + sys.argv[9]).strip()}` at commit {commit}, "
         f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC; load average "
         f"{' '.join(load)} when it finished.{(' ' + note) if note else ''}\n")
L.append(f"- CPU: **{name}**, {info.get('CPU(s)', '?').strip()} CPUs; SIMD flags: {' '.join(simd)}")
L.append(f"- Settings: batch 256, [256, 256, 256] ReLU, two critics (TD3, SAC), gamma 0.95, "
         f"lr 1e-3; observation 12, action 3 (UR3 E1).")
L.append(f"- armgym: `armgym bench train experiments/ur3_e1_ALGO.toml --steps {steps} --threads T` "
         f"(update time over its updates: targets, critics, actor, Polyak; binary {armgym}"
         + (f"; baseline {baseline}" if baseline else "") + ").")
L.append(f"- Python: `tests/speed/python_update.py LIB ALGO T --updates {updates}` — "
         f"`train(gradient_steps=100, batch_size=256)` on a filled buffer, after one untimed call "
         f"(allocation, XLA compilation); " + ", ".join(f"{k} {v}" for k, v in sorted(versions.items())) + ".")
L.append(f"- Every process pinned to T CPUs (`taskset`); {rounds} interleaved round(s); each cell: "
         f"median (min–max) over the rounds.\n")
for key, title in (("ms_per_update", "Wall time per update (ms)"),
                   ("cpu_ms_per_update", "CPU time per update (ms, user + system, all threads)")):
    L.append(f"## {title}\n")
    L.append("| algorithm | threads | " + " | ".join(names[l] for l in libs)
             + " | best Python / armgym |")
    L.append("|---|---:|" + "---:|" * len(libs) + "---:|")
    for algo in algos:
        for t in threads:
            vals = {l: cell(l, algo, t, key) for l in libs}
            ours = vals["armgym"][0]
            py = [vals[l][0] for l in ("sb3", "sbx") if vals[l][0] is not None]
            ratio = f"{min(py) / ours:.2f}×" if ours and py else ""
            L.append(f"| {algo.upper()} | {t} | " + " | ".join(vals[l][1] for l in libs)
                     + f" | {ratio} |")
    L.append("")
parts = [r for r in rows if r["lib"] in ("armgym", "baseline") and "parts_ms" in r]
if parts:
    L.append("## armgym's update by part (ms per update, median over the rounds)\n")
    L.append("| binary | algorithm | threads | targets | critics | actor | Polyak |")
    L.append("|---|---|---:|---:|---:|---:|---:|")
    for lib in ("armgym", "baseline"):
        for algo in algos:
            for t in threads:
                ps = [r["parts_ms"] for r in parts if r["lib"] == lib and r["algo"] == algo and r["threads"] == t]
                if ps:
                    med = {k: statistics.median(p[k] for p in ps) for k in ps[0]}
                    L.append(f"| {names[lib]} | {algo.upper()} | {t} | " + " | ".join(
                        f"{med.get(k, 0):.2f}" for k in ("targets_s", "critic_s", "actor_s", "polyak_s")) + " |")
    L.append("")
L.append("## Raw measurements\n")
L.append("```")
L.extend(json.dumps(r) for r in rows)
L.append("```")
tmp = out + ".partial"
open(tmp, "w").write("\n".join(L) + "\n")
os.replace(tmp, out)
print("\n".join(L))
EOF
