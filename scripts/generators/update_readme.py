#!/usr/bin/env python3
"""Regenerates the README's generated sections from results/ (never typed by hand).

A generated section sits between two markers:
    <!-- generated:NAME begin -->
    ...
    <!-- generated:NAME end -->
NAME is one of
    table2:CONTROLLER   rows of results/table2.csv for that controller (symmetric, asymmetric,
                        ...), one per system in Table 2 order, "value (paper)" per measure
    bench:FILE[:FILTER] a Google Benchmark JSON file under results/bench/ (benchmarks whose
                        name contains FILTER), as a table of times
    text:FILE           the contents of a Markdown file under results/ (e.g. a generated table)
    front:NAME          a sentence on the GA front results/fronts/NAME.csv (NAME is
                        ga_<fl>-<fv>_<K1>-<K2>): how many profiles, and how many are at
                        least as good as that system's symmetric a_S (results/table2.csv)
                        on both objectives
    timings:F1,F2,...   whole-run timings under results/bench/ (JSON with "benchmark",
                        "command", "wall_s" (a number, or {"label": seconds}), optional
                        "target_s" (or "targets_s": {"label": seconds}) and "commit"), one row
                        each

Usage: scripts/generators/update_readme.py            rewrite README.md in place
       scripts/generators/update_readme.py --check    exit 1 (and name the sections) if README.md differs
Standard library only, so any python3 runs it.
"""
import csv
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SYSTEMS = ["constant-linear", "linear-linear", "hill-linear",
           "constant-hill", "linear-hill", "hill-hill"]
MEASURES = ["y_max", "frequency", "floquet", "C_EL", "W_CE", "P_H", "P_W", "LIM1", "LIM1_verified",
            "LIM2", "LIM2_verified", "LIM3", "LIM3_verified", "TV_a"]
MARKER = re.compile(r"(<!-- generated:(?P<name>[^ ]+) begin -->\n)(?P<body>.*?)(<!-- generated:(?P=name) end -->)",
                    re.S)


def fmt(v):
    """As the tables of `hopper compare` print a measure: one decimal from 100 up, else four."""
    return "%.1f" % v if abs(v) >= 100 else "%.4f" % v


def table2(controller):
    path = os.path.join(ROOT, "results", "table2.csv")
    cells = {}
    with open(path, newline="") as f:
        # hopper's CSVs start with a "# units:" line (src/common/csv.cpp).
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if row["controller"] != controller:
                continue
            text = fmt(float(row["value"])) if row["value"] else "–"
            if row.get("limited_by_box") == "true":
                text = "≥ " + text  # the Table 3 box's distance: no failure inside it
            if row["paper"]:
                text += " (%s)" % fmt(float(row["paper"]))
            cells[(row["system"], row["measure"])] = text
    systems = [s for s in SYSTEMS if any((s, m) in cells for m in MEASURES)]
    if not systems:
        raise SystemExit("update_readme: no %s rows in %s" % (controller, path))
    lines = ["| f_l–f_v | " + " | ".join(MEASURES) + " |",
             "|---" * (len(MEASURES) + 1) + "|"]
    for s in systems:
        lines.append("| %s | " % s + " | ".join(cells.get((s, m), "–") for m in MEASURES) + " |")
    return "\n".join(lines) + "\n"


def bench(spec):
    file, _, name_filter = spec.partition(":")
    path = os.path.join(ROOT, "results", "bench", file)
    with open(path) as f:
        doc = json.load(f)
    lines = ["| benchmark | time | CPU time |", "|---|---|---|"]
    for b in doc.get("benchmarks", []):
        if name_filter and name_filter not in b["name"]:
            continue
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        unit = b.get("time_unit", "ns")
        lines.append("| %s | %.3g %s | %.3g %s |" % (b["name"], b["real_time"], unit, b["cpu_time"], unit))
    ctx = doc.get("context", {})
    lines.append("")
    lines.append("(%s, %s CPUs, hopper built in Release; from results/bench/%s)"
                 % (ctx.get("date", "?"), ctx.get("num_cpus", "?"), file))
    return "\n".join(lines) + "\n"


