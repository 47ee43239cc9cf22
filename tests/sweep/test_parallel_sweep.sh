#!/usr/bin/env bash
# sweep.gnu_parallel: a qplan sweep run by GNU parallel equals a single-process
# run of the same sweep, re-running it is a no-op, and a merge with a job
# missing names it (issue #13).
#
#   test_parallel_sweep.sh BUILD_DIR SOURCE_DIR
#
# 1. `qplan sweep S --out P --list | parallel -j 2 --halt now,fail=1
#    qplan sweep S --out P --job {}`, then `qplan merge P`, with S the 4-job
#    tests/slurm/small_sweep.yaml: exit 0, a folder per listed job;
# 2. `qplan sweep S --out D` (every job, one process) and `qplan merge D`:
#    P/merged/table.csv and D/merged/table.csv (and table.json) are
#    byte-identical;
# 3. the parallel line again: exit 0, every job reported as skipped on stdout,
#    and no file under P/jobs is written (same size and mtime for every file);
# 4. a copy of P with one job folder deleted: `qplan merge` exits non-zero and
#    names that job on stderr; `qplan merge --allow-partial` exits 0 and
#    writes merged/table.csv.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build="$(cd "$1" && pwd -P)"
src="$(cd "$2" && pwd -P)"
qplan="$build/bin/qplan"
sweep="$src/tests/slurm/small_sweep.yaml"

say() { echo "== $*"; }
fail() {
  echo "sweep.gnu_parallel: FAIL: $*" >&2
  exit 1
}
command -v parallel >/dev/null || fail "GNU parallel not found: install Debian's parallel (scripts/install-deps.sh)"
[ -x "$qplan" ] || fail "$qplan not found or not executable"
[ -f "$sweep" ] || fail "$sweep not found"

work="$(mktemp -d "${TMPDIR:-/tmp}/qplan-parallel.XXXXXX")"
trap 'rc=$?; if [ $rc -eq 0 ]; then rm -rf "$work"; else echo "sweep.gnu_parallel: files kept in $work" >&2; fi' EXIT
P="$work/parallel"
D="$work/single"

# run_parallel LOG: the documented one-machine line; stdout and stderr to LOG.
run_parallel() {
  "$qplan" sweep "$sweep" --out "$P" --list |
    parallel --will-cite -j 2 --halt now,fail=1 "$qplan" sweep "$sweep" --out "$P" --job {} >"$1" 2>&1
}

say "qplan sweep --list"
"$qplan" sweep "$sweep" --out "$P" --list >"$work/list.txt" || fail "qplan sweep --list exited $?"
mapfile -t ids <"$work/list.txt"
[ ${#ids[@]} -eq 4 ] || fail "expected 4 jobs, --list printed ${#ids[@]}: $(cat "$work/list.txt")"
[ "$(sort -u "$work/list.txt" | wc -l)" -eq 4 ] || fail "--list printed a job id twice: $(cat "$work/list.txt")"

say "1. GNU parallel, 2 at a time"
t0=$SECONDS
run_parallel "$work/parallel1.log" || { cat "$work/parallel1.log" >&2; fail "the parallel line exited non-zero"; }
"$qplan" merge "$P" >"$work/merge1.log" 2>&1 || { cat "$work/merge1.log" >&2; fail "qplan merge $P exited non-zero"; }
for id in "${ids[@]}"; do
  [ -d "$P/jobs/$id" ] || fail "job $id has no folder $P/jobs/$id"
done
say "parallel sweep and merge: $((SECONDS - t0)) s"

say "2. the same sweep in one process"
t0=$SECONDS
"$qplan" sweep "$sweep" --out "$D" >"$work/single.log" 2>&1 || { cat "$work/single.log" >&2; fail "single-process qplan sweep exited non-zero"; }
"$qplan" merge "$D" >"$work/merge2.log" 2>&1 || { cat "$work/merge2.log" >&2; fail "qplan merge $D exited non-zero"; }
say "single-process sweep and merge: $((SECONDS - t0)) s"
for f in table.csv table.json; do
  if ! cmp "$P/merged/$f" "$D/merged/$f"; then
    diff "$P/merged/$f" "$D/merged/$f" >&2 || true
    fail "merged/$f of the parallel run differs from the single-process run"
  fi
done
say "merged/table.csv and table.json identical ($(wc -l <"$D/merged/table.csv") lines of table.csv)"

say "3. the parallel line again is a no-op"
snapshot() { (cd "$P/jobs" && find . -printf '%p %s %T@\n' | LC_ALL=C sort); }
snapshot >"$work/before.txt"
run_parallel "$work/parallel2.log" || { cat "$work/parallel2.log" >&2; fail "re-running the parallel line exited non-zero"; }
for id in "${ids[@]}"; do
  grep -i "skip" "$work/parallel2.log" | grep -qF -- "$id" ||
    { cat "$work/parallel2.log" >&2; fail "re-run: job $id is not reported as skipped"; }
done
snapshot >"$work/after.txt"
if ! cmp -s "$work/before.txt" "$work/after.txt"; then
  diff "$work/before.txt" "$work/after.txt" >&2 || true
  fail "re-running the parallel line changed files under $P/jobs"
fi
say "every job skipped, nothing under jobs/ written"

say "4. qplan merge with a job folder missing"
partial="$work/partial"
cp -a "$P" "$partial"
rm -rf "$partial/merged"
gone="${ids[1]}"
rm -rf "${partial:?}/jobs/$gone"
set +e
"$qplan" merge "$partial" >"$work/merge3.out" 2>"$work/merge3.err"
rc=$?
set -e
[ $rc -ne 0 ] || { cat "$work/merge3.out" "$work/merge3.err" >&2; fail "qplan merge with job $gone missing exited 0"; }
grep -qF -- "$gone" "$work/merge3.err" ||
  { cat "$work/merge3.err" >&2; fail "qplan merge (exit $rc) does not name the missing job $gone on stderr"; }
for id in "${ids[@]}"; do
  [ "$id" = "$gone" ] && continue
  if grep -qF -- "$id" "$work/merge3.err"; then
    cat "$work/merge3.err" >&2
    fail "qplan merge names job $id, which is complete, among the missing or failed"
  fi
done
"$qplan" merge "$partial" --allow-partial >"$work/merge4.out" 2>"$work/merge4.err" ||
  { cat "$work/merge4.out" "$work/merge4.err" >&2; fail "qplan merge --allow-partial exited non-zero"; }
grep -qF -- "$gone" "$work/merge4.err" ||
  { cat "$work/merge4.err" >&2; fail "qplan merge --allow-partial does not name the missing job $gone on stderr"; }
[ -s "$partial/merged/table.csv" ] || fail "qplan merge --allow-partial wrote no merged/table.csv"
say "merge exits $rc naming $gone; --allow-partial exits 0"
echo "sweep.gnu_parallel: PASS"
