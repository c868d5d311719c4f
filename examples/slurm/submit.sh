#!/usr/bin/env bash
# Submits the sweep job array and the merge job that runs once every array task succeeded.
# Usage: [HOPPER=/path/to/hopper] [SHARDS=shards] [OUT=sweep.csv] examples/slurm/submit.sh [SBATCH OPTION ...]
# Extra options (e.g. --partition=P --account=A --time=01:00:00) go to both sbatch calls.
# Prints "<array job id> <merge job id>" on stdout (for scripts), a sentence on stderr.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

# Exported so that --export=ALL hands them to the jobs. Relative paths are fine: the jobs run
# in this (the submission) folder, sbatch's default working directory.
export HOPPER=${HOPPER:-hopper}
export SHARDS=${SHARDS:-shards}
export OUT=${OUT:-sweep.csv}
# The log folder must exist before the jobs start: SLURM does not create it, and a job whose
# --output cannot be opened fails without any log.
mkdir -p "$SHARDS"

# --parsable prints "jobid" or "jobid;cluster"; keep the id.
array=$(sbatch --parsable --export=ALL --output="$SHARDS/sweep-%A_%a.out" "$@" "$here/sweep_array.sbatch")
array=${array%%;*}
# afterok on the array's id waits for all of its tasks; --kill-on-invalid-dep cancels the merge
# when a task fails, instead of leaving it pending (DependencyNeverSatisfied) forever.
merge=$(sbatch --parsable --export=ALL --output="$SHARDS/merge-%j.out" \
  --dependency="afterok:$array" --kill-on-invalid-dep=yes "$@" "$here/merge.sbatch")
merge=${merge%%;*}

echo "submitted sweep array $array (shards and logs in $SHARDS/) and merge $merge (afterok:$array, writes $OUT)" >&2
echo "$array $merge"
