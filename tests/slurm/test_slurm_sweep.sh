#!/usr/bin/env bash
# slurm.sweep: a qplan sweep through a real Slurm cluster equals a
# single-process run of the same sweep (issue #13).
#
#   test_slurm_sweep.sh BUILD_DIR SOURCE_DIR
#
# 1. starts a private one-node Slurm cluster (tests/slurm/cluster.sh: its own
#    munged, slurmctld and slurmd on free ports, no cgroups) in a temp folder;
# 2. submits tests/slurm/small_sweep.yaml (4 jobs) as an array of 4 shards of
#    scripts/slurm/sweep.sbatch, and scripts/slurm/merge.sbatch with
#    --dependency=afterok on it, exactly as docs/scale-out.md tells users to,
#    with QPLAN pointing at BUILD_DIR/bin/qplan;
# 3. waits for both (squeue; an overall deadline), and checks that every array
#    task and the merge COMPLETED with exit code 0 (scontrol: MinJobAge keeps
#    finished jobs visible), each shard ran its own task id, and every job id
#    of `qplan sweep --list` has its folder;
# 4. runs the same sweep in one process (`qplan sweep S --out D2`, then
#    `qplan merge D2`) and checks the two merged/table.csv (and table.json)
#    are byte-identical.
# Any failure prints the daemons' logs and every slurm-*.out file. The daemons
# are stopped in all cases (trap). If they cannot start, the test fails.
# QPLAN_TEST_TIMEOUT_SCALE (sanitizer builds) stretches the job deadline.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build="$(cd "$1" && pwd -P)"
src="$(cd "$2" && pwd -P)"
qplan="$build/bin/qplan"
sweep="$src/tests/slurm/small_sweep.yaml"
scale="${QPLAN_TEST_TIMEOUT_SCALE:-1}"
[[ "$scale" =~ ^[1-9][0-9]*$ ]] || scale=1
job_deadline=$((180 * scale))

# shellcheck source=tests/slurm/cluster.sh
. "$src/tests/slurm/cluster.sh"

say() { echo "== $*"; }

