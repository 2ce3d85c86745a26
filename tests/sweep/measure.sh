#!/usr/bin/env bash
# The smoke sweep (sweeps/smoke.toml, 4 runs) with 2 workers × 1 thread against the same runs
# one after another (--workers 1, and the same train/eval commands by hand), three times.
#   bash tests/sweep/measure.sh      (needs target/release/armgym)
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=$PWD/target/release/armgym
W=$(mktemp -d /tmp/armgym-sweep-speed.XXXXXX)
mk() { sed -e "s|\"../experiments/smoke_ur3_e1_td3.toml\"|\"$PWD/experiments/smoke_ur3_e1_td3.toml\"|" -e "s|^out = .*|out = \"$1\"|" sweeps/smoke.toml > "$2"; }
t() { local a=$(date +%s.%N); "$@" > /dev/null 2>&1; awk -v a=$a -v b=$(date +%s.%N) 'BEGIN{printf "%.2f", b-a}'; }
for rep in 1 2 3; do
  mk $W/p$rep $W/p$rep.toml; mk $W/s$rep $W/s$rep.toml
  par=$(t $BIN sweep $W/p$rep.toml --workers 2)
  a=$(date +%s.%N); $BIN sweep $W/s$rep.toml --workers 1 > $W/s$rep.out 2>/dev/null; seq=$(awk -v a=$a -v b=$(date +%s.%N) 'BEGIN{printf "%.2f", b-a}')
  # By hand, one after another: the same train and eval commands the sweep's dry run lists.
  hand=$W/h$rep; a=$(date +%s.%N)
  for lr in 0.001 0.0003; do for seed in 0 1; do
    d=$hand/lr$lr/seed$seed
    $BIN train $PWD/experiments/smoke_ur3_e1_td3.toml --set logging.tensorboard=false --set training.checkpoint_every=100 --set training.eval_every=0 --set training.log_interval=2 --set training.save_replay=true --set agent.learning_rate=$lr --set training.total_timesteps=400 --set training.threads=1 --set training.seed=$seed --out $d >/dev/null 2>&1
    $BIN eval $d --targets 100 --seed 12345 --actor online > $d/eval_prediction.txt 2>/dev/null
    $BIN eval $d --targets 100 --seed 12345 --actor target > $d/eval_prediction_target.txt 2>/dev/null
  done; done
  handt=$(awk -v a=$a -v b=$(date +%s.%N) 'BEGIN{printf "%.2f", b-a}')
  inner=$(grep -o "wall [0-9.]* s, children [0-9.]* s in all ([0-9]* children)" $W/s$rep.out)
  echo "rep $rep: parallel(2x1) ${par} s, sequential sweep(1x1) ${seq} s, by hand ${hand:+$handt} s, ratio par/seq $(awk -v p=$par -v s=$seq 'BEGIN{printf "%.2f", p/s}'), par/hand $(awk -v p=$par -v s=$handt 'BEGIN{printf "%.2f", p/s}'), runner overhead per run vs hand $(awk -v s=$seq -v h=$handt 'BEGIN{printf "%.3f", (s-h)/4}') s; sequential sweep: $inner; load $(cut -d' ' -f1-3 /proc/loadavg)"
done
