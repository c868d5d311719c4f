"""One rule, one message: bad input to basin and return_map is refused by the library's
request (experiments/basin_request.hpp, return_map_request.hpp) for both front ends, so the
CLI exits 2 where Python raises ValueError, with the same words after the field's name
(spelled --y-range by the CLI, y_range by Python)."""

import pytest

import hopper
from conftest import cli_error

HILL = ["--fl", "hill", "--fv", "hill"]


@pytest.mark.parametrize("cli_args,kwargs,cli_field,py_field", [
    (["basin", "--grid", "20x"], dict(call="basin", grid="20x"), "--grid", "grid"),
    (["basin", "--plane", "y", "--grid", "51x51"], dict(call="basin", plane="y", grid="51x51"),
     "--grid", "grid"),
    (["basin", "--grid", "1x50"], dict(call="basin", grid=(1, 50)), "--grid", "grid"),
    (["basin", "--plane", "y", "--grid", "51", "--v-range", "-0.1", "0.1"],
     dict(call="basin", plane="y", grid=51, v_range=(-0.1, 0.1)), "--v-range", "v_range"),
    (["basin", "--plane", "x-y"], dict(call="basin", plane="x-y"), "--plane", "plane"),
    (["returnmap", "--range", "0.5", "1.2"], dict(call="return_map", range=(0.5, 1.2)), "--range",
     "range"),
])
def test_the_cli_and_python_refuse_with_the_same_words(cli_args, kwargs, cli_field, py_field):
    status, stderr = cli_error(*cli_args, *HILL)
    assert status == 2, stderr
    line = [l for l in stderr.splitlines() if l.startswith("[error] ")][0][len("[error] "):]
    assert line.startswith(cli_field + ": "), line
    call = getattr(hopper, kwargs.pop("call"))
    with pytest.raises(ValueError) as e:
        call(hopper.System("hill", "hill"), **kwargs)
    assert str(e.value).startswith(py_field + ": "), e.value
    assert str(e.value)[len(py_field) + 2:] == line[len(cli_field) + 2:]


@pytest.mark.parametrize("cli_args,kwargs", [
    # The CLI's parser refuses these first (its message shows the option's range in --help's
    # words); the class of the error is the same.
    (["basin", "--hops", "0"], dict(call="basin", hops=0)),
    (["returnmap", "--range", "1.2", "1.1"], dict(call="return_map", range=(1.2, 1.1))),
])
def test_what_the_cli_parser_refuses_is_a_value_error(cli_args, kwargs):
    status, _ = cli_error(*cli_args, *HILL)
    assert status == 2
    call = getattr(hopper, kwargs.pop("call"))
    with pytest.raises(ValueError, match=r"^(hops|range): "):
        call(hopper.System("hill", "hill"), **kwargs)


def test_return_map_names_its_grid_points_as_the_cli_does():
    status, stderr = cli_error("returnmap", "--points", "1", *HILL)
    assert status == 2 and "--points" in stderr
    with pytest.raises(ValueError, match=r"^points: must lie in \[2, 1000000\] \(got 1\)$"):
        hopper.return_map(hopper.System("hill", "hill"), points=1)
