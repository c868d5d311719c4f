"""The result types (python/hopper/results.py) are what the functions return: regenerated from
real results they must equal the committed file, every dict-returning function has one, and its
signature and stub name it."""

import inspect
import os
import typing

import hopper
from conftest import CLI, SOURCE_DIR, load_generator, load_make_stubs


def test_the_committed_result_types_are_the_results():
    with open(os.path.join(SOURCE_DIR, "python", "hopper", "results.py")) as f:
        committed = f.read()
    assert committed == load_generator("make_result_types").text(CLI), (
        "python/hopper/results.py is out of date: run PYTHONPATH=build/python /usr/bin/python3 "
        "scripts/generators/make_result_types.py")


def test_every_command_has_a_result_type_and_names_it():
    # Every function of a request table (each command) returns a dict of a known shape.
    assert set(hopper._core._REQUEST_TABLES) <= set(hopper.results.RESULT_TYPES)
    stubs = load_make_stubs().stubs()
    for name, result in hopper.results.RESULT_TYPES.items():
        assert inspect.signature(getattr(hopper, name)).return_annotation is result, name
        head = next(line for line in stubs.splitlines() if line.startswith("def %s(" % name))
        assert head.endswith("-> %s:" % result.__name__), head
    assert "Dict[str, Any]:" not in "\n".join(
        line for line in stubs.splitlines() if line.startswith("def "))


def test_a_result_has_its_required_keys_with_their_types(hill, hill_design):
    # A call the generator did not sample (another system, other options): the required keys
    # are there, and each value has the declared type.
    r = hopper.basin(hopper.System("constant", "linear"), grid="3x4", plane="y-ydot")
    hints = typing.get_type_hints(hopper.results.BasinResult)
    assert hopper.results.BasinResult.__required_keys__ <= set(r)
    assert set(r) <= set(hints)
    for key, value in r.items():
        declared = typing.get_origin(hints[key]) or hints[key]
        assert isinstance(value, declared), (key, type(value), hints[key])
    # The two modes of simulate keep the run's status a str beside each hop's.
    apex = hopper.simulate(hill, hill_design["profile"], hops=3, apex_only=True)
    assert apex["status"] == "apex" and list(apex["hop_status"]) == ["apex"] * 3
