"""hopper.sweep, hopper.continuation and hopper.compare compute what `hopper sweep`,
`hopper continue` and `hopper compare` compute: the same rows and numbers (to the CSV's 15
printed digits, the JSON's to 1e-12), the same sweep fingerprint, and the same verdict on bad
input (CLI exit 2 <=> ValueError)."""

import json
import os

import numpy as np
import pytest

import hopper
from conftest import assert_same, cli_error, read_csv, run_cli

SYSTEM = ["--fl", "constant", "--fv", "linear"]
GRID = "Fmax=2000:3000:5"


@pytest.fixture(scope="module")
def constant_linear():
    return hopper.System("constant", "linear")


def assert_table_matches_csv(table, rows, columns):
    """Every CSV column of `columns` equals the array of the same name (empty cells: NaN), row
    by row (status: the same words)."""
    n = len(rows)
    assert n > 0
    for key in columns:
        if key == "status":
            assert list(table[key]) == [r[key] for r in rows]
            continue
        cli = np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])
        py = np.asarray(table[key], dtype=float)
        assert py.shape == (n,), key
        assert np.array_equal(np.isnan(py), np.isnan(cli)), key
        ok = ~np.isnan(cli)
        np.testing.assert_allclose(py[ok], cli[ok], rtol=1e-13, atol=1e-13, err_msg=key)


def run_cli_sweep(tmp_path, name, *args):
    out = str(tmp_path / (name + ".csv"))
    manifest = run_cli("sweep", *args, "--out", out)
    return read_csv(out), manifest


def test_sweep_of_a_s_matches_the_cli_row_for_row(tmp_path, constant_linear):
    rows, manifest = run_cli_sweep(tmp_path, "sym", *SYSTEM, "--grid", GRID)
    py = hopper.sweep(constant_linear, GRID, threads=2)
    assert py["sweep"] == manifest["sweep"]  # the same configuration, fingerprinted
    assert py["rows"] == manifest["rows"] == len(rows)
    assert py["points"] == 5 and py["points_without_orbit"] == manifest["points_without_orbit"]
    t = py["table"]
    # The columns are the CSV's header, in its order, and the table's keys in that order.
    assert py["columns"] == list(rows[0].keys()) == list(t.keys())
    assert_table_matches_csv(t, rows, py["columns"])
    assert list(t["point"]) == [int(r["point"]) for r in rows]
    assert list(t["stable"]) == [r["stable"] == "1" for r in rows]
    assert list(t["status"]) == [r["status"] for r in rows]
    # Two fixed points at Fmax = 2000 (an unstable one below the stable one): both rows.
    assert list(t["fixed_point"][:2]) == [0, 1] and t["stable"][1] and not t["stable"][0]


def test_sweep_with_lim_and_a_grid_as_dict(tmp_path, constant_linear):
    rows, _ = run_cli_sweep(tmp_path, "lim", *SYSTEM, "--grid", "Fmax=2400:2600:3", "--lim-dim",
                            "1", "--lim-iterations", "40", "--seed", "7")
    py = hopper.sweep(constant_linear, {"Fmax": (2400, 2600, 3)}, lim=[1], lim_iterations=40,
                      seed=7)
    assert "LIM1" in py["columns"] and "LIM1_verified" in py["columns"]
    assert np.count_nonzero(~np.isnan(py["table"]["LIM1"])) >= 3  # every stable orbit has one
    assert_table_matches_csv(py["table"], rows, py["columns"])


@pytest.mark.parametrize("redesign", [False, True])
def test_sweep_of_a_symmetric_profile_on_another_system(tmp_path, redesign):
    # The profile is designed on constant-linear and swept on hill-linear: frozen signal or a_S
    # rebuilt at every point, as the CLI reads --activation with --fl and --redesign.
    profile = str(tmp_path / "sym.json")
    run_cli("symmetric", *SYSTEM, "--out", profile)
    extra = ["--redesign"] if redesign else []
    rows, _ = run_cli_sweep(tmp_path, "prof", "--fl", "hill", "--fv", "linear", "--activation",
                            profile, "--grid", "Fmax=2300:2700:3", *extra)
    py = hopper.sweep(hopper.System("hill", "linear"), "Fmax=2300:2700:3", profile=profile,
                      redesign=redesign)
    assert_table_matches_csv(py["table"], rows, py["columns"])
    assert py["options"]["reading"] == ("redesign" if redesign else "frozen")


