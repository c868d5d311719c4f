#!/usr/bin/env bash
# Whole-process wall time of `hopper lim --method verified` (--dim 2 and --dim 3) on every
# committed profile (results/activations/*.json): the slowest of them per dimension goes into
# results/bench/verified_lim.json for the README's timings table, every run into "runs".
# Usage: scripts/bench/bench_verified_lim.sh [build-dir] [out.json]     (Release build, idle machine)
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-results/bench/verified_lim.json}
exec /usr/bin/python3 - "$build" "$out" <<'PY'
import glob, json, os, subprocess, sys, time

build, out = sys.argv[1], sys.argv[2]
hopper = os.path.join(build, "hopper")
runs, worst = [], {}
for path in sorted(glob.glob("results/activations/*.json")):
    for dim in (2, 3):
        t0 = time.monotonic()
        res = subprocess.run([hopper, "lim", "--dim", str(dim), "--method", "verified",
                              "--activation", path, "--json"], check=True, capture_output=True,
                             text=True)
        wall = time.monotonic() - t0
        doc = json.loads(res.stdout)
        runs.append({"profile": os.path.basename(path), "dim": dim, "wall_s": round(wall, 3),
                     "value": doc["LIM%d_verified" % dim], "samples": doc["samples"]})
        key = "LIM%d slowest of %d profiles" % (dim, len(glob.glob("results/activations/*.json")))
        worst[key] = max(worst.get(key, 0.0), round(wall, 2))
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                        text=True).stdout.strip()
doc = {"benchmark": "verified LIM, every committed profile (whole process, 2 cores)",
       "command": "build/hopper lim --dim {2,3} --method verified --activation results/activations/*.json",
       "wall_s": worst, "target_s": 2.0, "targets_s": {"LIM2": 2.0, "LIM3": 10.0},
       "runs": runs, "cores": os.cpu_count(), "build": "Release", "commit": commit,
       "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
       "load_average_1min": round(os.getloadavg()[0], 2)}
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
print(json.dumps({k: v for k, v in doc.items() if k != "runs"}))
PY
