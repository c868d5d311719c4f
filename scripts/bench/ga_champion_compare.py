#!/usr/bin/env python3
"""The GA's champion from two builds, compared (scripts/bench/bench_lanes.sh): the identical profile
(its activation bit for bit), the same search and the same scores to 1e-12 relative.
Usage: ga_champion_compare.py now.json before.json out.json version_now version_before
(the first two: `hopper ga --out` of each build for the same seed and budget)."""
import json, sys, time
volatile = {"ga_time_s", "wall_time_s", "written_utc", "version", "commit", "hopper_version"}
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in volatile}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
def differences(a, b, path=""):
    """Where a and b differ: exactly for all but floats, which may differ by 1e-12 relative."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = [path + "/" + k for k in sorted(set(a) ^ set(b))]
        for k in sorted(set(a) & set(b)):
            out += differences(a[k], b[k], path + "/" + k)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [path]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, "%s[%d]" % (path, i))]
    if isinstance(a, float) and isinstance(b, float):
        return [] if abs(a - b) <= 1e-12 * max(abs(a), abs(b)) else [path]
    return [] if a == b else [path]
now, before = (strip(json.load(open(p))) for p in sys.argv[1:3])
different = differences(now, before)
json.dump({"command": "hopper ga --fl hill --fv hill (default seed and budget)",
           "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "hopper_version_now": sys.argv[4], "hopper_version_before": sys.argv[5],
           "identical_champion": now["activation"] == before["activation"] and not different,
           "bit_identical": now == before,
           "differences_beyond_1e-12": different,
           "activation_now": now["activation"], "activation_before": before["activation"],
           "orbit_now": now["orbit"], "orbit_before": before["orbit"]},
          open(sys.argv[3], "w"), indent=2)