@pytest.mark.parametrize("kwargs,cli_args", [
    (dict(y0=500), ["--y0", "500"]),
    (dict(range=(0.5, 1.2)), ["--range", "0.5", "1.2"]),
    (dict(grid="Fmax=3000:2000:5"), ["--grid", "Fmax=3000:2000:5"]),
    (dict(grid="nope=1:2:3"), ["--grid", "nope=1:2:3"]),
    (dict(controller="profile"), ["--controller", "profile"]),
    (dict(redesign=True), ["--redesign"]),
])
def test_sweep_refuses_what_the_cli_refuses(tmp_path, constant_linear, kwargs, cli_args):
    grid = kwargs.pop("grid", GRID)
    status, stderr = cli_error("sweep", *SYSTEM, "--out", str(tmp_path / "x.csv"),
                               *(["--grid", GRID] if "--grid" not in cli_args else []), *cli_args)
    assert status == 2, stderr
    with pytest.raises(ValueError) as e:
        hopper.sweep(constant_linear, grid, **kwargs)
    # The same rule says it: the message after the option's name is the library's.
    cli_text = stderr.split("[error] ")[-1].splitlines()[0]
    assert str(e.value).split(": ", 1)[-1].split(" (expected")[0][:30] in cli_text, (e.value,
                                                                                     cli_text)


def test_continuation_matches_the_cli(tmp_path, constant_linear):
    out = str(tmp_path / "branch.csv")
    cli = run_cli("continue", *SYSTEM, "--vary", "Fmax", "--from", "2300", "--to", "2600",
                  "--out", out)
    py = hopper.continuation(constant_linear, vary="Fmax", from_=2300, to=2600)
    assert_same(py, cli, skip=("out",))
    assert [b["type"] for b in py["bifurcations"]] == ["fold"]  # the fold at Fmax ~ 2577 N
    rows = read_csv(out)
    assert_table_matches_csv(py["table"], rows, ["Fmax", "y_star", "floquet", "period"])
    assert list(py["table"]["branch"]) == [int(r["branch"]) for r in rows]
    assert list(py["table"]["stable"]) == [r["stable"] == "1" for r in rows]
    # The branch turns at the fold: the largest Fmax on it is the located fold (to its bracket).
    fold = py["bifurcations"][0]["Fmax"]
    assert max(py["table"]["Fmax"]) == pytest.approx(fold, abs=0.5)
    assert hopper.continue_ is hopper.continuation


def test_continuation_of_a_profile_file_matches_the_cli(tmp_path):
    profile = str(tmp_path / "sym.json")
    run_cli("symmetric", "--fl", "hill", "--fv", "hill", "--out", profile)
    cli = run_cli("continue", "--activation", profile, "--vary", "m", "--from", "70", "--to",
                  "90", "--max-step", "0.02")
    py = hopper.continuation(None, profile, vary="m", from_=70, to=90, max_step=0.02)
    assert_same(py, cli)


@pytest.mark.parametrize("kwargs,cli_args,field", [
    (dict(from_=3000, to=2000), ["--from", "3000", "--to", "2000"], "from_/to"),
    (dict(from_=3000, to=4000), ["--from", "3000", "--to", "4000"], "from_/to"),
    (dict(vary="nope"), ["--vary", "nope"], "vary"),
    (dict(range=(0.5, 1.2)), ["--range", "0.5", "1.2"], "range"),
    (dict(lim_iterations=0), ["--lim-dim", "1", "--lim-iterations", "0"], "lim_iterations"),
])
def test_continuation_refuses_what_the_cli_refuses(constant_linear, kwargs, cli_args, field):
    status, stderr = cli_error("continue", *SYSTEM, *cli_args)
    assert status == 2, stderr
    with pytest.raises(ValueError) as e:
        hopper.continuation(constant_linear, **kwargs)
    message = str(e.value)
    assert message.startswith(field + ":") or field == "lim_iterations", message
    # The CLI names the same field its own way, with the same words after it.
    assert message.split(": ", 1)[1][:25] in stderr or field == "lim_iterations", (message, stderr)


def test_compare_matches_the_cli(tmp_path):
    cli = run_cli("compare", "--systems", "constant-linear", "--no-lim", "--no-files")
    py = hopper.compare("constant-linear", lim=False)
    assert_same(py, cli)
    t = py["table"]
    assert list(t["rank"]) == [c["rank"] for c in cli["controllers"]] == [1, 2, 3, 4]
    assert list(t["controller"]) == [c["controller"] for c in cli["controllers"]]
    for key in cli["options"]["measures"]:
        np.testing.assert_allclose(t[key], [c["measures"][key]["value"] for c in cli[
            "controllers"]], rtol=1e-12)
    # Ranked by P_H within the system: the table is sorted best first.
    assert all(np.diff(t["P_H"]) <= 0)


