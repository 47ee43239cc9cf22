#!/usr/bin/env bash
# The crowd baselines of record (docs/crowd.md, "Baselines"): every
# configs/crowd/circle{5,20}-<baseline>.yaml, map-{turtlebot3,room32}-<baseline>.yaml and
# fidelity-circle20-{orca,social_force}.yaml under `qplan eval` on 500 test
# episodes of seed 1, each dump replayed by scripts/verify_crowd_episodes.py,
# the summaries written to OUT (default docs/results/crowd/baselines) with the
# tables as OUT/tables.md. Dumps stay in OUT/dumps (not committed: about 70 MB).
# Usage: scripts/crowd_baselines.sh [QPLAN] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
qplan=${1:-build/release/bin/qplan}
out=${2:-docs/results/crowd/baselines}
mkdir -p "$out/dumps"
names=()
for n in 5 20; do
  for b in straight_line orca social_force dwa; do names+=("circle$n-$b"); done
done
for m in turtlebot3 room32; do
  for b in straight_line orca dwa; do names+=("map-$m-$b"); done
done
names+=(fidelity-circle20-orca fidelity-circle20-social_force)
for name in "${names[@]}"; do
  "$qplan" eval "configs/crowd/$name.yaml" --episodes 500 --seed 1 --json \
    --dump-episodes "$out/dumps/$name.jsonl.gz" > "$out/$name.json.partial"
  mv "$out/$name.json.partial" "$out/$name.json"
  /usr/bin/python3 scripts/verify_crowd_episodes.py "$out/dumps/$name.jsonl.gz"
done
/usr/bin/python3 scripts/analysis/crowd_tables.py "$out" > "$out/tables.md"
cat "$out/tables.md"
