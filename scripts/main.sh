#!/usr/bin/env bash
# The main job: install, build, run the transfer curriculum (empty -> sparse
# -> dense, empty -> special) for Double BP Q and tabular Double Q with both
# config sets -- configs/paper/ (faithful) and configs/qplan/ (recommended) --
# and write one reproduction report over both.
# Usage: scripts/main.sh [OUT_DIR]          (default runs/main; ~11 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/main}
./scripts/build.sh release
qplan=./build/release/bin/qplan
# The two sets are independent: run them side by side on the two cores.
mkdir -p "$out"
"$qplan" curriculum configs/paper/curriculum.yaml --out "$out/paper" --no-report --quiet \
  > "$out/paper.log" 2>&1 &
paper=$!
"$qplan" curriculum configs/qplan/curriculum.yaml --out "$out/qplan" --no-report
if ! wait "$paper"; then
  cat "$out/paper.log" >&2
  exit 1
fi
cat "$out/paper.log"
"$qplan" report "$out/paper" "$out/qplan" --out "$out"
echo "report: $out/report.md"
