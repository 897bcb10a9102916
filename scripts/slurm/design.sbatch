#!/bin/bash
# One task of a design sweep on Slurm (README "Design sweeps on a cluster").
#   In an array job (sbatch --array=1-N): computes this task's shard of the variants
#     (pipeclimb reads SLURM_ARRAY_TASK_ID, _MIN and _COUNT) into RESULTS/shard-K-of-N.jsonl; a
#     task that is re-run (requeued, or resubmitted after a kill) skips what it finished.
#   Outside an array (the dependent merge job): combines the shards into OUT
#     (design.json, design.csv, design.txt, the charts and a page).
# Usage: sbatch --array=1-N design.sbatch RESULTS -- DESIGN_ARGS...   (the shards)
#        sbatch --dependency=afterok:JOB design.sbatch RESULTS --merge OUT   (the merge)
# scripts/slurm/submit-design.sh submits both. PIPECLIMB names the program (default: pipeclimb
# on PATH).
#SBATCH --job-name=pipeclimb-design
#SBATCH --cpus-per-task=1
#SBATCH --output=pipeclimb-design-%A_%a.out
set -euo pipefail
results=$1
shift
pipeclimb=${PIPECLIMB:-pipeclimb}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  [ "${1:-}" = "--" ] && shift
  exec "$pipeclimb" design "$@" --results "$results" --jobs "${SLURM_CPUS_PER_TASK:-1}"
fi
[ "${1:-}" = "--merge" ] || { echo "design.sbatch: outside an array job, give --merge OUT" >&2; exit 2; }
exec "$pipeclimb" design --merge "$results" --out "$2" --json >/dev/null
