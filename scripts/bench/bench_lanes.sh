#!/usr/bin/env bash
# Throughput of independent returns (docs/performance.md, "Lanes"): the CoreThroughput
# and CommandThroughput benchmarks (one return at a time against kApexLanes at a time, one
# thread: the kernel, and the work of returnmap, basin and the verified LIM) and the
# whole-process rows of the commands built on them, timed for this build and, when given, for
# a build of an older commit (the "before" column). Then scripts/bench/lanes_report.py writes
# results/bench/lanes.md and the bench:lanes section of docs/performance.md.
# Usage: scripts/bench/bench_lanes.sh [build-dir] [before-build-dir]     (Release builds)
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
before=${2:-}
rows=returnmap_hill_hill_20000_out,basin_hill_hill_201x201,sweep_fmax_hill_hill_31,lim_verified_dim2,ga_hill_hill_default
wide_rows=returnmap_hill_hill_20000_out_wide,basin_hill_hill_201x201_wide,lim_verified_dim2_wide
commit=$(git rev-parse --short HEAD)
if [ -n "$(git status --porcelain --untracked-files=no -- src include apps bench CMakeLists.txt)" ]; then
  commit="$commit-dirty"
fi
"$build/hopper_bench" --benchmark_filter='CoreThroughput|CommandThroughput' \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
  --benchmark_context=commit="$commit" \
  --benchmark_context=hopper_version="$("$build/hopper" --version | head -n 1)" \
  --benchmark_out=results/bench/lanes_core.json --benchmark_out_format=json
if [ -n "$before" ]; then
  # Both builds, alternating run by run (bench_cli.sh's baseline mode).
  scripts/bench/bench_cli.sh "$build" results/bench/cli_lanes_after.json "$rows" \
    "$before" results/bench/cli_lanes_before.json
  # The GA's champion for the default seed and budget from both builds: the identical profile
  # (its activation bit for bit), the same search (history, finalists) and the same scores to
  # 1e-12 relative (C_EL, which no GA objective here uses, is a quadrature whose last bits
  # follow its root finder) -> results/bench/lanes_ga_champion.json.
  tmp=$(mktemp -d)
  "$build/hopper" ga --fl hill --fv hill --out "$tmp/now.json" > /dev/null 2>&1
  "$before/hopper" ga --fl hill --fv hill --out "$tmp/before.json" > /dev/null 2>&1
  /usr/bin/python3 scripts/bench/ga_champion_compare.py "$tmp/now.json" "$tmp/before.json" \
    results/bench/lanes_ga_champion.json "$("$build/hopper" --version | head -n 1)" \
    "$("$before/hopper" --version | head -n 1)"
  rm -rf "$tmp"
else
  scripts/bench/bench_cli.sh "$build" results/bench/cli_lanes_after.json "$rows"
fi
# The rows that run in lanes again with --wide-lanes (this build only: older ones lack the flag).
scripts/bench/bench_cli.sh "$build" results/bench/cli_lanes_wide.json "$wide_rows"
/usr/bin/python3 scripts/bench/lanes_report.py
