#!/usr/bin/env bash
# Wall time of the README's main job (`hopper compare && hopper figures` on built-in
# defaults: twelve-plus controllers with LIM1-3 at Table 3 settings, then every figure), into a
# scratch folder so results/ is untouched. Median of N runs; writes results/bench/main_job.json
# with the command, the runs, date and commit.
# Usage: scripts/bench/bench_main_job.sh [build-dir] [runs] [out.json]     (Release build expected)
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
runs=${2:-3}
out=${3:-results/bench/main_job.json}
exec /usr/bin/python3 - "$build" "$runs" "$out" <<'PY'
import json, os, statistics, subprocess, sys, tempfile, time

build, runs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
hopper = os.path.join(build, "hopper")
walls = []
for _ in range(runs):
    tmp = tempfile.mkdtemp(prefix="hopper_main_job_")
    t0 = time.monotonic()
    subprocess.run([hopper, "-q", "compare", "--out-dir", tmp], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([hopper, "-q", "figures", "--out-dir", os.path.join(tmp, "figures")], check=True,
                   stdout=subprocess.DEVNULL)
    walls.append(time.monotonic() - t0)
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
doc = {"benchmark": "the README's main job: compare, then figures (built-in defaults)",
       "command": "build/hopper compare && build/hopper figures",
       "wall_s": round(statistics.median(walls), 2), "runs_s": [round(w, 3) for w in walls],
       "cores": os.cpu_count(), "build": "Release", "commit": commit,
       "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
       "load_average_1min": round(os.getloadavg()[0], 2)}
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
print(json.dumps(doc))
PY
