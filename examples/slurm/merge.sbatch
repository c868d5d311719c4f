#!/bin/bash
# Joins the shard files of sweep_array.sbatch into one CSV (+ manifest). hopper merge refuses a
# missing or duplicated point, a torn shard and shards of different sweeps (exit 2), so this
# job fails rather than writing a partial result. submit.sh runs it after the whole array
# succeeded (--dependency=afterok).
# Environment: HOPPER (default `hopper`), SHARDS (default `shards`), OUT (default `sweep.csv`).
#SBATCH --job-name=hopper-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
shopt -s nullglob   # no shard at all: an empty list, reported below, not a literal 's*.csv'

shards=${SHARDS:-shards}
files=("$shards"/s*.csv)
if [ ${#files[@]} -eq 0 ]; then
  echo "merge: no shard files $shards/s*.csv" >&2
  exit 2
fi
exec "${HOPPER:-hopper}" merge "${files[@]}" --out "${OUT:-sweep.csv}"
