"""One table, two adapters: for every command whose options are a request's field table
(hopper._core._REQUEST_TABLES: {Python function: CLI command}), the CLI's options
(`--write-config`, `--help`) and Python's keywords (signature, docstring, stub) expose exactly the fields of that table, with the
same defaults and ranges. A field added to the table must show up in all of them."""

import inspect
import math
import os
import re
import subprocess

import pytest

import hopper
from conftest import CLI, SOURCE_DIR, cli_help

TABLES = hopper._core._REQUEST_TABLES
FUNCTIONS = sorted(TABLES)
# Defaults of a Python function's own (function, field): the CLI's default, which its
# docstring says.
OWN_DEFAULTS = {("verified_lim", "dim"): "1"}
# CLI options no Python function takes: Python chooses the LIM method by function, and
# returns as objects or arrays what the CLI writes as files.
CLI_ONLY = {
    "lim": {"method"},
    "ga": {"pareto", "history", "out"},
    "continue": {"out", "figures", "no-render"},
    "compare": {"out-dir", "no-files"},
    "sweep": {"out", "shard", "resume", "force"},
    "figures": {"no-render", "format", "gnuplot-timeout"},
    "baselines": {"robust", "match-paper", "fronts", "verdict"},  # spellings of --task
}
# Fields Python also takes by position (before the keyword-only ones).
POSITIONAL = {"sweep": {"grid"}, "compare": {"systems"}, "merge": {"files"},
              "figures": {"profiles"}, "baselines": {"task"}, "proof_check": {"certificate"}}


def cli_key(field):
    """The option's key in --write-config: its first spelling ("--iterations,--lim-iterations";
    a positional, without dashes, is its name)."""
    return field["cli"].split(",")[0].lstrip("-")


def cli_keys(field):
    """The CLI options of a field: a dimensions field is --x (all) and --x-dim D."""
    key = cli_key(field)
    return {key, key + "-dim"} if field["type"] == "dimensions" else {key}


def write_config(command):
    """{option: value text or None (not set)} of the command's section of --write-config."""
    out = subprocess.run([CLI, command, "--write-config"], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    section, values = None, {}
    for line in out.splitlines():
        m = re.match(r"^\[(.+)\]$", line)
        if m:
            section = m.group(1)
            continue
        if section != command:
            continue
        m = re.match(r"^# ([a-z0-9-]+)=\s+\(not set", line)
        if m:
            values[m.group(1)] = None
            continue
        m = re.match(r"^([a-z0-9-]+)=(.*)$", line)
        if m:
            values[m.group(1)] = m.group(2).strip('"')
    return values


def python_default(field):
    """The Python default a field's default text stands for."""
    text = field["default"]
    if field["type"] in ("integer", "optional_integer") and text != "":
        return int(text)
    if field["type"] == "real":
        return float(text)
    if field["type"] == "flag":
        return text == "true"
    if field["type"] == "dimensions":
        return False
    if field["type"] == "range" or text == "":
        return None
    return text


def test_every_table_has_fields():
    assert {"basin", "simulate", "analyze", "symmetric", "return_map", "lim", "verified_lim",
            "ga", "pareto", "sweep", "continuation", "compare", "merge", "figures", "baselines",
            "proven_lim", "proof_check"} <= set(TABLES)
    for function in FUNCTIONS:
        fields = hopper._core._request_fields(function)
        # proof_check's one option is its certificate; every other command has more.
        assert len(fields) >= (1 if function == "proof_check" else 2), function
        assert len({f["name"] for f in fields}) == len(fields)


@pytest.mark.parametrize("command", FUNCTIONS)
def test_the_cli_options_are_the_table(command):
    cli = TABLES[command]
    config = write_config(cli)
    helptext = cli_help(cli)
    for f in hopper._core._request_fields(command):
        key = cli_key(f)
        assert key in config, (command, f["cli"])
        default = OWN_DEFAULTS.get((command, f["name"]), f["default"])
        if default != f["default"]:  # said in the docstring
            assert "%s = %s (the CLI's --%s %s)" % (f["name"], f["default"], key, default) in \
                getattr(hopper, command).__doc__
        if f["type"] == "dimensions":
            assert f["default"] == "" and config[key] == "false", (command, key)
            assert config[key + "-dim"] is None, (command, key)
        elif default == "" and f["type"] in ("range", "numbers", "text", "optional_integer",
                                             "optional_real", "texts"):
            assert config[key] is None, (command, key)
        elif f["type"] == "flag" and f["default"] == "true":
            # On by default: the CLI's option is its negation (--no-seeds), not given.
            assert key.startswith("no-") and config[key] == "false", (command, key)
        else:
            assert config[key] == default, (command, key, config[key], default)
        line = next(l for l in helptext.splitlines() if l.strip().startswith(f["cli"] + " "))
        if f["range"] is not None and f["type"] == "integer":
            lo, hi = f["range"]
            assert "[%d, %d]" % (lo, hi) in line, line
    # ... and no option of the command's own is missing from the tables of the functions that
    # are it: the others are the controller's (system, profile, y0), shared by every command
    # unless a table holds them, and the CLI's own files (CLI_ONLY).
    keywords = set().union(*(cli_keys(f) for t in TABLES if TABLES[t] == cli
                             for f in hopper._core._request_fields(t)))
    shared = {"fl", "fv", "param", "params", "activation", "redesign", "y0"} - keywords
    assert keywords.isdisjoint(CLI_ONLY.get(cli, set()))
    assert CLI_ONLY.get(cli, set()) <= set(config)
    assert set(config) - shared == keywords | CLI_ONLY.get(cli, set())


@pytest.mark.parametrize("command", FUNCTIONS)
def test_the_python_keywords_are_the_table(command):
    function = getattr(hopper, command)
    params = inspect.signature(function).parameters
    doc = function.__doc__
    with open(os.path.join(SOURCE_DIR, "python", "hopper", "__init__.pyi")) as f:
        stub = next(l for l in f if l.startswith("def %s(" % command))
    fields = hopper._core._request_fields(command)
    positional = POSITIONAL.get(command, set())
    for f in fields:
        p = params[f["name"]]
        kind = (inspect.Parameter.POSITIONAL_OR_KEYWORD if f["name"] in positional
                else inspect.Parameter.KEYWORD_ONLY)
        assert p.kind == kind, f["name"]
        expected = python_default(f)
        if isinstance(expected, float):
            assert math.isclose(p.default, expected, rel_tol=0, abs_tol=0), f["name"]
        else:
            assert p.default == expected, (f["name"], p.default, expected)
        assert re.search(r"^  %s : " % f["name"], doc, re.M), f["name"]
        assert re.search(r"\b%s: [^=]+ = \.\.\." % f["name"], stub), f["name"]
    table_names = [f["name"] for f in fields]
    own = [n for n in params if n in table_names]
    assert own == table_names  # the table's order


def test_a_field_range_is_refused_alike(hill):
    """The range of a table field is the request's rule: the CLI and Python refuse the same
    value with the same message."""
    field = next(f for f in hopper._core._request_fields("basin") if f["name"] == "hops")
    lo, hi = field["range"]
    with pytest.raises(hopper.InputError, match=r"^hops: must lie in \[1, 100000\] \(got 0\)"):
        hopper.basin(hill, grid=(3, 3), hops=int(lo) - 1)
    p = subprocess.run([CLI, "basin", "--hops", str(int(hi) + 1)], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2 and "--hops" in p.stderr


def test_an_unknown_keyword_is_a_type_error(hill):
    with pytest.raises(TypeError, match="unexpected keyword argument 'gird'"):
        hopper.basin(hill, gird=(3, 3))
