#!/bin/bash
# The averaged actor of a SAC run trained before SAC kept one (issue 19, deliverable 5): resume a
# copy of the run from its local 90 000-step checkpoint (checkpoints stay out of git) with
# `agent.actor_average_tau = 0.005`, check that its online actor ends byte-identical to the
# committed one (the average is read by no loss, so training is unchanged), then install the
# averaged actor in the run's policy folder and newest checkpoint. The 10 000 updates from the
# checkpoint forget the average's start (the loaded actor) as 0.995^10000 ≈ e^-50. Afterwards
# `armgym sweep sweeps/thesis_ur3.toml --run-index I` writes the run's
# eval_prediction_target.txt.
#
#   results/sweeps/thesis_ur3/averaged_actor.sh ARMGYM_BINARY RUN_DIR WORK_DIR
set -euo pipefail
bin=$1; run=$2; work=$3
ckpt=$run/checkpoints/step_000090000
[ -d "$ckpt" ] || { echo "$ckpt: no 90 000-step checkpoint" >&2; exit 2; }
rm -rf "$work"; mkdir -p "$work/checkpoints"
cp "$run/config.toml" "$run/progress.csv" "$work/"
cp -r "$ckpt" "$work/checkpoints/"
grep -q actor_average_tau "$work/config.toml" && { echo "$run: already configured" >&2; exit 2; }
sed -i '0,/^\[agent\]$/s//[agent]\nactor_average_tau = 0.005/' "$work/config.toml"
"$bin" train --resume "$work" > "$work/train.log" 2>&1
cmp "$work/policy/actor.bpk" "$run/policy/actor.bpk"
last=$work/checkpoints/step_000100000/agent
cmp "$last/actor.bpk" "$run/checkpoints/step_000100000/agent/actor.bpk"
cp "$work/policy/actor_target.bpk" "$run/policy/"
cp "$last/actor_target.bpk" "$run/checkpoints/step_000100000/agent/"
echo "$run: online actor byte-identical; averaged actor installed"
