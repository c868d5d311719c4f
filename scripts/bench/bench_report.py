#!/usr/bin/env python3
"""Turns the committed benchmark JSON into the figures of docs/performance.md.

Inputs:  results/bench/core.json         (scripts/bench/bench_core.sh, Google Benchmark JSON)
         results/bench/cli_startup.json  (scripts/bench/bench_cli.sh)
Outputs: results/bench/work_precision.csv (time per return vs apex error, every stepper)
         results/bench/targets.json       (the issue-9 target table, now vs target)
         results/bench/targets.md          (the same table, for the README)
         results/bench/floor.json, floor.md (the latency floor of an apex return, per system)
         docs/performance.md               (the tables between the bench:targets,
                                            bench:floor and bench:steps markers)
Then `gnuplot scripts/bench/plot_work_precision.gp` draws docs/work_precision.png.
Times are the median CPU time over the benchmark repetitions (the 2-core machine is shared:
wall time there includes other processes' load); whole-process rows are median wall time.
"""
import csv
import json
import os
import re
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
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
                    "cpu_time_per_return_us": to_us(b), "wall_time_per_return_us": to_us(b, "real_time"),
                    "steps_per_return": b["steps_per_return"],
                    "rejected_per_return": b["rejected_per_return"]})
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
                "note": f"median of {sim['repetitions']}, --out /dev/null", "source": "cli_startup.json"})
for t in targets:
    t["met"] = t["now"] <= t["target"]

with open(os.path.join(bench_dir, "targets.json"), "w") as f:
    json.dump({"core_date": core["context"]["date"], "core_commit": core["context"].get("commit", "unknown"),
               "cli_date": cli["date"],
               "cli_commit": cli["commit"], "rows": targets}, f, indent=2, ensure_ascii=False)
    f.write("\n")

lines = ["| what | measured | target | met | setting / note |", "|---|---|---|---|---|"]
for t in targets:
    lines.append(f"| {t['what']} | {t['now']:.3g} {t['unit']} | ≤ {t['target']:g} {t['unit']} | "
                 f"{'yes' if t['met'] else 'no'} | {t['note']} |")
lines.append("")
lines.append(f"Benchmarks of {core['context']['date']} at commit "
             f"{core['context'].get('commit', 'unknown')} (load average "
             f"{core['context']['load_avg'][0]:.1f} on {core['context']['num_cpus']} CPUs), "
             f"CLI timings of {cli['date']} at commit {cli['commit']} (load average "
             f"{cli['load_average_1min']:.1f}).")
table = "\n".join(lines)
# The same table for the README (scripts/generators/update_readme.py, section text:bench/targets.md).
with open(os.path.join(bench_dir, "targets.md"), "w") as f:
    f.write(table + "\n")

# The latency floor of one apex return: the stage evaluations a stepper needs per return at
# the accuracy of the target (accepted + rejected steps times the new right-hand side
# evaluations per step) times the measured latency of one evaluation that depends on the last
# (CoreStanceFieldLatency). Stages are sequential inside a step, so no step can be cheaper than
# its stages' latency; the stepper's own arithmetic, the step-size control and event location
# come on top. Bulirsch-Stoer varies its stages per step and is left out.
stages_per_step = {"dopri5": 6, "fehlberg78": 13}  # dopri5 FSAL: 6 new; RKF78: 12 + end slope
latency_ns = {"hill-hill": to_us(core_m["CoreStanceFieldLatency/0"]) * 1e3,
              "constant-linear": to_us(core_m["CoreStanceFieldLatency/1"]) * 1e3}
floor_rows = []
for system, target in (("hill-hill", 3.0), ("constant-linear", 2.0)):
    for r in wp_rows:
        if r["system"] != system or r["stepper"] not in stages_per_step or r["apex_error_m"] > 1e-10:
            continue
        evaluations = (r["steps_per_return"] + r["rejected_per_return"]) * stages_per_step[r["stepper"]]
        floor_rows.append({"system": system, "stepper": r["stepper"], "rel_tol": r["rel_tol"],
                           "apex_error_m": r["apex_error_m"], "steps": r["steps_per_return"],
                           "evaluations": evaluations, "latency_ns": latency_ns[system],
                           "floor_us": evaluations * latency_ns[system] * 1e-3,
                           "measured_us": r["cpu_time_per_return_us"], "target_us": target})
best_floor = {}
for r in floor_rows:
    if r["system"] not in best_floor or r["floor_us"] < best_floor[r["system"]]["floor_us"]:
        best_floor[r["system"]] = r
