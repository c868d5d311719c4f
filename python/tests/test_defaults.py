"""The defaults are one: every keyword default of a Python call equals the default that
`hopper <command> --help` shows for the same option (both read the library's structs:
SystemSpec, GeneticSearchOptions, FamilyOptions, SimulateRequest, ...). The commands whose
options are a request's field table are checked by test_request_tables.py instead."""

import ast
import re

import pytest

import hopper
from conftest import cli_help, signature_parameters

def cli_default(command, option):
    """The default `hopper command --help` shows for option ("--hops INT:[1, 100000]=500")."""
    pattern = re.compile(r"^%s [A-Z]+(?::(?:[\[(][^\]]*\]|\{[^}]*\}|[A-Z]+ in \[[^\]]*\]))?=(\S+)" %
                         re.escape(option))
    for line in cli_help(command).splitlines():
        m = pattern.match(line.strip())
        if m:
            return m.group(1)
    raise AssertionError("no default shown for %s in hopper %s --help" % (option, command))


def python_default(call, keyword):
    """The default of `keyword` in the pybind11 signature of `call` (a function or class)."""
    defaults = dict(signature_parameters(call))
    assert defaults.get(keyword) is not None, "no default for %s of %s" % (keyword, call)
    return ast.literal_eval(defaults[keyword])


def same(cli_text, py_value):
    if isinstance(py_value, str):
        return cli_text == py_value
    return float(cli_text) == float(py_value)


ROWS = [  # (command, CLI option, Python call, keyword)
    ("symmetric", "--fl", hopper.System, "fl"),
    ("symmetric", "--fv", hopper.System, "fv"),
    ("simulate", "--hops", hopper.simulate, "hops"),
    ("simulate", "--dt", hopper.simulate, "dt"),
    ("simulate", "--max-stance-time", hopper.simulate, "max_stance_time"),
    ("lim", "--dim", hopper.lim, "dim"),
    ("lim", "--cells", hopper.lim, "cells"),
    ("lim", "--seed", hopper.lim, "seed"),
    ("lim", "--scheme", hopper.lim, "scheme"),
    ("lim", "--resolution", hopper.verified_lim, "resolution"),
    ("lim", "--min-depth", hopper.verified_lim, "min_depth"),
    ("ga", "--seed", hopper.ga, "seed"),
    ("ga", "--population", hopper.ga, "population"),
    ("ga", "--generations", hopper.ga, "generations"),
    ("ga", "--islands", hopper.ga, "islands"),
    ("ga", "--threads", hopper.ga, "threads"),
    ("ga", "--family", hopper.ga, "family"),
    ("ga", "--nodes", hopper.ga, "nodes"),
    ("ga", "--window", hopper.ga, "window"),
    ("ga", "--interpolation", hopper.ga, "interpolation"),
    ("ga", "--extension", hopper.ga, "extension"),
    ("ga", "--pulses", hopper.ga, "pulses"),
    ("ga", "--tau-act", hopper.ga, "tau_act"),
    ("ga", "--tau-deact", hopper.ga, "tau_deact"),
    ("ga", "--objective", hopper.ga, "objective"),
    ("ga", "--smoothness", hopper.ga, "smoothness"),
    ("ga", "--nlopt-algorithm", hopper.ga, "nlopt_algorithm"),
    ("ga", "--nlopt-evals", hopper.ga, "nlopt_evals"),
    ("ga", "--pareto-algorithm", hopper.pareto, "algorithm"),
    ("ga", "--pareto-population", hopper.pareto, "population"),
    ("ga", "--pareto-generations", hopper.pareto, "generations"),
    ("ga", "--objective", hopper.Problem, "objective"),
    ("ga", "--family", hopper.Problem, "family"),
    ("ga", "--nodes", hopper.Problem, "nodes"),
    ("sweep", "--controller", hopper.sweep, "controller"),
    ("sweep", "--scan-points", hopper.sweep, "scan_points"),
    ("sweep", "--seed", hopper.sweep, "seed"),
    ("sweep", "--ga-population", hopper.sweep, "ga_population"),
    ("sweep", "--ga-generations", hopper.sweep, "ga_generations"),
    ("sweep", "--ga-islands", hopper.sweep, "ga_islands"),
    ("sweep", "--ga-nodes", hopper.sweep, "ga_nodes"),
    ("sweep", "--ga-nlopt-evals", hopper.sweep, "ga_nlopt_evals"),
    ("continue", "--vary", hopper.continuation, "vary"),
    ("continue", "--max-step", hopper.continuation, "max_step"),
    ("continue", "--seed", hopper.continuation, "seed"),
    ("continue", "--threads", hopper.continuation, "threads"),
    ("compare", "--rank-by", hopper.compare, "rank_by"),
    ("compare", "--seed", hopper.compare, "seed"),
    ("compare", "--lim-iterations", hopper.compare, "lim_iterations"),
]


@pytest.mark.parametrize("command,option,call,keyword", ROWS,
                         ids=["%s %s %s" % (r[0], r[1], r[3]) for r in ROWS])
def test_python_defaults_are_the_clis(command, option, call, keyword):
    cli, py = cli_default(command, option), python_default(call, keyword)
    assert same(cli, py), "hopper %s %s=%s, Python %s=%r" % (command, option, cli, keyword, py)
