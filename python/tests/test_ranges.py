"""One set of ranges for both front ends (docs/robustness.md): for each numeric option the
range the CLI shows in --help (its CLI11 check) is the range the Python argument accepts;
just outside either end Python raises ValueError before any work, as the CLI exits 2."""

import re

import pytest

import hopper
from conftest import SOURCE_DIR, cli_help

S = hopper.System("hill", "hill")
P = hopper.constant(0.5)

# (command, CLI option, Python call taking the value)
ROWS = [
    ("simulate", "--dt", lambda v: hopper.simulate(S, P, dt=v)),
    ("simulate", "--max-stance-time", lambda v: hopper.simulate(S, P, max_stance_time=v)),
    ("simulate", "--y0", lambda v: hopper.simulate(S, P, y0=v)),
    ("analyze", "--y0", lambda v: hopper.analyze(S, P, y0=v)),
    ("returnmap", "--points", lambda v: hopper.return_map(S, P, points=v)),
    ("returnmap", "--range", lambda v: hopper.return_map(S, P, range=(v, 1.2))),
    ("lim", "--dim", lambda v: hopper.lim(S, P, dim=v)),
    ("lim", "--iterations", lambda v: hopper.lim(S, P, iterations=v)),
    ("lim", "--cells", lambda v: hopper.lim(S, P, cells=v)),
    ("lim", "--seed", lambda v: hopper.lim(S, P, seed=v)),
    ("basin", "--threads", lambda v: hopper.basin(S, P, threads=v)),
    ("basin", "--hops", lambda v: hopper.basin(S, P, hops=v)),
    ("ga", "--population", lambda v: hopper.ga(S, population=v)),
    ("ga", "--generations", lambda v: hopper.ga(S, generations=v)),
    ("ga", "--islands", lambda v: hopper.ga(S, islands=v)),
    ("ga", "--threads", lambda v: hopper.ga(S, threads=v)),
    ("ga", "--nodes", lambda v: hopper.ga(S, nodes=v)),
    ("ga", "--window", lambda v: hopper.ga(S, window=v)),
    ("ga", "--nlopt-evals", lambda v: hopper.ga(S, nlopt_evals=v)),
    ("ga", "--seed", lambda v: hopper.ga(S, seed=v)),
    ("compare", "--threads", lambda v: hopper.compare("constant-linear", lim=False, threads=v)),
    ("sweep", "--threads", lambda v: hopper.sweep(S, "Fmax=2400:2600:2", threads=v)),
    ("continue", "--threads", lambda v: hopper.continuation(S, vary="Fmax", from_=2400, to=2600,
                                                            threads=v)),
]

def help_range(command, option):
    """(kind, lo, hi, open_low) of `option` as `hopper command --help` shows it."""
    line = next(l for l in cli_help(command).splitlines() if re.search(r"\s%s\b" % option, l))
    m = re.search(r"(INT|FLOAT)[^:]*:\s*([\[(])([^,\]]+), ([^\]]+)\]", line)
    assert m, "no range in --help for %s %s: %r" % (command, option, line)
    kind, bracket, lo, hi = m.groups()
    return kind, float(lo), float(hi), bracket == "("


@pytest.mark.parametrize("command,option,call", ROWS, ids=["%s %s" % r[:2] for r in ROWS])
def test_python_refuses_what_the_cli_refuses(command, option, call):
    kind, lo, hi, open_low = help_range(command, option)
    if kind == "INT":
        outside = [int(lo) - 1, int(hi) + 1]
    else:
        outside = [lo if open_low else lo - max(abs(lo), 1) * 1e-3, hi + max(abs(hi), 1) * 1e-3]
    for value in outside:
        with pytest.raises(ValueError):
            call(value)


def test_the_table_names_every_option():
    with open(SOURCE_DIR + "/docs/robustness.md") as f:
        text = f.read()
    table = text[text.index("| what | CLI option | Python argument | range |"):]
    table = table[:table.index("\n\n")]
    for command, option, _ in ROWS:
        assert option in table or option.lstrip("-") in table, option
