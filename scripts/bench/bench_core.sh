#!/usr/bin/env bash
# The core benchmarks of docs/performance.md (apex return, monodromy, LIM, field latency,
# Floquet accuracy, work-precision) -> results/bench/core.json, Google Benchmark JSON with the
# commit and hopper's version in its "context" (Google Benchmark records date and host itself).
# Then `python3 scripts/bench/bench_report.py` turns it into the tables and the work-precision CSV.
# Usage: scripts/bench/bench_core.sh [build-dir] [out.json]     (Release build expected)
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-results/bench/core.json}
commit=$(git rev-parse --short HEAD)
# Dirty: the code differs from the commit (results/ and docs/ being regenerated do not count).
if [ -n "$(git status --porcelain --untracked-files=no -- src include apps bench CMakeLists.txt)" ]; then
  commit="$commit-dirty"
fi
version=$("$build/hopper" --version | head -n 1)
exec "$build/hopper_bench" \
  --benchmark_filter='Core|BM_Lim|BM_ApexReturn|FloquetAccuracy|WorkPrecision' \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
  --benchmark_context=commit="$commit" --benchmark_context=hopper_version="$version" \
  --benchmark_out="$out" --benchmark_out_format=json