def test_compare_with_lims_a_profile_and_parameters_matches_the_cli(tmp_path):
    profile = str(tmp_path / "sym.json")
    run_cli("symmetric", "--fl", "hill", "--fv", "hill", "--out", profile)
    cli = run_cli("compare", "--systems", "hill-hill", "--controllers", "sym", "--activation",
                  profile, "--lim-iterations", "30", "--seed", "3", "--rank-by", "LIM2",
                  "--only", "P_H,LIM2,LIM2_verified", "--param", "Fmax=2600", "--no-files")
    py = hopper.compare(["hill-hill"], controllers=["sym"], profiles=profile, lim_iterations=30,
                        seed=3, rank_by="LIM2", only=["P_H", "LIM2", "LIM2_verified"],
                        parameters={"Fmax": 2600})
    assert_same(py, cli)
    assert py["options"]["parameters"]["Fmax"] == 2600
    assert not np.isnan(py["table"]["LIM2_verified"]).any()


@pytest.mark.parametrize("kwargs,cli_args,field", [
    (dict(rank_by="LIM2", lim=False), ["--rank-by", "LIM2", "--no-lim"], "rank_by"),
    (dict(only="P_H,LIM2", lim=False), ["--only", "P_H,LIM2", "--no-lim"], "only"),
    (dict(only="speed"), ["--only", "speed"], "only"),
    (dict(systems="quadratic-linear"), ["--systems", "quadratic-linear"], "systems"),
    (dict(controllers="sym,foo"), ["--controllers", "sym,foo"], "controllers"),
    (dict(profiles="/nonexistent.json"), ["--activation", "/nonexistent.json"], "profiles"),
])
def test_compare_refuses_what_the_cli_refuses(tmp_path, kwargs, cli_args, field):
    status, stderr = cli_error("compare", "--no-files", *cli_args)
    assert status == 2, stderr
    with pytest.raises(ValueError) as e:
        hopper.compare(**kwargs)
    field_text, _, message = str(e.value).partition(": ")
    assert field_text == field, e.value
    assert message in stderr, (message, stderr)  # the library's words, after each spelling


def test_merge_joins_the_shards_as_the_cli_does(tmp_path):
    # Two shards of one sweep written by the CLI, joined by Python and by `hopper merge`: the
    # same CSV and manifest, byte for byte, and the same --json keys.
    sweep = ["sweep", "--fl", "hill", "--fv", "hill", "--grid", "Fmax=2400:2600:3"]
    shards = []
    for k in (0, 1):
        path = str(tmp_path / ("part%d.csv" % k))
        run_cli(*sweep, "--shard", "%d/2" % k, "--out", path)
        shards.append(path)
    py = hopper.merge(shards, out=tmp_path / "py.csv")
    cli = run_cli("merge", *shards, "--out", str(tmp_path / "cli.csv"))
    assert py["points"] == cli["points"] == 3 and py["files"] == 2
    assert py["sweep"] == cli["sweep"] and py["rows"] == cli["rows"]
    assert open(py["csv"]).read() == open(cli["csv"]).read()
    py_manifest, cli_manifest = (json.load(open(m)) for m in (py["manifest"], cli["manifest"]))
    for m in (py_manifest, cli_manifest):  # each names its own file and run
        m.pop("provenance", None)
        m.pop("csv", None)
    assert py_manifest == cli_manifest
    assert py["provenance"]["call"] == "hopper.merge"


def test_merge_refuses_what_the_cli_refuses(tmp_path):
    path = str(tmp_path / "part0.csv")
    run_cli("sweep", "--fl", "hill", "--fv", "hill", "--grid", "Fmax=2400:2600:3",
            "--shard", "0/2", "--out", path)
    with pytest.raises(ValueError, match="^out: must not be one of the shard files"):
        hopper.merge([path], out=path)
    # A shard missing: a gap in the sweep, refused with the CLI's words.
    status, stderr = cli_error("merge", path, "--out", str(tmp_path / "cli.csv"))
    with pytest.raises(ValueError) as e:
        hopper.merge(path, out=str(tmp_path / "py.csv"))
    assert status == 2 and str(e.value) in stderr, (str(e.value), stderr)
    assert not os.path.exists(tmp_path / "py.csv")
