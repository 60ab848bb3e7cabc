#!/usr/bin/env bash
# `alight campaign` on a Slurm cluster: a job array, one shard (`--shard I/N`)
# per task, and a merge job that starts when every task has ended well
# (docs/campaigns.md). From the folder the graph path is relative to:
#
#   bash scripts/slurm/campaign.sbatch --submit N OUT CAMPAIGN-OPTIONS...
#
# submits both and prints their job ids; it does what these two lines do:
#
#   jid=$(sbatch --parsable --array=1-N scripts/slurm/campaign.sbatch OUT CAMPAIGN-OPTIONS...)
#   sbatch --dependency=afterok:$jid --kill-on-invalid-dep=yes scripts/slurm/campaign.sbatch OUT
#
# Task I writes OUT/shard_I; the merge writes OUT/runs.csv, summary.json,
# timing.json and the plots, as one machine's `alight campaign --out OUT`
# would. Each task runs as many landings at once as it has CPUs
# (--cpus-per-task, default 1); extra sbatch options (--partition, --time,
# --cpus-per-task) go before the script's name. The alight program is
# $ALIGHT, else `alight` on the PATH, and every node must run the same
# binaries (the merge refuses shards of other builds). A run that does not
# land is a result, not a failed task: the campaign's exit status 3 becomes 0.
#SBATCH --job-name=alight-campaign
set -euo pipefail

alight="${ALIGHT:-alight}"
# The exit status of `alight campaign` when it ran every run but some did not land.
readonly kSomeRunsFailed=3

usage() {
  echo "usage: bash $0 --submit N OUT CAMPAIGN-OPTIONS...   (or sbatch it as its header says)" >&2
  exit 2
}

# Runs "$@", reporting the exit status 3 as 0.
results_are_success() {
  local status=0
  "$@" || status=$?
  if ((status == kSomeRunsFailed)); then
    echo "campaign.sbatch: some runs did not land (runs.csv says which); the job itself succeeded"
    return 0
  fi
  return "$status"
}

submit() {
  local count="$1" out="$2"
  shift 2
  [[ "$count" =~ ^[1-9][0-9]*$ ]] || { echo "campaign.sbatch: --submit N: '$count' is not a number of shards" >&2; exit 2; }
  local array merge
  array="$(sbatch --parsable --array="1-$count" "$0" "$out" "$@")"
  merge="$(sbatch --parsable --dependency="afterok:${array%%;*}" --kill-on-invalid-dep=yes "$0" "$out")"
  echo "shards: job ${array%%;*} (array 1-$count), merge: job ${merge%%;*}"
}

if [[ "${1:-}" == "--submit" ]]; then
  [[ $# -ge 3 ]] || usage
  shift
  submit "$@"
  exit 0
fi
[[ $# -ge 1 ]] || usage
out="$1"
shift
if [[ -n "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  # The array's tasks are shards 1..N, whatever the array's first index is
  # (Slurm sets SLURM_ARRAY_TASK_MIN and _COUNT with SLURM_ARRAY_TASK_ID).
  # shellcheck disable=SC2153
  shard=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
  mkdir -p "$out"
  results_are_success "$alight" campaign "$@" --shard "$shard/$SLURM_ARRAY_TASK_COUNT" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-plots --out "$out/shard_$shard"
else
  shopt -s nullglob
  shards=("$out"/shard_*)
  ((${#shards[@]} > 0)) || { echo "campaign.sbatch: no shard_* folders in '$out' to merge" >&2; exit 1; }
  results_are_success "$alight" campaign merge "${shards[@]}" --out "$out"
fi
