"""hopper.figures writes and returns what `hopper figures --no-render` writes, through the same
request: the same data files byte for byte, the same manifest (provenance aside), the tables
as arrays equal to those files, and the same verdict on bad input."""

import json
import os
import warnings

import numpy as np
import pytest

import hopper
from conftest import cli_error, read_csv, run_cli


def manifest_without_provenance(path):
    with open(path) as f:
        doc = json.load(f)
    doc.pop("provenance")
    return doc


def assert_same_folder(py_dir, cli_dir, data):
    for rel in data + ["data/lim_projection_legend.txt"]:
        with open(os.path.join(py_dir, rel), "rb") as a, open(os.path.join(cli_dir, rel), "rb") as b:
            assert a.read() == b.read(), rel
    assert manifest_without_provenance(os.path.join(py_dir, "manifest.json")) == \
        manifest_without_provenance(os.path.join(cli_dir, "manifest.json"))


@pytest.fixture(scope="module")
def own_profile(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("own") / "sym_hh.json")
    run_cli("symmetric", "--fl", "hill", "--fv", "hill", "--out", path)
    return path


def test_figures_of_an_own_profile_equal_the_cli(tmp_path, own_profile):
    cli_dir, py_dir = str(tmp_path / "cli"), str(tmp_path / "py")
    cli = run_cli("figures", "--activation", own_profile, "--no-render", "--out-dir", cli_dir)
    steps = []
    py = hopper.figures(own_profile, out_dir=py_dir, progress=steps.append)
    assert py["out_dir"] == py_dir
    assert py["manifest"]["data"] == cli["data"] and not py["manifest"]["rendered"]
    assert py["manifest"]["profiles"][0]["file"] == own_profile
    assert_same_folder(py_dir, cli_dir, cli["data"])
    assert steps and all(s["steps"] == steps[0]["steps"] for s in steps)
    # Every table is its CSV, column by column.
    assert sorted(py["tables"]) == sorted(cli["data"])
    for rel, table in py["tables"].items():
        rows = read_csv(os.path.join(cli_dir, rel))
        for column, values in table.items():
            cells = np.array([float(r[column]) if r[column] != "" else np.nan for r in rows])
            np.testing.assert_allclose(values, cells, rtol=1e-9, atol=1e-12, err_msg=rel)
    # The profile beside the a_S of its system: both hop on the same periodic orbit here.
    labels = [(c["controller"], c["label"]) for c in py["controllers"]]
    assert labels == [("own0_sym", "a_S"), ("own0", "sym_hh.json")]
    ys = [c["y_star"] for c in py["controllers"]]
    assert ys[0] == pytest.approx(ys[1], abs=1e-9)


def test_figures_of_the_paper_controllers_equal_the_cli(tmp_path):
    cli_dir, py_dir = str(tmp_path / "cli"), str(tmp_path / "py")
    cli = run_cli("figures", "--no-render", "--out-dir", cli_dir)
    py = hopper.figures(out_dir=py_dir)
    assert_same_folder(py_dir, cli_dir, cli["data"])
    assert {c["system"] for c in py["controllers"]} == {
        "constant-linear", "constant-hill", "linear-linear", "linear-hill", "hill-linear",
        "hill-hill"}
    assert any(rel.startswith("data/pareto_") for rel in py["tables"])


def test_figures_refuse_what_the_cli_refuses(tmp_path, own_profile):
    missing = str(tmp_path / "missing.json")
    status, stderr = cli_error("figures", "--activation", missing, "--no-render", "--out-dir",
                               str(tmp_path / "x"))
    assert status == 2, stderr
    with pytest.raises(ValueError) as e:
        hopper.figures(missing, out_dir=str(tmp_path / "y"))
    # The same words after the field: --activation on the CLI, profiles in Python.
    assert str(e.value).startswith("profiles: cannot open profile file"), str(e.value)
    assert "--activation: " + str(e.value).split(": ", 1)[1] in stderr, (str(e.value), stderr)
    with pytest.raises(ValueError, match="profiles: the figures name each profile by its file"):
        hopper.figures(hopper.load_profile(own_profile))


def test_a_warning_made_an_error_stops_the_figures(tmp_path):
    # Under -W error (or warnings.simplefilter("error")) the CLI's warning of a missing baseline
    # is raised as the UserWarning it is, instead of being dropped.
    empty = str(tmp_path / "empty")
    os.makedirs(empty)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        with pytest.raises(UserWarning, match=r"missing \(run `hopper baselines`\)"):
            hopper.figures(out_dir=str(tmp_path / "figs"), activations_dir=empty,
                           fronts_dir=empty)


def test_without_out_dir_the_figures_write_nothing(tmp_path, own_profile, monkeypatch):
    # A notebook's folder stays as it was: the tables come back, no file is written anywhere
    # (neither in the working folder nor beside the profile), and they are the written ones.
    work = tmp_path / "notebook"
    work.mkdir()
    monkeypatch.chdir(work)
    beside = sorted(os.listdir(os.path.dirname(own_profile)))
    quiet = hopper.figures(own_profile)
    assert os.listdir(work) == []
    assert sorted(os.listdir(os.path.dirname(own_profile))) == beside
    assert quiet["out_dir"] is None and not quiet["manifest"]["rendered"]
    written = hopper.figures(own_profile, out_dir=str(tmp_path / "written"))
    assert quiet["manifest"]["data"] == written["manifest"]["data"]
    assert sorted(quiet["tables"]) == sorted(written["tables"])
    for rel, table in written["tables"].items():
        for column, values in table.items():
            np.testing.assert_array_equal(quiet["tables"][rel][column], values, err_msg=rel)
