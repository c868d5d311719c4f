#!/bin/bash
# One shard of a sweep per array task: task K of N computes the grid points k with k % N == K
# into its own CSV (+ manifest .json). merge.sbatch joins them afterwards; submit.sh submits
# both with the dependency between them. The shard count follows the array size, so
# `sbatch --array=0-15 sweep_array.sbatch` runs 16 shards (the array must be 0..N-1, step 1).
# --cpus-per-task=1: hopper then runs one thread (it reads SLURM_CPUS_PER_TASK); raise both
# for grids whose points are expensive.
# Environment (passed by sbatch --export=ALL): HOPPER (the binary, default `hopper` on PATH),
# SHARDS (folder of the shard files, default `shards`, relative to the submission folder).
#SBATCH --job-name=hopper-sweep
#SBATCH --array=0-3
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch examples/slurm/sweep_array.sbatch}"
count=${SLURM_ARRAY_TASK_COUNT:-4}
# A range that does not start at 0 or has a step would leave points out or give shard ids
# >= count; hopper merge would then refuse the result, so stop here with a clear message.
if [ "${SLURM_ARRAY_TASK_MIN:-0}" -ne 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-3}" -ne $((count - 1)) ]; then
  echo "sweep_array: the array must be 0-$((count - 1)) (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?})" >&2
  exit 2
fi
shards=${SHARDS:-shards}
mkdir -p "$shards"

# --resume: a requeued or preempted task continues from its journal instead of starting over
# (without a journal the sweep simply starts from the beginning). The grid here must match
# scripts/slurm_test.sh, which recomputes it in one process and compares.
exec "${HOPPER:-hopper}" sweep --grid Fmax=1500:3000:32 --fl hill --fv hill \
  --shard "${SLURM_ARRAY_TASK_ID}/${count}" --out "${shards}/s${SLURM_ARRAY_TASK_ID}.csv" --resume -q
