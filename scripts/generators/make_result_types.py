#!/usr/bin/env python3
"""Writes python/hopper/results.py, the TypedDicts of what each hopper function returns, out of
the results themselves: every command is called on a small case (SAMPLES below, a few seconds
in all), and each key's type is read from the values it returned. A key every sample of a
function returned is required; one only some returned (simulate's arrays without apex_only,
lim's LIM2 with dim >= 2) is optional. A test regenerates the text and fails when the committed
file drifts from the module, so a key added to a report shows up in the stubs (make_stubs.py
annotates each function with its result type) without an edit here.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/generators/make_result_types.py
       [--check] [--cli build/hopper]
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy

import hopper

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "python", "hopper", "results.py")


def class_name(function):
    """'return_map' -> 'ReturnMapResult'; Problem.evaluate -> 'EvaluationResult'."""
    return "".join(part.capitalize() for part in function.split("_")) + "Result"


def samples(cli, tmp):
    """{function: [a zero-argument call, ...]}: every dict-returning function of the module, on
    budgets small enough for the test suite; the variants that change the key set included."""
    hill = hopper.System("hill", "hill")
    design = hopper.symmetric(hill)
    profile = design["profile"]
    tiny_ga = dict(seed=5, population=8, generations=2, islands=1, nlopt_evals=5, seeds=False)

    def shards():
        paths = []
        for k in (0, 1):
            path = os.path.join(tmp, "part%d.csv" % k)
            subprocess.run([cli, "sweep", "--fl", "hill", "--fv", "hill", "--grid",
                            "Fmax=2400:2600:3", "--shard", "%d/2" % k, "--out", path],
                           check=True, capture_output=True)
            paths.append(path)
        return paths

    problem = hopper.Problem(hill, nodes=4)
    return {
        "symmetric": [lambda: design, lambda: hopper.symmetric(hill, y0=1.03)],
        "analyze": [lambda: hopper.analyze(hill, profile),
                    lambda: hopper.analyze(None, controller_file(tmp)),
                    lambda: hopper.analyze(None, controller_file(tmp), lim=True)],
        "return_map": [lambda: hopper.return_map(hill, profile, points=5),
                       lambda: hopper.return_map(hill, profile, points=5, enclose=True),
                       lambda: hopper.return_map(hill, profile, points=5,
                                                 out=os.path.join(tmp, "map.csv")),
                       lambda: hopper.return_map(None, controller_file(tmp), points=5)],
        "simulate": [lambda: hopper.simulate(hill, profile, hops=1),
                     lambda: hopper.simulate(hill, profile, hops=2, apex_only=True),
                     lambda: hopper.simulate(hill, profile, hops=1,
                                             out=os.path.join(tmp, "trajectory.csv"))],
        "lim": [lambda: hopper.lim(hill, profile, dim=1),
                lambda: hopper.lim(None, controller_file(tmp), dim=1),
                lambda: hopper.lim(hill, profile, dim=2, iterations=20),
                lambda: hopper.lim(hill, profile, dim=3, iterations=20)],
        "verified_lim": [lambda: hopper.verified_lim(hill, profile, dim=1),
                         lambda: hopper.verified_lim(hill, profile, dim=2)],
        "proven_lim": [lambda: hopper.proven_lim(
            hopper.System("constant", "linear"), proof_boxes=30,
            certificate=os.path.join(tmp, "certificate.json"))],
        "proof_check": [lambda: hopper.proof_check(os.path.join(tmp, "certificate.json"))],
        "basin": [lambda: hopper.basin(hill, profile, grid="5x5"),
                  lambda: hopper.basin(hill, profile, grid="5x5", plane="y-ydot"),
                  lambda: hopper.basin(hill, profile, grid=5, plane="y"),
                  lambda: hopper.basin(None, controller_file(tmp), grid="5x5")],
        "ga": [lambda: hopper.ga(hill, **tiny_ga)],
        "pareto": [lambda: hopper.pareto(hill, seed=4, population=8, generations=2,
                                         seeds=False)],
        "sweep": [lambda: hopper.sweep(hill, grid="Fmax=2000:2200:2"),
                  lambda: hopper.sweep(hill, grid=["Fmax=2000:2200:2", "m=70:90:2"])],
        "merge": [lambda: hopper.merge(shards(), out=os.path.join(tmp, "merged.csv"))],
        "continuation": [lambda: hopper.continuation(hill, profile, vary="Fmax", from_=2450,
                                                     to=2550),
                         lambda: hopper.continuation(None, controller_file(tmp), vary="G_F",
                                                     from_=0.45, to=0.55)],
        "compare": [lambda: hopper.compare("hill-hill", lim=False)],
        "figures": [lambda: hopper.figures(profile_file(profile, hill, tmp), hill,
                                           out_dir=os.path.join(tmp, "figures"))],
        "baselines": [lambda: hopper.baselines(
            "asym", systems="hill-hill", population=8, generations=2, islands=1, nlopt_evals=5,
            seeds=False, out_dir=os.path.join(tmp, "activations"),
            fronts_dir=os.path.join(tmp, "fronts"), verdict_out=os.path.join(tmp, "verdict"))],
        "evaluation": [lambda: problem.evaluate(numpy.full(4, 0.5))],
    }


def controller_file(tmp):
    """A reflex controller file (docs/controllers.md) with the documented defaults."""
    path = os.path.join(tmp, "reflex.json")
    with open(path, "w") as f:
        json.dump({"format": "hopper-controller", "format_version": 1,
                   "system": hopper.System("hill", "hill").to_dict(),
                   "controller": {"kind": "reflex"}, "start": {"y": 1.05, "a": 0.3}}, f)
    return path


def profile_file(profile, system, tmp):
    path = os.path.join(tmp, "profile.json")
    profile.save(path, system)
    return path


def type_of(value):
    """The annotation of one value (a list: of its elements when they agree)."""
    if value is None:
        return "None"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    if isinstance(value, str):
        return "str"
    if isinstance(value, numpy.ndarray):
        return "numpy.ndarray"
    if isinstance(value, dict):
        return "Dict[str, Any]"
    if isinstance(value, (list, tuple)):
        kinds = {type_of(v) for v in value}
        inner = kinds.pop() if len(kinds) == 1 else "Any"
        return ("List[%s]" if isinstance(value, list) else "Tuple[%s, ...]") % inner
    return type(value).__name__  # Profile, System


def join(types):
    """One annotation for the types a key took across samples."""
    types = set(types)
    if types == {"int", "float"}:
        return "float"
    optional = "None" in types
    types.discard("None")
    if not types:
        return "Optional[Any]"
    core = types.pop() if len(types) == 1 else "Any"
    return "Optional[%s]" % core if optional else core


def array_note(values):
    """'float64, 1-D' for the arrays a key held (the stub's comment), else ''."""
    arrays = [v for v in values if isinstance(v, numpy.ndarray)]
    if not arrays:
        return ""
    dtypes = sorted({a.dtype.name if a.dtype.kind != "U" else "str" for a in arrays})
    dims = sorted({a.ndim for a in arrays})
    return "  # %s, %s" % ("/".join(dtypes), "/".join("%d-D" % d for d in dims))


def result_class(function, results):
    """The source of the TypedDict of `function` from its sampled results."""
    name = class_name(function)
    keys = []
    for r in results:
        keys.extend(k for k in r if k not in keys)
    required = [k for k in keys if all(k in r for r in results)]
    optional = [k for k in keys if k not in required]
    if function == "evaluation":
        what = "hopper.Problem.evaluate returns: the search's account of one parameter vector."
    else:
        what = ("hopper.%s returns: the keys of its report (the CLI's --json) and its NumPy "
                "arrays." % function)

    def field(k):
        values = [r[k] for r in results if k in r]
        return "    %s: %s%s" % (k, join(type_of(v) for v in values), array_note(values))

    doc = '    """What %s"""' % what
    if not optional:
        return "class %s(TypedDict):\n%s\n%s" % (name, doc, "\n".join(field(k) for k in keys))
    base = "_%sKeys" % name
    return ("class %s(TypedDict):\n%s\n\n\nclass %s(%s, total=False):\n%s\n%s" %
            (base, "\n".join(field(k) for k in required), name, base, doc,
             "\n".join(field(k) for k in optional)))


def text(cli):
    with tempfile.TemporaryDirectory() as tmp:
        calls = samples(cli, tmp)
        results = {f: [call() for call in variants] for f, variants in calls.items()}
    classes = [result_class(f, rs) for f, rs in results.items()]
    mapping = ["    %r: %s," % (f, class_name(f)) for f in results if f != "evaluation"]
    head = ['"""The result types of the hopper functions: the TypedDicts of each dict they return',
            "(generated by scripts/generators/make_result_types.py from real results: do not edit).",
            "The keys of a class's total=False part appear only with some options (simulate's",
            'arrays without apex_only, lim\'s LIM2 with dim=2). Units: each function\'s docstring."""',
            "from typing import Any, Dict, List, Optional, Tuple, TypedDict", "",
            "import numpy", "", "from ._core import Profile", "", "", ""]
    tail = ["", "", "", "#: The result type of each module-level function that returns a dict.",
            "RESULT_TYPES = {"] + mapping + ["}"]
    return "\n".join(head) + "\n\n\n".join(classes) + "\n".join(tail) + "\n"


def main(argv):
    cli = os.path.join(HERE, "..", "..", "build", "hopper")
    if "--cli" in argv:
        cli = argv[argv.index("--cli") + 1]
    generated = text(cli)
    if "--check" in argv:
        with open(OUT) as f:
            if f.read() != generated:
                raise SystemExit("python/hopper/results.py is out of date: run "
                                 "scripts/generators/make_result_types.py")
        return
    with open(OUT, "w") as f:
        f.write(generated)


if __name__ == "__main__":
    main(sys.argv[1:])
