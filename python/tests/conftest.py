"""Shared fixtures of the Python tests (run by ctest with PYTHONPATH=build/python, HOPPER_CLI
and HOPPER_SOURCE_DIR set; see python/CMakeLists.txt)."""

import csv
import functools
import importlib.util
import json
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("HOPPER_SOURCE_DIR", os.path.abspath(os.path.join(HERE, "..", "..")))
BUILD_DIR = os.environ.get("HOPPER_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
CLI = os.environ.get("HOPPER_CLI", os.path.join(BUILD_DIR, "hopper"))

if os.path.join(BUILD_DIR, "python") not in sys.path and "PYTHONPATH" not in os.environ:
    sys.path.insert(0, os.path.join(BUILD_DIR, "python"))

import hopper  # noqa: E402


def baseline(system):
    """Path of the committed asymmetric baseline a_H of a system ("hill-hill")."""
    return os.path.join(SOURCE_DIR, "results", "activations", "asym_%s.json" % system)


def read_csv(path):
    """A CSV of hopper: the "# units:" line first, then the header and the records."""
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


@functools.lru_cache(maxsize=None)
def cli_help(command):
    """The text of `hopper command --help` (read once per command)."""
    return subprocess.run([CLI, command, "--help"], capture_output=True, text=True,
                          timeout=60).stdout


def load_generator(name):
    """scripts/generators/<name>.py as a module."""
    path = os.path.join(SOURCE_DIR, "scripts", "generators", name + ".py")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load_make_stubs():
    """scripts/generators/make_stubs.py as a module (its signature parser, split_top, and stubs())."""
    return load_generator("make_stubs")


def signature_parameters(obj):
    """[(parameter, default text or None)] of a function or class of the built module, read
    from its pybind11 signature (self, * and / left out; **kwargs as "kwargs")."""
    doc = (obj.__init__ if isinstance(obj, type) else obj).__doc__
    first = doc.strip().splitlines()[0]
    inside = first[first.index("(") + 1:first.rindex(") ->")]
    params = []
    for a in load_make_stubs().split_top(inside):
        head, _, default = a.partition(" = ")
        arg = head.partition(": ")[0]
        if arg not in ("self", "*", "/"):
            params.append((arg.lstrip("*"), default or None))
    return params


class CliError(Exception):
    def __init__(self, status, stderr):
        super().__init__("exit %d: %s" % (status, stderr))
        self.status = status
        self.stderr = stderr


def run_cli(*args, json_output=True):
    """Runs the hopper CLI; returns its --json object (or stdout). Raises CliError. The
    object's "provenance" (the CLI's record of its own invocation: version, commit, command
    line, options) is checked and removed: a Python result records its call instead
    (test_provenance.py)."""
    cmd = [CLI] + (["--json"] if json_output else []) + ["-q"] + [str(a) for a in args]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise CliError(p.returncode, p.stderr)
    if not json_output:
        return p.stdout
    doc = json.loads(p.stdout)
    prov = doc.pop("provenance")
    assert prov["tool"] == "hopper" and prov["command"].startswith("hopper"), prov
    return doc


def cli_error(*args):
    """Runs the CLI expecting a failure; returns (exit status, stderr)."""
    p = subprocess.run([CLI, "-q"] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=600)
    assert p.returncode != 0, "expected the CLI to fail: %s" % (args,)
    return p.returncode, p.stderr.strip()


def assert_same(py, cli, tol=1e-12, path="", skip=()):
    """Every key of the CLI's JSON is in the Python result with an equal value (numbers to
    `tol`, relative for large ones); keys in `skip` are left out."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), path
        missing = [k for k in cli if k not in py and k not in skip]
        assert not missing, "%s: keys missing in Python: %s" % (path, missing)
        for k, v in cli.items():
            if k not in skip:
                assert_same(py[k], v, tol, path + "." + k)
    elif isinstance(cli, list):
        py = list(py)
        assert len(py) == len(cli), path
        for i, (a, b) in enumerate(zip(py, cli)):
            assert_same(a, b, tol, "%s[%d]" % (path, i))
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert py == cli, "%s: %r != %r" % (path, py, cli)
    else:
        a, b = float(py), float(cli)
        assert math.isclose(a, b, rel_tol=tol, abs_tol=tol), "%s: %r != %r" % (path, a, b)


@pytest.fixture(scope="session")
def hill():
    return hopper.System("hill", "hill")


@pytest.fixture(scope="session")
def hill_design(hill):
    return hopper.symmetric(hill)
