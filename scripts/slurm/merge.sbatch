#!/usr/bin/env bash
# qplan merge as a Slurm job: merges a sweep's finished jobs into OUT/merged/
# (`qplan merge OUT`), after the array job of scripts/slurm/sweep.sbatch.
#
# What a user types, from the folder the sweep was submitted from:
#
#   jid=$(sbatch --parsable --array=0-3 scripts/slurm/sweep.sbatch SWEEP.yaml OUT)
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT
#
# afterok: the merge runs only when every array task exited 0, and is never
# started otherwise (squeue shows it pending with reason
# DependencyNeverSatisfied; scancel it). To merge what did finish anyway:
#
#   sbatch --dependency=afterany:$jid scripts/slurm/merge.sbatch OUT --allow-partial
#
# which names the missing or failed jobs in its output. The qplan binary is
# ${QPLAN:-qplan}, as for sweep.sbatch. The merge is one process, one CPU;
# docs/scale-out.md gives measured figures for --time and --mem.
#
# Output: slurm-<job id>.out in the submit folder.
#
#SBATCH --job-name=qplan-merge
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --time=00:30:00
#SBATCH --mem=2G
#SBATCH --output=slurm-%j.out
set -euo pipefail

die() {
  echo "merge.sbatch: $*" >&2
  exit 64
}

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  die "usage: sbatch [--dependency=afterok:JOBID] merge.sbatch OUT [--allow-partial]"
fi
out="$1"
[ -d "$out" ] || die "sweep folder '$out' not found (relative paths are taken from $PWD)"
cmd=("${QPLAN:-qplan}" merge "$out")
if [ $# -eq 2 ]; then
  [ "$2" = --allow-partial ] || die "unknown option '$2' (only --allow-partial)"
  cmd+=(--allow-partial)
fi
echo "merge.sbatch: job ${SLURM_JOB_ID:-?} on $(hostname) in $PWD: ${cmd[*]}"
exec "${cmd[@]}"
