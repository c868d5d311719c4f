#!/usr/bin/env python3
"""The lanes tables of docs/performance.md and the README, from the committed benchmark JSON.

Inputs:  results/bench/lanes_core.json        (CoreThroughput, CommandThroughput; bench_lanes.sh)
         results/bench/cli_lanes_after.json   (whole-process rows of this build)
         results/bench/cli_lanes_before.json  (the same rows of the build before)
         results/bench/cli_lanes_wide.json    (the rows that run in lanes, with --wide-lanes)
Outputs: results/bench/lanes.md               (for the README, scripts/generators/update_readme.py)
         docs/performance.md                  (between the bench:lanes markers)
"""
import json
import os
import re
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
bench_dir = os.path.join(root, "results", "bench")
core = json.load(open(os.path.join(bench_dir, "lanes_core.json")))
after = json.load(open(os.path.join(bench_dir, "cli_lanes_after.json")))
before = json.load(open(os.path.join(bench_dir, "cli_lanes_before.json")))
wide = json.load(open(os.path.join(bench_dir, "cli_lanes_wide.json")))
champion = json.load(open(os.path.join(bench_dir, "lanes_ga_champion.json")))

scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
rows = {b["run_name"]: b for b in core["benchmarks"] if b.get("aggregate_name") == "median"}


def per_return_us(name):
    b = rows[name]
    return b["cpu_time"] * scale[b["time_unit"]] / b["returns"]


lanes = int(rows["CoreThroughput/0/1"]["lanes"])
kernel = [f"| system | one at a time | {lanes} lanes | speed-up | {lanes} wide lanes | speed-up |",
          "|---|---|---|---|---|---|"]
for system, label in (("1", "Hill–Hill"), ("0", "constant–linear")):
    one, many, w = (per_return_us(f"CoreThroughput/{system}/{m}") for m in (0, 1, 2))
    kernel.append(f"| {label} | {one:.2f} µs | {many:.2f} µs | {one / many:.2f}× | {w:.2f} µs | {one / w:.2f}× |")

# The work of three commands on one thread, lanes off and on: returns per second per core.
work = [f"| work (Hill–Hill a_S, one thread) | returns a run | one at a time | {lanes} lanes | speed-up "
        f"| wide lanes | speed-up |", "|---|---|---|---|---|---|---|"]
for row, label in (("0", "`returnmap`: P at 4096 heights, l0 … y* + 0.15 m"),
                   ("1", "`basin`: the 201 × 201 y–t_a grid, every start iterated until classified"),
                   ("2", "`lim --method verified --dim 2`: section basin and first-hop samples")):
    one, many, w = (rows[f"CommandThroughput/{row}/{m}"] for m in (0, 1, 2))
    rate_one, rate_many, rate_wide = one["items_per_second"], many["items_per_second"], w["items_per_second"]
    work.append(f"| {label} | {int(many['returns'])} | {rate_one / 1e3:.1f} k/s | {rate_many / 1e3:.1f} k/s | "
                f"{rate_many / rate_one:.2f}× | {rate_wide / 1e3:.1f} k/s | {rate_wide / rate_one:.2f}× |")

by_name = lambda j: {c["name"]: c for c in j["commands"]}
a, b, wd = by_name(after), by_name(before), by_name(wide)
# (row, what, how the figure is read, target, met(after, before))
specs = [
    ("returnmap_hill_hill_20000_out", "`hopper returnmap --fl hill --fv hill --points 20000 --out /dev/null`",
     "per return", lambda r: r["median_wall_per_return_us"], "µs", "≤ 3.5 µs", lambda x, y: x <= 3.5),
    ("basin_hill_hill_201x201", "`hopper basin --fl hill --fv hill --grid 201x201`", "whole process",
     lambda r: r["median_wall_s"], "s", "≤ 0.25 s", lambda x, y: x <= 0.25),
    ("sweep_fmax_hill_hill_31", "`hopper sweep --grid Fmax=1500:3000:31 --fl hill --fv hill`",
     "whole process", lambda r: r["median_wall_s"], "s", "≥ 1.5× faster", lambda x, y: y / x >= 1.5),
    ("lim_verified_dim2", "`hopper lim --dim 2 --method verified`", "whole process",
     lambda r: r["median_wall_s"], "s", "≤ 2 s", lambda x, y: x <= 2.0),
    ("ga_hill_hill_default", "`hopper ga --fl hill --fv hill` (default budget), champion "
     + ("identical" if champion["identical_champion"] else "DIFFERENT") + " to the build before ("
     + champion["hopper_version_now"] + " against " + champion["hopper_version_before"]
     + ("" if champion["identical_champion"] else
        f"; P_H {champion['orbit_now']['P_H']:.10f} against {champion['orbit_before']['P_H']:.10f}") + ")",
     "whole process", lambda r: r["median_wall_s"], "s", "≥ 1.5× faster, identical champion",
     lambda x, y: y / x >= 1.5 and champion["identical_champion"]),
]
whole = ["| command | figure | before | now | speed-up | now, `--wide-lanes` | speed-up | target | met |",
         "|---|---|---|---|---|---|---|---|---|"]
for name, what, how, value, unit, target, met in specs:
    x, y = value(a[name]), value(b[name])
    w = wd.get(name + "_wide")
    wide_cells = f"{value(w):.3g} {unit} | {y / value(w):.2f}×" if w else "– | –"
    verdict = "yes" if met(x, y) else ("with `--wide-lanes`" if w and met(value(w), y) else "no")
    whole.append(f"| {what} | {how} | {y:.3g} {unit} | {x:.3g} {unit} | {y / x:.2f}× | {wide_cells} | {target} | "
                 f"{verdict} |")

context = core["context"]
note = (f"Kernel: median CPU time of 5 repetitions, 4096 returns from y* − 0.03 … y* + 0.15 m on one "
        f"thread; work: returns per CPU second, median of 5 (SimulationOptions::lanes off and on, the "
        f"same bits; wide lanes: SimulationOptions::wide_lanes, within rounding of them); both {context['date']} at commit {context.get('commit', '?')} (load average "
        f"{context.get('load_avg', ['?'])[0]}). Whole process: median wall time on 2 cores; now: "
        f"{after['hopper_version']} at {after['date']} (load {after['load_average_1min']:.1f}); "
        f"before: {before['hopper_version']} at {before['date']} (load {before['load_average_1min']:.1f}); "
        f"wide lanes: {wide['hopper_version']} at {wide['date']} (load {wide['load_average_1min']:.1f}).")
body = "\n".join(kernel) + "\n\n" + "\n".join(work) + "\n\n" + "\n".join(whole) + "\n\n" + note
with open(os.path.join(bench_dir, "lanes.md"), "w") as f:
    f.write(body + "\n")

doc = os.path.join(root, "docs", "performance.md")
text = open(doc).read()
begin, end = "<!-- bench:lanes begin (scripts/bench/lanes_report.py) -->", "<!-- bench:lanes end -->"
if begin not in text:
    sys.exit("docs/performance.md has no bench:lanes markers")
text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: begin + "\n" + body + "\n" + end, text,
              flags=re.S)
open(doc, "w").write(text)
print(body)