with open(os.path.join(bench_dir, "floor.json"), "w") as f:
    json.dump({"core_date": core["context"]["date"], "core_commit": core["context"].get("commit", "unknown"),
               "max_apex_error_m": 1e-10, "stages_per_step": stages_per_step,
               "cheapest_per_system": best_floor, "rows": floor_rows}, f, indent=2)
    f.write("\n")
floor_lines = ["| system | stepper, rel_tol (apex error) | steps / return | stage evaluations | "
               "latency / evaluation | floor | measured | target |", "|---|---|---|---|---|---|---|---|"]
for system in ("hill-hill", "constant-linear"):
    r = best_floor[system]
    floor_lines.append(
        f"| {system} | {r['stepper']} {r['rel_tol']:.0e} ({r['apex_error_m']:.1e} m) | {r['steps']:.1f} | "
        f"{r['evaluations']:.0f} | {r['latency_ns']:.1f} ns | {r['floor_us']:.2f} µs | "
        f"{r['measured_us']:.2f} µs | ≤ {r['target_us']:g} µs |")
floor_table = "\n".join(floor_lines)

# The whole-run rows at the analysis tolerances (dopri5 rel_tol 1e-9): their returns times the
# floor of one such return. The return from y* (CoreStanceSteps, Hill-Hill, 256 intervals) is
# the hop of `simulate` and stands, approximately, for the perturbed starts of the LIM; the
# returnmap range is the work-precision heights (y* - 0.03 ... y* + 0.15 m) on two cores.
near = core_m["CoreStanceSteps/2/2/256"]
near_floor_us = (near["steps"] + near["rejected"]) * 6 * latency_ns["hill-hill"] * 1e-3
span = next(r for r in wp_rows if r["system"] == "hill-hill" and r["stepper"] == "dopri5"
            and abs(r["rel_tol"] - 1e-9) < 1e-15)
span_floor_us = (span["steps_per_return"] + span["rejected_per_return"]) * 6 * latency_ns["hill-hill"] * 1e-3
run_rows = [
    ("LIM₂ Hill–Hill (Table 3 settings)", f"{lim['apex_returns']:.0f} returns near y* (≈)", near_floor_us,
     lim["apex_returns"] * near_floor_us * 1e-3, "ms", to_us(lim) / 1e3, 6.0),
    ("`simulate --hops 1000000 --apex-only`", "10⁶ returns from y*", near_floor_us,
     1e6 * near_floor_us * 1e-6, "s", sim["median_wall_s"], 5.0),
    ("`returnmap --points 20000`, per return on 2 cores", "y* − 0.03 … y* + 0.15 m", span_floor_us,
     span_floor_us / 2, "µs", rm["median_wall_per_return_us"], 5.0),
]
run_lines = ["| row | returns | floor per return | floor of the row | measured | target |",
             "|---|---|---|---|---|---|"]
for what, returns, per_return, row_floor, unit, measured, target in run_rows:
    run_lines.append(f"| {what} | {returns} | {per_return:.2f} µs | {row_floor:.3g} {unit} | "
                     f"{measured:.3g} {unit} | ≤ {target:g} {unit} |")
floor_table += "\n\n" + "\n".join(run_lines)

# Steps per return by system and a_S table resolution (CoreStanceSteps).
fl_names = {"0": "constant", "1": "linear", "2": "hill"}
fv_names = {"1": "linear", "2": "hill"}
step_lines = ["| system | a_S intervals per half | accepted / rejected steps | time per return |",
              "|---|---|---|---|"]
for name, b in sorted(medians("CoreStanceSteps/").items(),
                      key=lambda kv: (kv[0].split("/")[2], kv[0].split("/")[1], int(kv[0].split("/")[3]))):
    _, fl, fv, intervals = name.split("/")
    step_lines.append(f"| {fl_names[fl]}–{fv_names[fv]} | {intervals} | {b['steps']:.0f} / {b['rejected']:.0f} | "
                      f"{to_us(b):.2f} µs |")
steps_table = "\n".join(step_lines)


# The same two floor tables for the README (scripts/generators/update_readme.py, text:bench/floor.md).
with open(os.path.join(bench_dir, "floor.md"), "w") as f:
    f.write(floor_table + "\n")


def replace_section(text, name, body):
    begin, end = f"<!-- bench:{name} begin (scripts/bench/bench_report.py) -->", f"<!-- bench:{name} end -->"
    if begin not in text:
        sys.exit(f"docs/performance.md has no bench:{name} markers")
    return re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: begin + "\n" + body + "\n" + end,
                  text, flags=re.S)


doc = os.path.join(root, "docs", "performance.md")
text = open(doc).read()
text = replace_section(text, "targets", table)
text = replace_section(text, "floor", floor_table)
text = replace_section(text, "steps", steps_table)
open(doc, "w").write(text)
print(table)
print()
print(floor_table)
print()
print(steps_table)
