#!/usr/bin/env bash
# Reproduces docs/results/ablations.md: the paper's claims that PER, the
# Table 1 rules and transfer each help, checked with the paper-faithful
# configs on seeds 1 2 3 (the same seeds on both sides of every comparison).
# Usage: scripts/analysis/ablations.sh [OUT_DIR]   (QPLAN=path/to/qplan to pick a build)
set -euo pipefail
cd "$(dirname "$0")/../.."
qplan=${QPLAN:-build/release/bin/qplan}
out=${1:-runs/ablations}
seeds=(${SEEDS:-1 2 3})
cur=configs/paper/curriculum.yaml
run() {  # skip runs that already finished, so an interrupted sweep resumes
  local dir=$1; shift
  if [ -f "$dir/curriculum.json" ] || [ -f "$dir/summary.json" ]; then return; fi
  echo "ablations: $dir" >&2
  "$qplan" "$@" --out "$dir" --quiet > /dev/null
}
for s in "${seeds[@]}"; do
  run "$out/per-s$s" curriculum "$cur" --algorithm double_bp_q --seed "$s" --no-report
  run "$out/uniform-s$s" curriculum "$cur" --algorithm double_bp_q --seed "$s" --no-report \
    --set replay.plugin=replay_uniform --set replay.alpha=~ --set replay.beta_start=~
  run "$out/per_rank-s$s" curriculum "$cur" --algorithm double_bp_q --seed "$s" --no-report \
    --set replay.variant=rank
  run "$out/no_rules-s$s" curriculum "$cur" --algorithm double_bp_q --seed "$s" --no-report \
    --stage special --set environment.mask=none
  run "$out/scratch_dense-s$s" train configs/paper/dense.yaml --set seed="$s"
done
/usr/bin/python3 scripts/analysis/ablations.py "$out" "${seeds[@]}"
