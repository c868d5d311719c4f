"""Profiles travel between Python and the CLI: what Python saves the CLI loads and analyses
identically, and the reverse."""

import json

import numpy as np
import pytest

import hopper
from conftest import assert_same, baseline, run_cli


def test_a_profile_saved_from_python_loads_in_the_cli(tmp_path, hill, hill_design):
    path = tmp_path / "sym.json"
    hill_design["profile"].save(str(path))
    doc = json.loads(path.read_text())
    assert doc["format"] == "hopper-profile" and doc["activation"]["kind"] == "symmetric"
    assert doc["system"] == hill.to_dict()
    assert doc["orbit"]["y_max"] == hill_design["y_max"]
    cli = run_cli("analyze", "--activation", path)
    py = hopper.analyze(None, hopper.load_profile(path))
    assert_same(py, cli, skip=("multipliers",))
    # The in-memory profile gives the same orbit (its search starts at the design height).
    assert hopper.analyze(hill, hill_design["profile"])["floquet"] == pytest.approx(
        cli["floquet"], abs=1e-9)


def test_a_profile_saved_by_the_cli_loads_in_python(tmp_path):
    path = tmp_path / "cli_sym.json"
    run_cli("symmetric", "--fl", "linear", "--fv", "linear", "--out", path)
    p = hopper.load_profile(path)
    assert p.kind == "symmetric" and p.system == hopper.System("linear", "linear")
    assert p.orbit is not None and p.start_height == p.orbit["y_max"]
    assert_same(hopper.analyze(None, p), run_cli("analyze", "--activation", path),
                skip=("multipliers",))


def test_arrays_saved_from_python_analyse_alike_in_the_cli(tmp_path):
    # A hand-made burst: low, one activation burst in stance, low again.
    t = np.array([0.0, 0.15, 0.2, 0.3, 0.35, 0.5])
    a = np.array([0.05, 0.05, 0.9, 0.9, 0.05, 0.05])
    base = hopper.load_profile(baseline("constant-linear"))
    s = hopper.System("constant", "linear")
    tab = hopper.tabulated(t, a, interpolation="pchip")
    path = tmp_path / "tab.json"
    hopper.save_profile(tab, str(path), s)
    assert hopper.load_profile(path).to_dict()["points"]["a"] == list(a)
    # Analyse the baseline (certain to hop) through a tabulated copy of its own curve.
    tt = np.linspace(0, 0.5, 401)
    copy = hopper.tabulated(tt, base(tt))
    copy_path = tmp_path / "copy.json"
    copy.save(copy_path, system=s)
    py = hopper.analyze(s, copy, y0=base.start_height)
    cli = run_cli("analyze", "--activation", copy_path, "--y0", repr(base.start_height))
    assert_same(py, cli, skip=("multipliers", "controller"))


def test_csv_profiles_load_on_the_given_system(tmp_path):
    base = hopper.load_profile(baseline("hill-linear"))
    tt = np.linspace(0, 0.5, 201)
    path = tmp_path / "a.csv"
    with open(path, "w") as f:
        f.write("t_s,a\n")
        for x, y in zip(tt, base(tt)):
            f.write("%r,%r\n" % (float(x), float(y)))
    p = hopper.load_profile(str(path))
    assert p.kind == "tabulated" and p.system is None
    with pytest.raises(ValueError, match="records no system"):
        hopper.analyze(None, p)
    s = hopper.System("hill", "linear")
    py = hopper.analyze(s, p, y0=base.start_height)
    cli = run_cli("analyze", "--fl", "hill", "--fv", "linear", "--activation", path, "--y0",
                  repr(base.start_height))
    assert_same(py, cli, skip=("multipliers",))


def test_ga_champion_round_trips(tmp_path):
    s = hopper.System("linear", "linear")
    r = hopper.ga(s, seed=3, population=8, generations=2, islands=1, nlopt_evals=0)
    path = tmp_path / "champ.json"
    r["profile"].save(path)
    doc = json.loads(path.read_text())
    assert doc["provenance"]["seed"] == 3 and doc["activation"]["kind"] == "nodal"
    assert_same(hopper.analyze(None, hopper.load_profile(path)),
                run_cli("analyze", "--activation", path), skip=("multipliers",))


def test_document_is_what_save_writes(tmp_path, hill_design):
    p = hill_design["profile"]
    path = tmp_path / "d.json"
    p.save(path)
    on_disk = json.loads(path.read_text())
    doc = p.document()
    for d in (doc, on_disk):
        d["provenance"].pop("written_utc")
    assert doc == on_disk
