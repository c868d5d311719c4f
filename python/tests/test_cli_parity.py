"""Python and the CLI compute the same thing: every key of each command's --json is in the
Python result with the same value (numbers to 1e-12), and the arrays equal the CSV files the
CLI writes (to the CSV's printed precision)."""

import json
import os
import subprocess

import numpy as np
import pytest

import hopper
from conftest import assert_same, baseline, read_csv, run_cli

SYSTEMS = ["constant-linear", "linear-linear", "hill-linear", "constant-hill", "linear-hill",
           "hill-hill"]


def system_of(name):
    fl, fv = name.split("-")
    return hopper.System(fl, fv)


def cli_system(name):
    fl, fv = name.split("-")
    return ["--fl", fl, "--fv", fv]


def column(rows, key):
    return np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])


def same_multipliers(py, cli):
    assert len(py["multipliers"]) == len(cli["multipliers"])
    for z, (re, im) in zip(py["multipliers"], cli["multipliers"]):
        assert z.real == pytest.approx(re, abs=1e-12) and z.imag == pytest.approx(im, abs=1e-12)


@pytest.mark.parametrize("name", SYSTEMS)
def test_symmetric_and_analyze_match_the_cli(name):
    s = system_of(name)
    py_sym = hopper.symmetric(s)
    assert_same(py_sym, run_cli("symmetric", *cli_system(name)))
    py = hopper.analyze(s, py_sym["profile"])
    cli = run_cli("analyze", *cli_system(name))  # a_S designed on the fly, as in Python
    same_multipliers(py, cli)
    assert_same(py, cli, skip=("multipliers",))
    # Both carry a provenance (run_cli checks and drops the CLI's; the call's is Python's own).
    assert set(py) - {"multipliers", "provenance"} == set(cli) - {"multipliers"}


def test_the_default_system_is_the_same():
    # hopper.System() and the CLI without --fl/--fv: one default (the library's SystemSpec).
    assert_same(hopper.symmetric(hopper.System()), run_cli("symmetric"))


def test_lim_measures_match_the_cli_with_parameters():
    s = hopper.System("constant", "linear", Fmax=2600, m=78)
    args = ["--fl", "constant", "--fv", "linear", "--param", "Fmax=2600", "--param", "m=78"]
    assert_same(hopper.symmetric(s, lim=True, seed=2),
                run_cli("symmetric", *args, "--lim", "--seed", 2))
    py = hopper.analyze(s, lim=True, seed=2)
    cli = run_cli("analyze", *args, "--lim", "--seed", 2)
    assert_same(py, cli, skip=("multipliers",))
    assert {"LIM1", "LIM2", "LIM3"} <= set(py)


@pytest.mark.parametrize("name", ["constant-hill", "hill-hill"])
def test_saved_profiles_analyze_alike(name):
    path = baseline(name)
    py = hopper.analyze(None, hopper.load_profile(path), lim=True)
    cli = run_cli("analyze", "--activation", path, "--lim")
    same_multipliers(py, cli)
    assert_same(py, cli, skip=("multipliers",))
    # The profile on another system: run there as the CLI does with --param.
    other = hopper.load_profile(path).system.replace(m=82)
    assert_same(hopper.analyze(other, path),
                run_cli("analyze", "--activation", path, "--param", "m=82"),
                skip=("multipliers",))


def test_a_symmetric_profile_on_another_system_is_frozen_in_both(tmp_path):
    # The a_S file's signal runs unchanged on the heavier hopper (CLI and Python alike); a
    # redesign (the CLI's --redesign) gives another orbit, so the two readings can be told apart.
    path = str(tmp_path / "sym.json")
    run_cli("symmetric", "--fl", "constant", "--fv", "linear", "--out", path)
    other = hopper.load_profile(path).system.replace(m=82)
    frozen = run_cli("analyze", "--activation", path, "--param", "m=82")
    redesigned = run_cli("analyze", "--activation", path, "--param", "m=82", "--redesign")
    py = hopper.analyze(other, path)
    assert py["floquet"] == pytest.approx(frozen["floquet"], abs=1e-12)
    assert abs(frozen["floquet"] - redesigned["floquet"]) > 1e-3
    assert_same(py, frozen, skip=("multipliers",))


def test_return_map_matches_the_cli_and_its_csv(tmp_path):
    out = tmp_path / "map.csv"
    cli = run_cli("returnmap", "--fl", "constant", "--fv", "linear", "--points", 80,
                  "--out", out)
    py = hopper.return_map(hopper.System("constant", "linear"), points=80)
    assert_same(py, cli, skip=("out",))
    # The stable orbit and the unstable one below it (fig. 6, README).
    assert [f["stable"] for f in py["fixed_points"]] == [False, True]
    assert py["fixed_points"][0]["y"] == pytest.approx(1.0279, abs=1e-4)
    rows = read_csv(out)
    assert len(rows) == 80
    np.testing.assert_allclose(py["y"], column(rows, "y"), rtol=1e-11)
    np.testing.assert_allclose(py["next_apex"], column(rows, "next_apex"), rtol=1e-11)
    np.testing.assert_allclose(py["period"], column(rows, "period"), rtol=1e-11)
    assert list(py["status"]) == [r["status"] for r in rows]