def text(file):
    with open(os.path.join(ROOT, "results", file)) as f:
        body = f.read()
    return body if body.endswith("\n") else body + "\n"


def front(name):
    m = re.fullmatch(r"ga_(?P<system>[a-z]+-[a-z]+)_(?P<k1>[A-Za-z0-9_]+)-(?P<k2>[A-Za-z0-9]+)", name)
    if not m:
        raise SystemExit("update_readme: front name '%s' is not ga_<fl>-<fv>_<K1>-<K2>" % name)
    system, keys = m.group("system"), (m.group("k1"), m.group("k2"))
    with open(os.path.join(ROOT, "results", "fronts", name + ".csv"), newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    a_s = {}
    with open(os.path.join(ROOT, "results", "table2.csv"), newline="") as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if row["controller"] == "symmetric" and row["system"] == system:
                a_s[row["measure"]] = float(row["value"])
    good = sum(all(float(r[k]) >= a_s[k] for k in keys) for r in rows)
    return ("finds %d non-dominated profiles, %d of them at least as good as a_S on both %s "
            "(%s) and %s (%s)\n" % (len(rows), good, keys[0], fmt(a_s[keys[0]]), keys[1],
                                      fmt(a_s[keys[1]])))


def seconds(v):
    return "%.3g s" % v


def timings(spec):
    lines = ["| run | command | wall time | target |", "|---|---|---|---|"]
    for file in spec.split(","):
        with open(os.path.join(ROOT, "results", "bench", file)) as f:
            doc = json.load(f)
        wall = doc["wall_s"]
        if isinstance(wall, dict):
            wall = ", ".join("%s %s" % (seconds(v), k.replace("_", " ")) for k, v in wall.items())
        else:
            wall = seconds(wall)
        target = "≤ " + seconds(doc["target_s"]) if "target_s" in doc else "–"
        if isinstance(doc.get("targets_s"), dict):  # one target per labelled wall time
            target = ", ".join("≤ %s %s" % (seconds(v), k) for k, v in doc["targets_s"].items())
        command = doc["command"].replace("|", "\\|")  # a pipe would split the Markdown cell
        lines.append("| %s | `%s` | %s | %s |" % (doc["benchmark"], command, wall, target))
    lines.append("")
    lines.append("(from results/bench/%s)" % ", results/bench/".join(spec.split(",")))
    return "\n".join(lines) + "\n"


def generate(name):
    kind, _, arg = name.partition(":")
    if kind == "table2":
        return table2(arg)
    if kind == "bench":
        return bench(arg)
    if kind == "text":
        return text(arg)
    if kind == "timings":
        return timings(arg)
    if kind == "front":
        return front(arg)
    raise SystemExit("update_readme: unknown generated section '%s'" % name)


def main():
    args = sys.argv[1:]
    if any(a != "--check" for a in args):
        print(__doc__.strip())
        return 0 if args in (["-h"], ["--help"]) else 2
    check = "--check" in args
    readme = os.path.join(ROOT, "README.md")
    with open(readme) as f:
        old = f.read()
    stale = []

    def replace(m):
        body = generate(m.group("name"))
        if body != m.group("body"):
            stale.append(m.group("name"))
        return m.group(1) + body + m.group(4)

    new = MARKER.sub(replace, old)
    if check:
        if stale:
            print("README.md is out of date in: " + ", ".join(stale) +
                  " (run scripts/generators/update_readme.py after regenerating results/)")
            return 1
        print("README.md generated sections match results/")
        return 0
    if new != old:
        with open(readme, "w") as f:
            f.write(new)
    print("README.md: %d section(s) regenerated" % len(stale))
    return 0


if __name__ == "__main__":
    sys.exit(main())