# The daemons' unix sockets live in the cluster folder: keep its path short.
tmp="${TMPDIR:-/tmp}"
[ ${#tmp} -le 30 ] || tmp=/tmp
work="$(mktemp -d "$tmp/qplan-slurm.XXXXXX")"
submit="$work/submit"
mkdir "$submit"

cleanup() {
  local rc=$?
  slurm_stop
  if [ $rc -eq 0 ]; then rm -rf "$work"; else echo "slurm.sweep: files kept in $work" >&2; fi
}
trap cleanup EXIT

fail() {
  echo "slurm.sweep: FAIL: $*" >&2
  if [ -n "${SLURM_CLUSTER_DIR:-}" ]; then
    timeout 10 squeue --all --format='%i %j %T %r' >&2 2>&1 || true
    [ -n "${array_id:-}" ] && { timeout 10 scontrol --oneliner show job "$array_id" >&2 2>&1 || true; }
    [ -n "${merge_id:-}" ] && { timeout 10 scontrol --oneliner show job "$merge_id" >&2 2>&1 || true; }
  fi
  local f
  for f in "$submit"/slurm-*.out; do
    [ -e "$f" ] || continue
    echo "----- $f" >&2
    cat "$f" >&2
  done
  slurm_logs
  exit 1
}

[ -x "$qplan" ] || fail "$qplan not found or not executable"
[ -f "$sweep" ] || fail "$sweep not found"

say "qplan sweep --list"
"$qplan" sweep "$sweep" --out "$submit/out" --list >"$work/list.txt" || fail "qplan sweep --list exited $?"
mapfile -t ids <"$work/list.txt"
[ ${#ids[@]} -eq 4 ] || fail "expected 4 jobs in $sweep, --list printed ${#ids[@]}: $(cat "$work/list.txt")"

say "starting the cluster"
t0=$SECONDS
slurm_start "$work/cluster" || fail "the Slurm cluster did not start"
say "cluster up in $((SECONDS - t0)) s"

cd "$submit"
export QPLAN="$qplan"
t0=$SECONDS
array_id="$(sbatch --parsable --array=0-3 "$src/scripts/slurm/sweep.sbatch" "$sweep" out)" ||
  fail "sbatch of sweep.sbatch failed"
array_id="${array_id%%;*}"
[[ "$array_id" =~ ^[0-9]+$ ]] || fail "sbatch --parsable printed '$array_id'"
merge_id="$(sbatch --parsable --dependency="afterok:$array_id" "$src/scripts/slurm/merge.sbatch" out)" ||
  fail "sbatch of merge.sbatch failed"
merge_id="${merge_id%%;*}"
[[ "$merge_id" =~ ^[0-9]+$ ]] || fail "sbatch --parsable printed '$merge_id'"
say "submitted array job $array_id (4 shards) and merge job $merge_id (afterok)"

# Wait until neither job is queued or running. An array task that fails
# leaves the merge pending for ever (DependencyNeverSatisfied): fail then.
while :; do
  queue="$(timeout 10 squeue --noheader --jobs="$array_id,$merge_id" --format='%i %T %r' 2>&1)" ||
    fail "squeue failed: $queue"
  [ -z "$queue" ] && break
  if grep -q DependencyNeverSatisfied <<<"$queue"; then
    fail "the merge job can never start: an array task failed"$'\n'"$queue"
  fi
  [ $((SECONDS - t0)) -lt $job_deadline ] || fail "the jobs are not done after $job_deadline s:"$'\n'"$queue"
  sleep 0.5
done
say "array and merge done in $((SECONDS - t0)) s"

# Every array task and the merge: COMPLETED, exit code 0.
tasks="$(timeout 10 scontrol --oneliner show job "$array_id")" || fail "scontrol show job $array_id failed"
for i in 0 1 2 3; do
  line="$(grep -E "ArrayJobId=$array_id ArrayTaskId=$i " <<<"$tasks")" ||
    fail "array task $i is not known to scontrol"
  [[ "$line" == *" JobState=COMPLETED "* && "$line" == *" ExitCode=0:0 "* ]] ||
    fail "array task $i did not complete with exit code 0: $line"
  out="$submit/slurm-${array_id}_$i.out"
  [ -f "$out" ] || fail "$out is missing"
  grep -q -- "--shard $i/4" "$out" || fail "$out does not show shard $i/4"
done
[ "$(grep -c "ArrayJobId=$array_id " <<<"$tasks")" -eq 4 ] || fail "expected 4 array tasks:"$'\n'"$tasks"
mline="$(timeout 10 scontrol --oneliner show job "$merge_id")" || fail "scontrol show job $merge_id failed"
[[ "$mline" == *" JobState=COMPLETED "* && "$mline" == *" ExitCode=0:0 "* ]] ||
  fail "the merge job did not complete with exit code 0: $mline"
[ -f "$submit/slurm-$merge_id.out" ] || fail "slurm-$merge_id.out is missing"
for id in "${ids[@]}"; do
  [ -d "$submit/out/jobs/$id" ] || fail "job $id has no folder out/jobs/$id"
done
[ -f "$submit/out/merged/table.csv" ] || fail "the merge job wrote no out/merged/table.csv"
say "all 4 array tasks and the merge COMPLETED 0:0; every job has its folder"

say "the same sweep in one process"
t0=$SECONDS
"$qplan" sweep "$sweep" --out "$work/single" >"$work/single-sweep.log" 2>&1 ||
  { cat "$work/single-sweep.log" >&2; fail "single-process qplan sweep exited non-zero"; }
"$qplan" merge "$work/single" >"$work/single-merge.log" 2>&1 ||
  { cat "$work/single-merge.log" >&2; fail "single-process qplan merge exited non-zero"; }
say "single process: $((SECONDS - t0)) s"
for f in table.csv table.json; do
  if ! cmp "$submit/out/merged/$f" "$work/single/merged/$f"; then
    diff "$submit/out/merged/$f" "$work/single/merged/$f" >&2 || true
    fail "merged/$f of the Slurm run differs from the single-process run"
  fi
done
say "merged/table.csv and table.json identical ($(wc -l <"$work/single/merged/table.csv") lines of table.csv)"
echo "slurm.sweep: PASS"
