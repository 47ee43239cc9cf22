#!/usr/bin/env bash
# The main job: install, build, run the transfer curriculum (empty -> sparse
# -> dense, empty -> special) for Double BP Q and tabular Double Q with both
# config sets -- configs/paper/ (faithful) and configs/qplan/ (recommended) --
# as the two jobs of the sweep configs/sweeps/main.yaml, run side by side on
# the two cores by GNU parallel (docs/scale-out.md), then merge them and write
# one reproduction report over both.
# Usage: scripts/main.sh [OUT_DIR]          (default runs/main; ~11 min on 2 cores)
# Re-running it skips the complete jobs and resumes an interrupted one.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/main}
./scripts/build.sh release
qplan=./build/release/bin/qplan
sweep=configs/sweeps/main.yaml
jobs=$("$qplan" sweep "$sweep" --out "$out" --list)
echo "$jobs" | parallel --will-cite -j 2 --halt soon,fail=1 \
  "$qplan" sweep "$sweep" --out "$out" --job {}
"$qplan" merge "$out"
# The reproduction report (`qplan report`) over both curricula (paper first, as listed).
dirs=()
for id in $jobs; do dirs+=("$out/jobs/$id"); done
"$qplan" report "${dirs[@]}" --out "$out"
echo "table: $out/merged/table.md"
echo "report: $out/report.md"
