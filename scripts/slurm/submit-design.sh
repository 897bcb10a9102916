#!/bin/bash
# Submits a design sweep to Slurm: an array job of TASKS shards and a merge job that runs when
# every shard has finished (afterok), writing OUT. Prints the two job ids.
# Usage: scripts/slurm/submit-design.sh TASKS RESULTS OUT DESIGN_ARGS...
#   e.g. scripts/slurm/submit-design.sh 100 /scratch/sweep /scratch/sweep-out \
#          plant/*.pcf --vary stroke_mm=4:20:0.5 --vary module_length_mm=100:200:5
# Extra sbatch options go in SBATCH_ARGS (e.g. "--partition=long --time=02:00:00").
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,7p "$0" >&2; exit 2; }
tasks=$1 results=$2 out=$3
shift 3
here=$(cd "$(dirname -- "$0")" && pwd)
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_ARGS:-} --array=1-"$tasks" "$here/design.sbatch" "$results" -- "$@")
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency=afterok:"${array%%;*}" \
  --job-name=pipeclimb-design-merge "$here/design.sbatch" "$results" --merge "$out")
echo "$array $merge"
