#!/usr/bin/env bash
# Runs and times the searches behind the baselines and the verdict, writing the results where
# the README and the figures read them and the timings to results/bench/:
#   robust   hopper baselines --robust  -> results/activations/robust_*.json  (robust_search.json)
#   fronts   hopper baselines --fronts  -> results/fronts/                    (front_search.json)
#   verdict  hopper baselines --verdict -> results/verdict.{json,md}          (verdict_search.json)
# Usage: scripts/bench/bench_searches.sh [build-dir] [robust] [fronts] [verdict]  (default: all, in
# this order: the fronts are seeded with the robust profiles, the verdict reads the fronts).
# Release build, idle machine.
set -eu
cd "$(dirname "$0")/../.."
build=build
if [ $# -gt 0 ] && [ -d "$1" ]; then build=$1; shift; fi
[ $# -gt 0 ] || set -- robust fronts verdict
exec /usr/bin/python3 - "$build" "$@" <<'PY'
import glob, json, os, subprocess, sys, time

build, kinds = sys.argv[1], sys.argv[2:]
TARGETS = {"robust": 180, "fronts": 420, "verdict": 600}  # seconds, all six systems
NAMES = {"robust": "robust_search", "fronts": "front_search", "verdict": "verdict_search"}
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                        text=True).stdout.strip()
for kind in kinds:
    if kind not in TARGETS:
        sys.exit("bench_searches: unknown run '%s' (robust, fronts, verdict)" % kind)
    command = [os.path.join(build, "hopper"), "baselines", "--" + kind, "--json", "-q"]
    started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    t0 = time.monotonic()
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    wall = time.monotonic() - t0
    doc = json.loads(out)
    per_system = []
    if kind == "robust":
        for path in sorted(glob.glob("results/activations/robust_*.json")):
            with open(path) as f:
                p = json.load(f)["provenance"]
            per_system.append({"system": os.path.basename(path)[7:-5],
                               "wall_s": round(p["result"]["wall_time_s"], 1),
                               "evaluations": p["result"]["evaluations"],
                               "meets_bars": p["meets_bars"]})
    elif kind == "fronts":
        for f in doc["fronts"]:
            per_system.append({"system": f["system"], "wall_s": round(f["wall_time_s"], 1),
                               "evaluations": f["evaluations"], "profiles": f["profiles"]})
    else:
        for s in doc["systems"]:
            per_system.append({"system": s["system"], "wall_s": round(s.get("wall_time_s", 0), 1),
                               "a_S_dominated": s["a_S_dominated"]})
    bench = {"benchmark": "hopper baselines --%s (all six systems)" % kind,
             "command": "build/hopper baselines --%s --json" % kind,
             "wall_s": round(wall, 1), "target_s": TARGETS[kind], "cores": os.cpu_count(),
             "build": "Release", "commit": commit, "started_utc": started,
             "finished_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
             "load_average_1min": round(os.getloadavg()[0], 2), "per_system": per_system}
    with open("results/bench/%s.json" % NAMES[kind], "w") as f:
        json.dump(bench, f, indent=1)
        f.write("\n")
    print(json.dumps({k: v for k, v in bench.items() if k != "per_system"}))
PY