def test_wide_lanes_match_the_cli_and_the_exact_lanes(tmp_path):
    # --wide-lanes and wide_lanes=True: the same report (it names the lanes that ran), and a
    # map within rounding of the exact lanes' (tests/test_lanes_wide.cpp holds the kernel).
    out = tmp_path / "map.csv"
    cli = run_cli("returnmap", "--fl", "hill", "--fv", "hill", "--points", 60, "--out", out,
                  "--wide-lanes")
    system = hopper.System("hill", "hill")
    py = hopper.return_map(system, points=60, wide_lanes=True)
    exact = hopper.return_map(system, points=60)
    assert_same(py, cli, skip=("out",))
    assert exact["lanes"] == "exact"
    assert py["lanes"] in ("wide", "exact (wide lanes need AVX2 and FMA)")
    ok = exact["status"] == "apex"
    assert list(py["status"]) == list(exact["status"])
    np.testing.assert_allclose(py["next_apex"][ok], exact["next_apex"][ok], rtol=0, atol=1e-12)
    np.testing.assert_allclose(py["next_apex"][ok], column(read_csv(out), "next_apex")[ok],
                               rtol=1e-11)


def test_simulate_matches_the_cli_csv(tmp_path):
    out = tmp_path / "traj.csv"
    start = ["--start", 1.1, -0.5, 0.05]
    cli = run_cli("simulate", "--fl", "linear", "--fv", "hill", "--hops", 3, "--dt", 2e-3,
                  *start, "--out", out)
    py = hopper.simulate(hopper.System("linear", "hill"), hops=3, dt=2e-3, start=(1.1, -0.5, 0.05))
    assert_same(py, cli, skip=("out",))
    rows = read_csv(out)
    assert len(rows) == len(py["t"]) == py["rows"]
    for key in ("t", "y", "ydot", "ta", "a", "force"):
        np.testing.assert_allclose(py[key], column(rows, key), rtol=1e-9, atol=1e-9, err_msg=key)
    assert list(py["phase"]) == [r["phase"] for r in rows]


def test_lim_matches_the_cli_and_its_history(tmp_path):
    hist = tmp_path / "h.csv"
    cli = run_cli("lim", "--fl", "hill", "--fv", "linear", "--dim", 3, "--iterations", 80,
                  "--seed", 7, "--scheme", "random", "--history", hist)
    py = hopper.lim(hopper.System("hill", "linear"), dim=3, iterations=80, seed=7,
                    scheme="random")
    assert_same(py, cli, skip=("history",))
    rows = read_csv(hist)
    h = py["history"]
    assert len(rows) == len(h["R"]) == 80
    np.testing.assert_allclose(h["R"], column(rows, "R"), rtol=1e-9)
    for key in ("start_y", "start_ta", "start_ydot"):
        np.testing.assert_allclose(h[key], column(rows, key), rtol=1e-9, atol=1e-9)
    assert list(h["fate"]) == [r["fate"] for r in rows]
    assert list(h["samples"]) == [int(r["samples"]) for r in rows]


def test_verified_lim_matches_the_cli_on_a_thin_failing_set():
    # The profile whose DynIn LIM2 is the box while a sliver of starts sinks to rest at l0.
    import os
    path = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data",
                        "thin_failing_set_constant-hill.json")
    cli = run_cli("lim", "--dim", 2, "--method", "verified", "--activation", path)
    py = hopper.verified_lim(hopper.load_profile(path).system, path, dim=2)
    assert_same(py, cli)
    assert py["LIM2_verified"] <= 0.0757
    assert py["witness"]["confirmed"] and py["witness"]["fate"] == "other_attractor"


def test_an_unstable_orbit_warns_in_the_same_words(tmp_path):
    # Started at the unstable fixed point below a_S's orbit (section 3.3, y = 1.02794 m), the
    # orbit search lands on it: LIM is computed, with the library's one warning, once.
    profile = str(tmp_path / "sym.json")
    run_cli("symmetric", "--fl", "constant", "--fv", "linear", "--out", profile)
    args = ("lim", "--activation", profile, "--y0", "1.02794", "--iterations", "20")
    p = subprocess.run([os.environ["HOPPER_CLI"], *args, "--json"], capture_output=True,
                       text=True, check=True)
    warnings_cli = [l for l in p.stderr.splitlines() if "not a stable fixed point" in l]
    assert len(warnings_cli) == 1, p.stderr
    with pytest.warns(RuntimeWarning) as record:
        py = hopper.lim(None, profile, y0=1.02794, iterations=20)
    (w,) = [r for r in record if "not a stable fixed point" in str(r.message)]
    assert str(w.message) in warnings_cli[0]
    assert "|P'| = 1.127" in str(w.message) and py["y_star"] == pytest.approx(1.027937, abs=1e-6)
    assert_same(py, json.loads(p.stdout), skip=("history", "provenance"))


