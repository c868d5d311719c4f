"""The module as a notebook user meets it: the calls of docs/python.md, their keys, arrays and
units, help texts, and the GIL released during long calls."""

import os
import pickle
import pydoc
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import hopper
from conftest import BUILD_DIR, baseline

MEASURES = ["y_max", "frequency", "period", "floquet", "C_EL", "W_CE", "P_H", "P_W"]


def test_acceptance_one_liner_prints_the_hill_hill_multiplier():
    code = ("import hopper; print(round(hopper.analyze(hopper.System('hill','hill'), "
            "hopper.symmetric(hopper.System('hill','hill'))['profile'])['floquet'], 4))")
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"))
    out = subprocess.run(["/usr/bin/python3" if os.path.exists("/usr/bin/python3")
                          else sys.executable, "-c", code],
                         capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "0.7486"


def test_symmetric_reports_the_design_and_every_measure(hill_design):
    d = hill_design
    for k in MEASURES + ["kappa", "y0", "a_max", "system", "stable"]:
        assert k in d, k
    assert d["stable"] is True
    assert d["y_max"] == pytest.approx(1.0423, abs=1e-4)
    assert d["frequency"] == pytest.approx(2.0, abs=1e-3)
    assert d["a_max"] <= 1.0
    p = d["profile"]
    assert isinstance(p, hopper.Profile)
    assert p.kind == "symmetric"
    assert p.system == hopper.System("hill", "hill")
    assert p.orbit["y_max"] == d["y_max"]
    assert p.design["kappa"] == d["kappa"]


def test_analyze_returns_measures_and_complex_multipliers(hill, hill_design):
    r = hopper.analyze(hill, hill_design["profile"])
    assert r["floquet"] == pytest.approx(0.7486, abs=1e-4)
    mu = r["multipliers"]
    assert isinstance(mu, np.ndarray) and mu.dtype == np.complex128 and mu.shape == (3,)
    assert np.min(np.abs(mu - r["floquet"])) < 1e-6  # the non-trivial one is among them
    assert r["activation"] == "symmetric"
    assert r["controller"] == "symmetric hill-hill"
    # A profile without the system uses the profile's own; no profile designs a_S on the fly.
    assert hopper.analyze(None, hill_design["profile"])["floquet"] == r["floquet"]
    assert hopper.analyze(hill)["floquet"] == r["floquet"]


def test_analyze_takes_a_path_and_lim(hill):
    r = hopper.analyze(None, baseline("hill-hill"), lim=True)
    assert r["activation"] == "nodal"
    assert r["floquet"] < 0  # asymmetric profiles converge oscillating (paper section 3)
    for k in ("LIM1", "LIM2", "LIM3"):
        assert 0 < r[k] < 1


def test_return_map_arrays_and_fixed_points(hill, hill_design):
    r = hopper.return_map(hill, hill_design["profile"], points=60)
    y, p = r["y"], r["next_apex"]
    assert y.shape == (60,) and p.shape == (60,) and r["status"].shape == (60,)
    assert r["points"] == 60 and y[0] == pytest.approx(r["range"][0])
    assert np.all(np.diff(y) > 0)
    ok = r["status"] == "apex"
    assert np.all(np.isfinite(p[ok])) and np.all(np.isnan(p[~ok]))
    fps = r["fixed_points"]
    assert len(fps) == 1 and fps[0]["stable"]
    assert fps[0]["y"] == pytest.approx(hill_design["y_max"], abs=1e-9)


def test_simulate_arrays_have_the_csv_columns(hill, hill_design):
    r = hopper.simulate(hill, hill_design["profile"], hops=3, dt=1e-3)
    cols = ["t", "y", "ydot", "ta", "a", "force", "phase"]
    n = len(r["t"])
    assert n == r["rows"] and n > 1000
    for c in cols:
        assert len(r[c]) == n, c
    assert set(np.unique(r["phase"])) == {"flight_up", "flight_down", "stance"}
    assert r["status"] == "apex" and r["hops"] == 3
    assert np.all(np.diff(r["t"]) >= 0)
    assert np.all((r["a"] >= 0) & (r["a"] <= 1))
    stance = r["phase"] == "stance"
    assert np.all(r["y"][stance] <= 1.0 + 1e-9)  # l0 = 1 m
    assert r["apex_heights"] == pytest.approx([hill_design["y_max"]] * 3, abs=1e-8)
    # From a state that cannot hop: a result saying why, not an error.
    fell = hopper.simulate(hill, hopper.constant(0.0), hops=2, start=(1.2, 0, 0))
    assert fell["status"] == "fell"


def test_lim_history_arrays(hill, hill_design):
    seen = []
    r = hopper.lim(hill, hill_design["profile"], dim=2, iterations=60, seed=3,
                   progress=lambda it: seen.append(it["iteration"]))
    assert 0 < r["LIM2"] < 1
    h = r["history"]
    assert len(h["R"]) == 60 and list(h["iteration"]) == list(range(1, 61))
    assert h["R"][-1] == pytest.approx(r["LIM2"])
    assert seen == list(range(1, 61))
    assert set(h).issuperset({"fate", "samples", "start_y", "start_ta", "start_ydot"})


def test_basin_is_a_2d_array_with_axes(hill, hill_design):
    r = hopper.basin(hill, hill_design["profile"], plane="y-ta", grid=(9, 7), threads=2)
    assert r["converged"].shape == (7, 9) and r["converged"].dtype == bool
    assert r["hops"].shape == (7, 9) and r["fate"].shape == (7, 9)
    assert len(r["y"]) == 9 and len(r["ta"]) == 7
    assert r["ta"][0] == pytest.approx(-2.01) and r["ta"][-1] == pytest.approx(2.01)
    assert int(r["converged"].sum()) == r["converging_points"]
    assert np.all((r["fate"] == "converged") == r["converged"])
    one = hopper.basin(hill, hill_design["profile"], plane="y", grid=15)
    assert one["converged"].shape == (1, 15) and "interval" in one


def test_ga_small_budget_returns_a_champion_profile(hill):
    gens = []
    r = hopper.ga(hill, seed=5, population=8, generations=3, islands=1, nlopt_evals=10,
                  progress=lambda p: gens.append(p["generation"]))
    assert gens == [1, 2, 3]
    assert r["converged"] is True
    p = r["profile"]
    assert p.kind == "nodal" and len(r["nodes"]) == 12
    assert p.system == hill and p.orbit["P_H"] == r["P_H"]
    assert list(r["history"]["generation"]) == [1, 2, 3]
    assert hopper.analyze(hill, p)["P_H"] == pytest.approx(r["P_H"], abs=1e-12)


def test_profiles_from_arrays_evaluate_like_numpy(hill):
    t = np.linspace(0, 0.5, 11)
    a = 0.5 + 0.4 * np.sin(2 * np.pi * t)
    p = hopper.tabulated(t, a)
    assert p.kind == "tabulated" and p.system is None and p.window == (0.0, 0.5)
    tt = np.linspace(-0.1, 0.6, 71)
    assert np.allclose(p(tt), np.interp(tt, t, a), atol=1e-15)  # linear, held outside
    assert p.value(0.25) == pytest.approx(np.interp(0.25, t, a))
    assert p.derivative(np.array([[0.01, 0.02]])).shape == (1, 2)
    n = hopper.nodal([0.2] * 6 + [0.9] * 6, window=0.5)
    assert n.to_dict()["nodes"][0] == 0.2
    assert hopper.constant(0.3)(1.0) == 0.3


def test_system_is_a_value(hill):
    s = hopper.System("hill", "hill", m=90, Fmax=2600)
    assert s.parameters["m"] == 90 and s.parameters["Fmax"] == 2600 and s.name == "hill-hill"
    assert s != hill and s.replace(m=80, Fmax=2500) == hill
    assert s.replace(fv="linear").fv == "linear"
    assert pickle.loads(pickle.dumps(s)) == s
    assert hopper.System.from_dict(s.to_dict()) == s
    assert eval(repr(s), {"hopper": hopper}) == s
    # The CLI's default system (no --fl/--fv), from the same library default.
    assert hopper.System().name == "constant-linear"
    with pytest.warns(UserWarning, match="w has no effect"):  # as the CLI's --param w
        assert hopper.System(w=0.5).parameters["w"] == 0.5


def test_help_texts_name_units():
    text = pydoc.render_doc(hopper.analyze)
    for needle in ("floquet", "y_max [m]", "frequency [Hz]", "W_CE [J]", "profile", "lim"):
        assert needle in text, needle
    for f in (hopper.symmetric, hopper.return_map, hopper.simulate, hopper.lim, hopper.basin,
              hopper.ga, hopper.load_profile, hopper.tabulated, hopper.System):
        assert len(f.__doc__) > 200, f
    assert "[s]" in hopper.simulate.__doc__ and "[m]" in hopper.basin.__doc__
    assert hopper.MEASURE_KEYS == tuple(MEASURES)


def test_long_calls_release_the_gil(hill, hill_design):
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    # Repeated until the work is long enough to count ticks against (a fast machine needs a few).
    for _ in range(200):
        hopper.basin(hill, hill_design["profile"], plane="y-ta", grid=(15, 15), threads=1)
        elapsed = time.monotonic() - start
        if elapsed > 0.3:
            break
    done.set()
    t.join()
    assert elapsed > 0.1
    assert ticks[0] > 0.3 * elapsed / 0.0015  # the counter ran while the basin was computed


def test_calls_from_several_threads_give_the_serial_results():
    from concurrent.futures import ThreadPoolExecutor

    systems = [hopper.System(fl, fv) for fl in ("constant", "linear", "hill")
               for fv in ("linear", "hill")]
    serial = [hopper.analyze(s)["floquet"] for s in systems]
    with ThreadPoolExecutor(max_workers=3) as pool:
        threaded = list(pool.map(lambda s: hopper.analyze(s)["floquet"], systems))
    assert threaded == serial


def _floquet_of(profile):
    return hopper.analyze(None, profile)["floquet"]


def test_profiles_pickle_and_cross_processes(hill):
    import multiprocessing

    designed = hopper.symmetric(hill)["profile"]
    nodal = hopper.load_profile(baseline("hill-hill"))
    for p in (designed, nodal):
        q = pickle.loads(pickle.dumps(p))
        assert q.kind == p.kind and q.label == p.label and q.system == p.system
        assert q.to_dict() == p.to_dict()
        # The same signal bit for bit, hence the same orbit.
        a, b = hopper.analyze(None, q), hopper.analyze(None, p)
        assert [a[k] for k in ("y_max", "floquet", "W_CE")] == [b[k] for k in
                                                                  ("y_max", "floquet", "W_CE")]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        assert pool.map(_floquet_of, [designed, nodal]) == [_floquet_of(designed),
                                                             _floquet_of(nodal)]


def test_apex_map_is_the_return_map_at_given_heights(hill):
    profile = hopper.symmetric(hill)["profile"]
    scan = hopper.return_map(hill, profile, range=(1.02, 1.12), points=11)
    ys = scan["y"]
    np.testing.assert_array_equal(hopper.apex_map(hill, profile, y=ys), scan["next_apex"])
    one = hopper.apex_map(hill, profile, y=float(ys[3]))
    assert isinstance(one, float) and one == scan["next_apex"][3]
    assert np.isnan(hopper.apex_map(hill, profile, y=0.99))  # at or below l0: no apex
    with pytest.raises(ValueError):
        hopper.apex_map(hill, profile, y=[[1.05]])
