#!/usr/bin/env bash
# Whole-process timings of the `hopper` CLI (issue 9 target table, docs/performance.md):
# each command runs N times in a fresh process under /usr/bin/time; wall time by a monotonic
# clock around fork/exec/wait (it includes /usr/bin/time's own exec, ~1 ms), peak RSS is
# /usr/bin/time's %M (the "Maximum resident set size" of `/usr/bin/time -v`), CPU time is
# user+system of the command. Writes results/bench/cli_startup.json with the median and
# min wall, the median peak RSS, the user+system CPU time, date, host and commit.
# The binary's own `hopper --version` (version and commit) is recorded too, so a build of an
# older commit can be timed by this script for a before/after table (scripts/bench/bench_lanes.sh).
# With a baseline build (4th argument, its JSON the 5th) every repetition runs this build and
# then the baseline, alternating, so that a drift in the machine's load hits both alike.
# Usage: scripts/bench/bench_cli.sh [build-dir] [out.json] [row,row,...] [baseline-build-dir baseline.json]
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-results/bench/cli_startup.json}
only=${3:-}
baseline=${4:-}
baseline_out=${5:-}
exec /usr/bin/python3 - "$build" "$out" "$only" "$baseline" "$baseline_out" <<'EOF'
import json, os, platform, statistics, subprocess, sys, tempfile, time

build, out, only, baseline, baseline_out = sys.argv[1:6]
hopper = os.path.join(build, "hopper")
tmp = tempfile.mkdtemp(prefix="hopper_bench_cli_")
# (label, arguments, repetitions, returns per run for the per-return figure)
rows = [
    ("version", ["--version"], 10, None),
    ("lim_dim2_constant_linear", ["lim", "--dim", "2", "--fl", "constant", "--fv", "linear"], 10, None),
    ("returnmap_hill_hill_20000", ["returnmap", "--fl", "hill", "--fv", "hill", "--points", "20000"], 5, 20000),
    # Issue 19's rows: the independent returns behind a basin, a sweep and the verified LIM.
    ("returnmap_hill_hill_20000_out", ["returnmap", "--fl", "hill", "--fv", "hill", "--points", "20000",
                                       "--out", "/dev/null"], 5, 20000),
    ("basin_hill_hill_201x201", ["basin", "--fl", "hill", "--fv", "hill", "--grid", "201x201",
                                 "--out", "/dev/null"], 5, None),
    ("sweep_fmax_hill_hill_31", ["sweep", "--grid", "Fmax=1500:3000:31", "--fl", "hill", "--fv", "hill",
                                 "--out", os.path.join(tmp, "sweep.csv")], 3, None),
    ("lim_verified_dim2", ["lim", "--dim", "2", "--method", "verified"], 5, None),
    # The same three with the wide lanes (AVX2, FMA, libmvec's exp).
    ("returnmap_hill_hill_20000_out_wide", ["returnmap", "--fl", "hill", "--fv", "hill", "--points", "20000",
                                            "--out", "/dev/null", "--wide-lanes"], 5, 20000),
    ("basin_hill_hill_201x201_wide", ["basin", "--fl", "hill", "--fv", "hill", "--grid", "201x201",
                                      "--out", "/dev/null", "--wide-lanes"], 5, None),
    ("lim_verified_dim2_wide", ["lim", "--dim", "2", "--method", "verified", "--wide-lanes"], 5, None),
    ("ga_hill_hill_default", ["ga", "--fl", "hill", "--fv", "hill", "--out", os.path.join(tmp, "ga.json")],
     3, None),
    # The issue's command: the CSV (one row per apex, ~48 MB) goes to /dev/null.
    ("simulate_apex_only_1e6", ["simulate", "--fl", "hill", "--fv", "hill", "--hops", "1000000",
                                "--apex-only", "--out", "/dev/null"], 3, 1000000),
]


stats = os.path.join(tmp, "time.txt")


def run_once(args, binary=hopper):
    cmd = ["/usr/bin/time", "-f", "%M %U %S", "-o", stats, binary] + args
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed with status {p.returncode}")
    rss_kb, user, system = open(stats).read().split()[-3:]
    return wall, float(rss_kb) / 1024.0, float(user) + float(system)


commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                        text=True).stdout.strip()
# Dirty: the code differs from the commit (regenerated results/ and docs/ do not count).
dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", "src", "include",
                        "apps", "bench", "CMakeLists.txt"],
                       capture_output=True, text=True).stdout.strip()
binaries = [(hopper, out)]
if baseline:
    binaries.append((os.path.join(baseline, "hopper"), baseline_out))
if only:
    unknown = set(only.split(",")) - {r[0] for r in rows}
    if unknown:
        sys.exit(f"unknown rows: {', '.join(sorted(unknown))}")
    rows = [r for r in rows if r[0] in only.split(",")]
results = []
for binary, _ in binaries:
    version = subprocess.run([binary, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    results.append({"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                    "commit": commit + ("-dirty" if dirty else ""), "hopper_version": version,
                    "host": platform.node(), "cpus": os.cpu_count(),
                    "load_average_1min": os.getloadavg()[0], "commands": []})
for label, args, n, returns in rows:
    for binary, _ in binaries:
        run_once(args, binary)  # warm the page cache
    samples = [[] for _ in binaries]
    for _ in range(n):  # alternating between the builds
        for k, (binary, _) in enumerate(binaries):
            samples[k].append(run_once(args, binary))
    for k, result in enumerate(results):
        walls = [s[0] for s in samples[k]]
        row = {"name": label, "command": "hopper " + " ".join(args),
               "repetitions": n, "median_wall_s": statistics.median(walls), "min_wall_s": min(walls),
               "median_peak_rss_mb": statistics.median(s[1] for s in samples[k]),
               "median_cpu_s": statistics.median(s[2] for s in samples[k])}
        if returns:
            row["returns"] = returns
            row["median_wall_per_return_us"] = row["median_wall_s"] / returns * 1e6
            row["median_cpu_per_return_us"] = row["median_cpu_s"] / returns * 1e6
        result["commands"].append(row)
        print(f"{label:28s} {result['hopper_version']:22s} wall {row['median_wall_s'] * 1e3:9.2f} ms "
              f"(min {row['min_wall_s'] * 1e3:.2f})  cpu {row['median_cpu_s'] * 1e3:9.2f} ms  "
              f"peak RSS {row['median_peak_rss_mb']:.1f} MB")
for result, (_, path) in zip(results, binaries):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    print("wrote", path)
EOF
