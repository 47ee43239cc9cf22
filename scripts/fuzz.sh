#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for longer than the test suite does.
# Usage: scripts/fuzz.sh [SECONDS]   (per target, default 600; two at a time)
# Builds the fuzz preset, runs each target with the flags ctest uses on its
# growing corpus (build/fuzz/fuzz/corpus/<target>) and the seeds, then prints
# one row per target: executions, findings (crash, sanitizer report, uncaught
# exception, timeout or out-of-memory; a target stops at its first finding,
# saved as build/fuzz/fuzz/artifacts/<target>-*) and corpus size. Logs:
# build/fuzz/fuzz/logs/<target>.log. Exits 1 if any target had a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
case $seconds in '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;; esac
./scripts/build.sh fuzz
dir=build/fuzz/fuzz
logs=$dir/logs
mkdir -p "$logs" "$dir/artifacts"
export QPLAN_FUZZ_BIN=build/fuzz/bin QPLAN_FUZZ_DIR=$dir QPLAN_FUZZ_SECONDS=$seconds
export QPLAN_FUZZ_FLAGS_LINE
QPLAN_FUZZ_FLAGS_LINE=$(cat "$dir/flags.txt")
run_one() {
  local t dict
  read -r t dict <<<"$1"
  mkdir -p "$QPLAN_FUZZ_DIR/corpus/$t"
  local rc=0
  # shellcheck disable=SC2086
  "$QPLAN_FUZZ_BIN/$t" $QPLAN_FUZZ_FLAGS_LINE $dict -max_total_time="$QPLAN_FUZZ_SECONDS" \
    -artifact_prefix="$QPLAN_FUZZ_DIR/artifacts/$t-" \
    "$QPLAN_FUZZ_DIR/corpus/$t" "$QPLAN_FUZZ_DIR/seeds/$t" >"$QPLAN_FUZZ_DIR/logs/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$QPLAN_FUZZ_DIR/logs/$t.rc"
}
export -f run_one
echo "fuzz: $(wc -l <"$dir/targets.txt") targets, ${seconds} s each, two at a time"
xargs -P 2 -n 1 -d '\n' bash -c 'run_one "$0"' <"$dir/targets.txt"

status=0
printf '| %-20s | %12s | %8s | %11s |\n' target executions findings corpus
printf '|%s|%s|%s|%s|\n' ---------------------- -------------- ---------- -------------
while read -r t _; do
  log=$logs/$t.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  if [ -z "$execs" ]; then  # a finding ends the run before the final stats
    execs=$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#' || true)
  fi
  findings=0
  if [ "$(cat "$logs/$t.rc")" != 0 ]; then
    findings=1
    status=1
  fi
  corpus=$(find "$dir/corpus/$t" -type f | wc -l)
  printf '| %-20s | %12s | %8s | %11s |\n' "$t" "${execs:-?}" "$findings" "$corpus"
  if [ "$findings" != 0 ]; then
    grep -m 3 -E 'ERROR|runtime error|uncaught|Test unit written' "$log" | sed 's/^/    /' >&2 || true
  fi
done <"$dir/targets.txt"
exit "$status"