@pytest.mark.parametrize("min_depth", [0, 3, 5])
def test_verified_lim_min_depth_is_the_clis(min_depth):
    # Fewer certified depths give coarser hulls, hence a different sample count; the CLI's
    # --min-depth and Python's min_depth reach the same LimRequest field.
    cli = run_cli("lim", "--fl", "constant", "--fv", "linear", "--dim", 2, "--method",
                  "verified", "--min-depth", min_depth)
    py = hopper.verified_lim(hopper.System("constant", "linear"), dim=2, min_depth=min_depth)
    assert_same(py, cli)


@pytest.mark.parametrize("plane,grid,cli_grid", [("y-ta", (13, 9), "13x9"),
                                                  ("y-ydot", (7, 11), "7x11"),
                                                  ("y", 25, "25")])
def test_basin_array_equals_the_cli_csv(tmp_path, plane, grid, cli_grid):
    out = tmp_path / "basin.csv"
    s = hopper.System("constant", "linear")
    cli = run_cli("basin", "--plane", plane, "--grid", cli_grid, "--threads", 2, "--out", out)
    py = hopper.basin(s, plane=plane, grid=grid, threads=2)
    assert_same(py, cli, skip=("out", "threads"))
    rows = read_csv(out)
    ny, nx = py["converged"].shape
    assert len(rows) == nx * ny
    second = "ydot" if plane == "y-ydot" else "ta"
    conv = np.array([int(r["converged"]) for r in rows], dtype=bool).reshape(ny, nx)
    hops = np.array([int(r["hops"]) for r in rows]).reshape(ny, nx)
    fate = np.array([r["fate"] for r in rows]).reshape(ny, nx)
    np.testing.assert_array_equal(py["converged"], conv)
    np.testing.assert_array_equal(py["hops"], hops)
    np.testing.assert_array_equal(py["fate"], fate)
    ys = column(rows, "y").reshape(ny, nx)
    vs = column(rows, second).reshape(ny, nx)
    np.testing.assert_allclose(ys, np.broadcast_to(py["y"], (ny, nx)), rtol=1e-9)
    np.testing.assert_allclose(vs, np.broadcast_to(py[second][:, None], (ny, nx)), rtol=1e-9,
                               atol=1e-12)


def test_ga_matches_the_cli(tmp_path):
    budget = dict(seed=11, population=8, generations=4, islands=2, threads=2, nodes=8,
                  window=0.45, nlopt_evals=30)
    args = []
    for k, v in budget.items():
        args += ["--" + k.replace("_", "-"), v]
    out = tmp_path / "ga.json"
    cli = run_cli("ga", "--fl", "hill", "--fv", "hill", *args, "--out", out)
    py = hopper.ga(hopper.System("hill", "hill"), **budget)
    times = ("wall_time_s", "ga_time_s", "profile", "options")
    assert_same(py, cli, skip=times)
    assert_same(py["options"], cli["options"])
    # The champion saved by the CLI is the Python champion.
    assert_same(hopper.load_profile(str(out)).to_dict(), py["profile"].to_dict())


def test_pareto_front_equals_the_cli_csv(tmp_path):
    front = tmp_path / "front.csv"
    run_cli("ga", "--fl", "constant", "--fv", "hill", "--seed", 4, "--population", 8,
            "--generations", 1, "--islands", 1, "--nlopt-evals", 0, "--pareto", front,
            "--pareto-population", 8, "--pareto-generations", 3)
    py = hopper.pareto(hopper.System("constant", "hill"), seed=4, population=8, generations=3)
    rows = read_csv(front)
    f = py["front"]
    assert len(rows) == len(f["P_H"]) == len(py["profiles"]) > 0
    # One name per quantity: the CSV's columns are the JSON's keys.
    for key in ("P_H", "W_CE", "y_max", "frequency", "period", "floquet", "C_EL", "P_W"):
        np.testing.assert_allclose(f[key], column(rows, key), rtol=1e-9, atol=1e-12,
                                   err_msg=key)
    assert list(f["stable"]) == [r["stable"] == "1" for r in rows]
    # The same columns, in the same order (nodes: the parameter columns as one array).
    assert [k for k in f if k != "nodes"] == list(rows[0].keys())
    assert list(f["feasible"]) == [r["feasible"] == "1" for r in rows]
    nodes = np.array([[float(r["node_%d" % i]) for i in range(12)] for r in rows])
    np.testing.assert_allclose(f["nodes"], nodes, rtol=1e-9, atol=1e-12)
    p = py["profiles"][0]
    assert p.kind == "nodal" and p.orbit["P_H"] == f["P_H"][0]
