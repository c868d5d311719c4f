"""Bad input raises ValueError with the CLI's message, a computation that cannot deliver
raises RuntimeError; nothing crashes or aborts the interpreter."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import hopper
from conftest import BUILD_DIR, cli_error


def cli_message(*args):
    """The CLI's message for bad input (exit 2), without "[error] " and the name of the
    option it concerns ("--param: ..."), which Python arguments do not have."""
    status, err = cli_error(*args)
    assert status == 2, err
    err = err.replace("[error] ", "")
    for flag in ("--param: ", "--activation: "):
        err = err.replace(flag, "")
    return err


def test_unknown_relations_and_parameters_say_what_the_cli_says():
    for kwargs, args in [(dict(fl="foo"), ["--fl", "foo"]),
                         (dict(fv="bar"), ["--fv", "bar"]),
                         (dict(nope=1), ["--param", "nope=1"]),
                         (dict(m=-1), ["--param", "m=-1"]),
                         (dict(m=0), ["--param", "m=0"]),
                         (dict(vmax=3.5), ["--param", "vmax=3.5"]),
                         (dict(m=1e-300), ["--param", "m=1e-300"]),
                         (dict(Fmax=1e308), ["--param", "Fmax=1e308"]),
                         (dict(Fmax=math.nan), ["--param", "Fmax=nan"])]:
        with pytest.raises(ValueError) as e:
            hopper.System(**kwargs)
        message = str(e.value)
        assert message, kwargs
        if "nan" not in args[-1]:  # the CLI refuses "nan" already as text
            assert message == cli_message("symmetric", *args), kwargs
    with pytest.raises(ValueError, match="unknown force-length relation 'foo'"):
        hopper.System("foo", "hill")
    with pytest.raises(ValueError, match=r"parameter m must be positive \(got -1\)"):
        hopper.System("hill", "hill", m=-1)
    with pytest.raises(ValueError, match="must be a number"):
        hopper.System(m="heavy")


def test_errors_are_catchable_as_hopper_errors():
    assert issubclass(hopper.InputError, ValueError)
    assert issubclass(hopper.ComputationError, RuntimeError)
    with pytest.raises(hopper.InputError):
        hopper.System("hill", "sticky")


@pytest.mark.parametrize("t,a,message", [
    ([0.0, 0.1, 0.2], [0.0, 1.5, 0.2], r"value 1.5 at point 1 is outside \[0, 1\]"),
    ([0.0, 0.1, 0.2], [0.0, -0.1, 0.2], r"outside \[0, 1\]"),
    ([0.0, 0.2, 0.1], [0.1, 0.2, 0.3], "times must increase by at least"),
    ([0.0, 0.0], [0.1, 0.2], "times must increase by at least"),
    ([0.0, math.nan], [0.1, 0.2], "not finite"),
    ([0.0, 0.1, 0.2], [0.1, 0.2], "as many times as values"),
    ([0.0], [0.1], "at least two points"),
    ([[0.0, 0.1]], [[0.1, 0.2]], "1-D"),
    ("abc", [0.1, 0.2], "1-D sequence of numbers"),
])
def test_bad_profile_arrays(t, a, message):
    with pytest.raises(ValueError, match=message):
        hopper.tabulated(np.array(t) if not isinstance(t, str) else t, a)


def test_csv_with_the_same_problem_gives_the_cli_message(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t_s,a\n0,0.1\n0.1,1.5\n")
    with pytest.raises(ValueError) as e:
        hopper.load_profile(str(path))
    assert str(e.value) == cli_message("analyze", "--activation", path)
    assert "outside [0, 1]" in str(e.value)


def test_bad_files(tmp_path):
    missing = str(tmp_path / "missing.json")
    with pytest.raises(ValueError) as e:
        hopper.load_profile(missing)
    assert str(e.value) == cli_message("analyze", "--activation", missing)
    broken = tmp_path / "broken.json"
    broken.write_text("{ not json")
    with pytest.raises(ValueError, match="broken.json"):
        hopper.load_profile(broken)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"format": "something else"}))
    with pytest.raises(ValueError, match="not a hopper profile"):
        hopper.load_profile(other)
    with pytest.raises(ValueError):
        hopper.System("hill", "hill", config=str(tmp_path / "nope.json"))
    with pytest.raises(ValueError, match="cannot write"):
        hopper.constant(0.5).save(str(tmp_path / "no" / "such" / "dir.json"),
                                  hopper.System())
    with pytest.raises(ValueError, match="records no system"):
        hopper.constant(0.5).save(str(tmp_path / "x.json"))


def test_bad_options(hill):
    p = hopper.constant(0.5)
    cases = [
        lambda: hopper.simulate(hill, p, hops=0),
        lambda: hopper.simulate(hill, p, dt=0),
        lambda: hopper.simulate(hill, p, start=(1.0, 0.0)),
        lambda: hopper.simulate(hill, p, start=(-1.0, 0.0, 0.0)),
        lambda: hopper.return_map(hill, p, points=1),
        lambda: hopper.return_map(hill, p, range=(0.5, 1.2)),
        lambda: hopper.return_map(hill, p, range=(1.2, 1.1)),
        lambda: hopper.lim(hill, p, dim=4),
        lambda: hopper.lim(hill, p, iterations=0),
        lambda: hopper.lim(hill, p, seed=-1),
        lambda: hopper.lim(hill, p, scheme="clever"),
        lambda: hopper.lim(hill, p, progress=3),
        lambda: hopper.basin(hill, p, plane="x-y"),
        lambda: hopper.basin(hill, p, grid="abc"),
        lambda: hopper.basin(hill, p, grid=0),
        lambda: hopper.basin(hill, p, plane="y", grid=(10, 10)),
        lambda: hopper.basin(hill, p, v_range=(1, -1)),
        lambda: hopper.ga(hill, population=1),
        lambda: hopper.ga(hill, objective="speed"),
        lambda: hopper.ga(hill, objective="weighted"),
        lambda: hopper.ga(hill, weights={"P_H": 1}),
        lambda: hopper.ga(hill, interpolation="cubic"),
        lambda: hopper.analyze("hill", p),
        lambda: hopper.analyze(None, p),
        lambda: hopper.analyze(hill, 42),
        lambda: hopper.symmetric(hill, y0=0.5),
    ]
    for i, f in enumerate(cases):
        with pytest.raises(ValueError) as e:
            f()
        assert str(e.value), i


def test_too_long_trajectories_are_refused_not_swapped(hill):
    with pytest.raises(ValueError, match="above the limit of 1e\\+07"):
        hopper.simulate(hill, hops=30000, dt=1e-3)  # 1.5e7 samples


def test_computations_that_cannot_deliver_raise_runtime_error():
    weak = hopper.System("hill", "hill", Fmax=300)  # cannot stop the fall
    with pytest.raises(RuntimeError) as e:
        hopper.symmetric(weak)
    status, err = cli_error("symmetric", "--fl", "hill", "--fv", "hill", "--param", "Fmax=300")
    assert status == 1 and str(e.value) in err
    with pytest.raises(RuntimeError, match="no periodic orbit"):
        hopper.analyze(hopper.System(), hopper.constant(0.0))
    with pytest.raises(RuntimeError):
        hopper.lim(hopper.System(), hopper.constant(0.0))


def test_a_failing_progress_callback_propagates(hill, hill_design):
    def boom(_):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        hopper.lim(hill, hill_design["profile"], iterations=20, progress=boom)


def test_bad_input_in_a_fresh_interpreter_exits_cleanly():
    # No abort and no crash: the interpreter reports the ValueError and exits with status 1.
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"))
    code = "import hopper; hopper.tabulated([0, 0.2, 0.1], [0, 2, 0])"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       timeout=120)
    assert p.returncode == 1
    assert "hopper.InputError: tabulated profile: value 2 at point 1 is outside [0, 1]" in p.stderr
