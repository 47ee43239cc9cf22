#!/usr/bin/env bash
# qplan sweep as a Slurm array job: array task i of N runs shard i/N of the
# sweep (`qplan sweep SWEEP.yaml --shard i/N`), so N array tasks together run
# every job of the sweep exactly once, each into OUT/jobs/<id>/.
#
# What a user types, from the folder the paths are relative to (the jobs run
# there: Slurm starts batch scripts in the submit folder):
#
#   qplan sweep SWEEP.yaml --out OUT --list | wc -l     # J jobs; take N <= J
#   jid=$(sbatch --parsable --array=0-3 scripts/slurm/sweep.sbatch SWEEP.yaml OUT)
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT
#
# --array must be 0-(N-1) (a "%K" suffix to cap how many run at once is fine:
# --array=0-15%4); the script refuses any other set of task ids, which would
# leave shards out. The merge starts only when every array task exited 0.
# Jobs that are already complete in OUT are skipped and interrupted ones
# resumed, so resubmitting the same line after a failure or a timeout only
# redoes what is missing. Without OUT, qplan uses the sweep file's `out:` (or
# runs/sweeps/<sweep file stem>), relative to the submit folder; give the merge
# the same folder.
#
# The qplan binary is ${QPLAN:-qplan}: from a build tree, submit with
#   QPLAN=$PWD/build/release/bin/qplan sbatch ...
# (sbatch passes the environment on to the job by default).
#
# Resources: qplan is single-threaded, so one CPU per array task. The --time
# and --mem below are placeholders with room to spare; docs/scale-out.md gives
# measured per-job figures (wall time and peak memory of each kind of job) to
# set them from, with `sbatch --time=... --mem=...` (command-line options
# override these lines), together with your cluster's --partition or
# --account if it needs them.
#
# Output: slurm-<array job id>_<task>.out in the submit folder.
#
#SBATCH --job-name=qplan-sweep
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --time=02:00:00
#SBATCH --mem=2G
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

die() {
  echo "sweep.sbatch: $*" >&2
  exit 64
}

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  die "usage: sbatch --array=0-\$((N-1)) sweep.sbatch SWEEP.yaml [OUT]"
fi
sweep="$1"
[ -f "$sweep" ] || die "sweep file '$sweep' not found (relative paths are taken from $PWD)"

for v in SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX; do
  [[ "${!v:-}" =~ ^[0-9]+$ ]] || die "$v is not set: submit as an array job, sbatch --array=0-\$((N-1)) ..."
done
id="$SLURM_ARRAY_TASK_ID"
count="$SLURM_ARRAY_TASK_COUNT"
# The shards are 0..N-1: the task ids must be exactly those.
if [ "$SLURM_ARRAY_TASK_MIN" -ne 0 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne $((count - 1)) ] ||
  [ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]; then
  die "array task ids must be 0-$((count - 1)) for $count shards, got min $SLURM_ARRAY_TASK_MIN, max $SLURM_ARRAY_TASK_MAX, step ${SLURM_ARRAY_TASK_STEP:-1}: submit with --array=0-\$((N-1))"
fi

cmd=("${QPLAN:-qplan}" sweep "$sweep" --shard "$id/$count")
[ $# -eq 2 ] && cmd+=(--out "$2")
echo "sweep.sbatch: array job ${SLURM_ARRAY_JOB_ID:-?} task $id of $count on $(hostname) in $PWD: ${cmd[*]}"
# exec: the array task's exit code is qplan's (0 only when every job of the
# shard is complete), which is what --dependency=afterok waits for.
exec "${cmd[@]}"
