"""Every result says what produced it, as every file and --json document of the CLI does: the
library's provenance block (tool, version, commit, written_utc) with the call and all of its
arguments, defaults included, enough to replay the call; and every call has a real
inspect.signature, the one its docstring shows (docs/python.md, "Provenance")."""

import ast
import datetime
import inspect
import json
import subprocess

import hopper
from conftest import CLI, signature_parameters

FUNCTIONS = [n for n in hopper.__all__
             if callable(getattr(hopper, n)) and not isinstance(getattr(hopper, n), type)]


def system_of(s):
    """The System a record describes (only the parameters it changes: w alone would warn)."""
    default = hopper.System(s["fl"], s["fv"]).to_dict()["parameters"]
    changed = {k: v for k, v in s["parameters"].items() if v != default[k]}
    return hopper.System(s["fl"], s["fv"], **changed)


def test_a_result_records_the_library_the_call_and_every_argument():
    s = hopper.System("hill", "hill", Fmax=2400)
    r = hopper.lim(s, dim=1, seed=7)
    p = r["provenance"]
    assert p["tool"] == "hopper"
    assert p["version"] == hopper.__version__ and p["commit"] == hopper.__commit__
    datetime.datetime.strptime(p["written_utc"], "%Y-%m-%dT%H:%M:%SZ")
    assert p["call"] == "hopper.lim"
    a = p["arguments"]
    assert a["seed"] == 7 and a["dim"] == 1
    assert a["system"] == s.to_dict() and a["system"]["parameters"]["Fmax"] == 2400
    # The defaults the call used are recorded too, as the CLI's "options" records them.
    assert a["cells"] == 701 and a["scheme"] == "bisection" and a["profile"] is None
    assert a["progress"] is None
    json.dumps(p)  # JSON-ready, as the CLI's


def test_the_record_replays_the_call():
    # A random process (DynIn's random scheme): its record alone reproduces the number.
    first = hopper.lim(hopper.System("hill", "linear"), dim=2, seed=11, iterations=40,
                       scheme="random")
    args = dict(first["provenance"]["arguments"])
    system = system_of(args.pop("system"))
    again = hopper.lim(system, **args)
    assert again["LIM2"] == first["LIM2"]
    assert again["provenance"]["arguments"] == first["provenance"]["arguments"]


def test_the_library_block_is_the_clis():
    py = hopper.symmetric(hopper.System("linear", "linear"))["provenance"]
    out = subprocess.run([CLI, "--json", "-q", "symmetric", "--fl", "linear", "--fv", "linear"],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    cli = json.loads(out)["provenance"]
    assert py["call"] == "hopper.symmetric" and " symmetric " in cli["command"]
    for key in ("tool", "version", "commit"):
        assert py[key] == cli[key], key


def test_every_call_has_the_signature_its_docstring_shows():
    for name in FUNCTIONS:
        sig = inspect.signature(getattr(hopper, name))
        documented = signature_parameters(getattr(hopper, name))
        assert [p for p in sig.parameters] == [p for p, _ in documented], name
        for (param, default_text) in documented:
            default = sig.parameters[param].default
            if default_text is None:
                assert default is inspect.Parameter.empty, (name, param)
            else:
                assert default == ast.literal_eval(default_text), (name, param)


def test_the_alias_is_the_call_it_names():
    assert hopper.continue_ is hopper.continuation
    assert hopper.continuation.__name__ == "continuation"


def test_a_bad_argument_is_still_the_librarys_error():
    try:
        hopper.lim(hopper.System("hill", "hill"), dim=7)
    except hopper.InputError as e:
        assert "dim" in str(e)
    else:
        raise AssertionError("dim=7 was accepted")
