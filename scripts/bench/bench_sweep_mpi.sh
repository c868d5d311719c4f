#!/usr/bin/env bash
# Benchmark (not a test): a 200-point symmetric sweep with LIM2, one process on one thread
# against `mpirun -np 2`, REPEATS times each (median reported). Writes
# results/bench/sweep_mpi.json (wall and compute times, speed-ups, command lines, version,
# commit, seed, machine load) and checks that both CSVs are identical.
# Usage: scripts/bench/bench_sweep_mpi.sh [build-dir]  (POINTS=200 LIM_ITERATIONS=1000 REPEATS=3
#        SYSTEM="--fl hill --fv hill")
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
hopper="$PWD/$build/hopper"
points=${POINTS:-200}
lim_iterations=${LIM_ITERATIONS:-1000}
repeats=${REPEATS:-3}
seed=${SEED:-1}
out=results/bench
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
system=${SYSTEM:-"--fl hill --fv hill"}
# shellcheck disable=SC2206
args=(sweep $system --grid "Fmax=1500:3500:$points" --lim-dim 2 --lim-iterations "$lim_iterations"
      --seed "$seed")
load_before=$(cut -d" " -f1-3 /proc/loadavg)
: >"$work/times"
for r in $(seq "$repeats"); do
  t0=$(date +%s.%N)
  "$hopper" -q "${args[@]}" --threads 1 --out "$work/one.csv"
  t1=$(date +%s.%N)
  mpirun -np 2 --oversubscribe --allow-run-as-root "$hopper" -q "${args[@]}" --out "$work/two.csv"
  t2=$(date +%s.%N)
  cmp -s "$work/one.csv" "$work/two.csv" || { echo "bench: CSVs differ" >&2; exit 1; }
  c1=$(python3 -c "import json;print(json.load(open('$work/one.json'))['compute_seconds'])")
  c2=$(python3 -c "import json;print(json.load(open('$work/two.json'))['compute_seconds'])")
  echo "$(echo "$t1 - $t0" | bc -l) $(echo "$t2 - $t1" | bc -l) $c1 $c2" >>"$work/times"
done
python3 - "$work/times" "$out/sweep_mpi.json" <<PY
import json, statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
med = lambda i: statistics.median(r[i] for r in rows)
doc = {
  "benchmark": "$points-point symmetric sweep with LIM2: 1 process (1 thread) vs mpirun -np 2",
  "command": "hopper ${args[*]}  (--threads 1 | mpirun -np 2 --oversubscribe --allow-run-as-root)",
  "points": $points, "lim_iterations": $lim_iterations, "seed": $seed, "repeats": $repeats,
  "wall_s": {"one_process": round(med(0), 3), "mpirun_np2": round(med(1), 3)},
  "compute_s": {"one_process": round(med(2), 3), "mpirun_np2": round(med(3), 3)},
  "speedup_wall": round(med(0) / med(1), 3),
  "speedup_compute": round(med(2) / med(3), 3),
  "runs": rows,
  "csv_identical": True,
  "hopper_version": "$("$hopper" --version | head -n1)",
  "cores": $(nproc),
  "load_average_before": "$load_before",
  "date_utc": "$(date -u +%Y-%m-%dT%H:%M:%SZ)",
  "note": "wall includes process start and MPI start-up (~0.5 s); compute is the sweep's own timer",
}
json.dump(doc, open(sys.argv[2], "w"), indent=2)
print(json.dumps(doc, indent=2))
PY
