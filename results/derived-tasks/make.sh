#!/usr/bin/env bash
# Derives E1 and E2 for the six thesis arms (without writing them) and compares them with the
# hand-made tasks. Run from the repository root after `cargo build --release --workspace
# --all-targets`:   bash results/derived-tasks/make.sh
set -u
out=results/derived-tasks
for r in ur3 irb120 irb120_linear irb14000_left irb14000_right epson_ls3; do
  ./target/release/armgym task derive robots/$r.toml --samples 1000 --seed 0 \
    > $out/$r.stdout 2> $out/$r.stderr
  echo "$r: exit $?"
  tail -n 1 $out/$r.stdout > $out/$r.json
done
python3 $out/compare.py $out > $out/table.md
cat $out/table.md
