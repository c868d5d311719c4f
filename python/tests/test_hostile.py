"""Hostile arguments (issue 18): Python checks what the CLI checks, before any work, and
raises ValueError at once instead of running for ever or returning NaN arrays."""

import math

import numpy as np
import pytest

import hopper


BOMBS = [
    dict(start=(1e300, 0, 0)),
    dict(start=(1.1, 0, 1e300)),
    dict(start=(1.1, 1e200, 0)),
    dict(start=(1.1, math.nan, 0)),
    dict(start=(math.inf, 0, 0)),
    dict(start=(1.1, 0, -math.inf)),
    dict(start=(1.1, 500, 0)),
    dict(start=(102, 0, 0)),
    dict(dt=1e-300),
    dict(dt=math.nan),
    dict(dt=0.5),
    dict(hops=100000, dt=1e-6),
    dict(hops=100001),
    dict(max_stance_time=1e300),
    dict(max_stance_time=math.inf),
    dict(y0=1e300),
    dict(y0=math.nan),
]


@pytest.mark.parametrize("kwargs", BOMBS, ids=[repr(b) for b in BOMBS])
def test_simulate_bombs_raise_value_error(hill, hill_design, kwargs):
    with pytest.raises(ValueError):
        hopper.simulate(hill, hill_design["profile"], **kwargs)


def test_simulate_start_limits_match_the_cli(hill, hill_design):
    with pytest.raises(ValueError, match=r"ydot must lie in \[-100, 100\] m/s \(got 500\)"):
        hopper.simulate(hill, hill_design["profile"], start=(1.1, 500, 0))
    with pytest.raises(ValueError, match=r"y must lie in \(0, l0 \+ 100 m\] \(got 102\)"):
        hopper.simulate(hill, hill_design["profile"], start=(102, 0, 0))
    with pytest.raises(ValueError, match="not finite"):
        hopper.simulate(hill, hill_design["profile"], start=(1.1, math.nan, 0))
    # Inside the ranges it runs and returns finite arrays.
    r = hopper.simulate(hill, hill_design["profile"], start=(1.1, 0.5, 0.1), hops=2)
    assert np.all(np.isfinite(r["y"])) and np.all(np.isfinite(r["force"]))


@pytest.mark.parametrize("v_range", [(-math.inf, 1), (0, math.nan), (-1e300, 1), (0, 1e4)])
def test_basin_ranges_are_finite_and_bounded(hill, hill_design, v_range):
    with pytest.raises(ValueError, match="within|not finite"):
        hopper.basin(hill, hill_design["profile"], grid=(5, 5), v_range=v_range)
    with pytest.raises(ValueError, match="within|not finite"):
        hopper.basin(hill, hill_design["profile"], grid=(5, 5), y_range=v_range)


def test_ranges_of_the_other_calls(hill, hill_design):
    p = hill_design["profile"]
    cases = [
        (lambda: hopper.analyze(hill, p, y0=1e300), "y0 must be a finite number in"),
        (lambda: hopper.analyze(hill, p, y0=200), r"y0 must lie in \(l0, l0 \+ 100 m\]"),
        (lambda: hopper.return_map(hill, p, range=(1.01, 1e308)), r"range: must be \(lo, hi\)"),
        (lambda: hopper.return_map(hill, p, range=(math.nan, 1.2)), "range: .*finite"),
        (lambda: hopper.tabulated(np.linspace(0, 1, 2000000), np.full(2000000, 0.5)),
         "at most 1e[+]06 points"),
        (lambda: hopper.nodal(np.full(1001, 0.5)), "2 to 1000 nodes"),
        (lambda: hopper.nodal(np.full(12, 0.5), window=1e308), "window must be a finite number"),
        (lambda: hopper.nodal([0.5, math.nan, 0.5]), "not finite"),
        (lambda: hopper.ga(hill, start=[math.nan] * 12, generations=1), "not finite"),
        (lambda: hopper.lim(hill, p, seed=2**32), r"seed: must lie in \[0, 4294967295\]"),
        (lambda: hopper.lim(hill, p, seed=2**64), r"seed: must lie in \[0, 4294967295\]"),
    ]
    for f, message in cases:
        with pytest.raises(ValueError, match=message):
            f()


@pytest.mark.parametrize("cls,state,message", [
    (hopper.Profile, "not json", r"pickled state of a hopper\.Profile is not valid JSON"),
    (hopper.Profile, "[" * 100000, r"nested deeper than 64 levels"),
    (hopper.Profile, "{}", r"Profile state must be a JSON object with an \"activation\""),
    (hopper.Profile, '{"activation": {"kind": "constant", "a": 0.5}, "label": 5}',
     r"Profile state\.label must be a string"),
    (hopper.System, "{", r"pickled state of a hopper\.System is not valid JSON"),
], ids=["not_json", "deep", "no_activation", "label_not_a_string", "system_not_json"])
def test_unpickling_a_bad_state_is_a_value_error(cls, state, message):
    # What pickle.loads calls with the bytes it read (issue 34, item 20).
    obj = cls.__new__(cls)
    with pytest.raises(ValueError, match=message):
        obj.__setstate__(state)
