#!/usr/bin/env python3
"""Turns the committed benchmark JSON into the figures of docs/performance.md.

Inputs:  results/bench/core.json         (build/hopper_bench, Google Benchmark JSON)
         results/bench/cli_startup.json  (scripts/bench_cli.sh)
Outputs: results/bench/work_precision.csv (time per return vs apex error, every stepper)
         results/bench/targets.json       (the issue-9 target table, now vs target)
         results/bench/targets.md          (the same table, for the README)
         docs/performance.md               (the table between the bench:targets markers)
Then `gnuplot scripts/plot_work_precision.gp` draws docs/work_precision.png.
Times are the median CPU time over the benchmark repetitions (the 2-core machine is shared:
wall time there includes other processes' load); whole-process rows are median wall time.
"""
import csv
import json
import os
import re
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
bench_dir = os.path.join(root, "results", "bench")
core = json.load(open(os.path.join(bench_dir, "core.json")))
cli = json.load(open(os.path.join(bench_dir, "cli_startup.json")))


def medians(prefix):
    return {b["run_name"]: b for b in core["benchmarks"]
            if b.get("aggregate_name") == "median" and b["run_name"].startswith(prefix)}


def to_us(b, key="cpu_time"):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
    return b[key] * scale


# Work-precision CSV.
systems = {"0": "hill-hill", "1": "constant-linear"}
steppers = {"0": "dopri5", "1": "fehlberg78", "2": "bulirsch_stoer"}
wp_rows = []
for name, b in sorted(medians("WorkPrecision/").items()):
    _, system, stepper, k = name.split("/")
    wp_rows.append({"system": systems[system], "stepper": steppers[stepper],
                    "rel_tol": b["rel_tol"], "apex_error_m": b["apex_error_m"],
                    "cpu_time_per_return_us": to_us(b), "wall_time_per_return_us": to_us(b, "real_time")})
wp_rows.sort(key=lambda r: (r["system"], r["stepper"], -r["rel_tol"]))
with open(os.path.join(bench_dir, "work_precision.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(wp_rows[0].keys()))
    w.writeheader()
    for r in wp_rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def cheapest(system, max_error=1e-10):
    ok = [r for r in wp_rows if r["system"] == system and r["apex_error_m"] <= max_error]
    return min(ok, key=lambda r: r["cpu_time_per_return_us"])


def cli_row(name):
    return next(c for c in cli["commands"] if c["name"] == name)


core_m = medians("")
targets = []
for system, label, target in (("hill-hill", "apex return, Hill–Hill a_S, apex error ≤ 1e-10 m", 3.0),
                              ("constant-linear", "apex return, constant–linear a_S, same accuracy", 2.0)):
    r = cheapest(system)
    targets.append({"what": label, "now": r["cpu_time_per_return_us"], "unit": "µs",
                    "target": target,
                    "note": f"{r['stepper']} rel_tol {r['rel_tol']:.0e}, error {r['apex_error_m']:.1e} m",
                    "source": "core.json WorkPrecision"})
rm = cli_row("returnmap_hill_hill_20000")
targets.append({"what": "`hopper returnmap --fl hill --fv hill --points 20000`, whole process, per return",
                "now": rm["median_wall_per_return_us"], "unit": "µs", "target": 5.0,
                "note": f"wall {rm['median_wall_s']:.2f} s / 20000", "source": "cli_startup.json"})
mono = core_m["CoreMonodromyHillHill"]
targets.append({"what": "monodromy, Hill–Hill", "now": to_us(mono), "unit": "µs", "target": 15.0,
                "note": "CoreMonodromyHillHill", "source": "core.json"})
lim = core_m["BM_Lim/2/1"]
targets.append({"what": "LIM₂ Hill–Hill at Table 3 settings", "now": to_us(lim) / 1e3, "unit": "ms",
                "target": 6.0, "note": f"{lim['apex_returns']:.0f} apex returns, BM_Lim/2/1",
                "source": "core.json"})
v = cli_row("version")
targets.append({"what": "`hopper --version` wall", "now": v["median_wall_s"] * 1e3, "unit": "ms",
                "target": 10.0, "note": f"median of {v['repetitions']}", "source": "cli_startup.json"})
targets.append({"what": "`hopper --version` peak memory", "now": v["median_peak_rss_mb"], "unit": "MB",
                "target": 15.0, "note": "peak RSS, /usr/bin/time %M", "source": "cli_startup.json"})
l2 = cli_row("lim_dim2_constant_linear")
targets.append({"what": "`hopper lim --dim 2 --fl constant --fv linear`, whole process",
                "now": l2["median_wall_s"] * 1e3, "unit": "ms", "target": 25.0,
                "note": f"median of {l2['repetitions']}", "source": "cli_startup.json"})
sim = cli_row("simulate_apex_only_1e6")
targets.append({"what": "`hopper simulate --fl hill --fv hill --hops 1000000 --apex-only`",
                "now": sim["median_wall_s"], "unit": "s", "target": 5.0,
                "note": f"median of {sim['repetitions']}, --out a tmp file", "source": "cli_startup.json"})
for t in targets:
    t["met"] = t["now"] <= t["target"]

with open(os.path.join(bench_dir, "targets.json"), "w") as f:
    json.dump({"core_date": core["context"]["date"], "cli_date": cli["date"],
               "cli_commit": cli["commit"], "rows": targets}, f, indent=2, ensure_ascii=False)
    f.write("\n")

lines = ["| what | measured | target | met | setting / note |", "|---|---|---|---|---|"]
for t in targets:
    lines.append(f"| {t['what']} | {t['now']:.3g} {t['unit']} | ≤ {t['target']:g} {t['unit']} | "
                 f"{'yes' if t['met'] else 'no'} | {t['note']} |")
lines.append("")
lines.append(f"Benchmarks of {core['context']['date']} (load average "
             f"{core['context']['load_avg'][0]:.1f} on {core['context']['num_cpus']} CPUs), "
             f"CLI timings of {cli['date']} at commit {cli['commit']} (load average "
             f"{cli['load_average_1min']:.1f}).")
table = "\n".join(lines)
# The same table for the README (scripts/update_readme.py, section text:bench/targets.md).
with open(os.path.join(bench_dir, "targets.md"), "w") as f:
    f.write(table + "\n")

doc = os.path.join(root, "docs", "performance.md")
text = open(doc).read()
begin, end = "<!-- bench:targets begin (scripts/bench_report.py) -->", "<!-- bench:targets end -->"
if begin not in text:
    sys.exit("docs/performance.md has no bench:targets markers")
text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: begin + "\n" + table + "\n" + end,
              text, flags=re.S)
open(doc, "w").write(text)
print(table)
