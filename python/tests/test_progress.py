"""One progress protocol for every long call (docs/python.md, "Progress"): each callable gets
a dict with done, total, stage, elapsed and eta, beside the call's own fields; done counts up
to total, elapsed never goes back, and a tqdm bar can be driven from it."""

import io

import pytest

import hopper

KEYS = {"done", "total", "stage", "elapsed", "eta"}


def check_payloads(seen, total=None):
    assert seen, "no progress reported"
    for p in seen:
        assert KEYS <= set(p), p
        assert isinstance(p["stage"], str) and p["stage"]
        assert p["eta"] is None or p["eta"] >= 0
    dones = [p["done"] for p in seen]
    assert dones == sorted(dones) and dones[0] >= 1
    elapsed = [p["elapsed"] for p in seen]
    assert elapsed == sorted(elapsed) and elapsed[0] >= 0
    if total is not None:
        assert all(p["total"] == total for p in seen)
        assert seen[-1]["done"] == total and seen[-1]["eta"] == pytest.approx(0, abs=1e-9)


def test_lim_reports_its_iterations_of_the_run():
    seen = []
    hopper.lim(hopper.System("hill", "hill"), dim=2, iterations=40, progress=seen.append)
    check_payloads(seen, total=40)
    assert [p["iteration"] for p in seen] == list(range(1, 41))  # its own fields stay
    assert {p["stage"] for p in seen} == {"lim"}


def test_ga_and_pareto_report_their_generations():
    seen = []
    hopper.ga(hopper.System("hill", "hill"), seed=5, population=8, generations=3, islands=1,
              nlopt_evals=10, progress=seen.append)
    check_payloads(seen, total=3)
    assert [p["generation"] for p in seen] == [1, 2, 3] and seen[0]["stage"] == "ga"
    front = []
    hopper.pareto(hopper.System("hill", "hill"), seed=5, population=8, generations=2,
                  objectives="P_H,W_CE", progress=front.append)
    check_payloads(front, total=2)
    assert front[0]["stage"] == "pareto"


def test_sweep_reports_its_points():
    seen = []
    hopper.sweep(hopper.System("constant", "linear"), "Fmax=2400:2600:3", threads=2,
                 progress=seen.append)
    check_payloads(seen, total=3)
    assert seen[-1]["points_done"] == 3 and seen[-1]["points"] == 3


def test_compare_reports_a_dict_per_controller_not_a_label():
    seen = []
    hopper.compare("constant-linear", lim=False, progress=seen.append)
    check_payloads(seen, total=len(seen))
    assert all(isinstance(p["controller"], str) for p in seen)
    assert [p["stage"] for p in seen] == [p["controller"] for p in seen]


def test_a_tqdm_bar_follows_the_payload():
    pytest.importorskip("tqdm")  # python3-tqdm, installed by scripts/setup.sh
    out = io.StringIO()
    bar = hopper.tqdm_progress(file=out, desc="LIM2", mininterval=0)
    hopper.lim(hopper.System("hill", "hill"), dim=2, iterations=25, progress=bar)
    text = out.getvalue()
    assert "LIM2" in text and "25/25" in text, text


def test_basin_reports_its_grid_points():
    seen = []
    hopper.basin(hopper.System("hill", "hill"), grid=(12, 10), threads=2, progress=seen.append)
    check_payloads(seen, total=120)
    assert {p["stage"] for p in seen} == {"basin"}


def test_verified_lim_reports_the_distance_it_has_certified():
    seen = []
    r = hopper.verified_lim(hopper.System("hill", "hill"), dim=2, progress=seen.append)
    assert seen and all(KEYS <= set(p) and p["total"] == 1000 for p in seen)
    assert all(p["certified"] <= p["bound"] for p in seen)
    dones = [p["done"] for p in seen]
    assert dones == sorted(dones) and dones[-1] == 1000  # certified and bound close in
    # When the search ends, the bound it closed in on is the verified radius itself.
    assert seen[-1]["bound"] == pytest.approx(r["LIM2_verified"], rel=1e-12)
    assert seen[-1]["samples"] == r["samples"]


def test_continuation_reports_its_branch_points_then_its_lims():
    seen = []
    r = hopper.continuation(hopper.System("hill", "hill"), from_=2500, to=3500, lim=[1],
                            lim_iterations=20, progress=seen.append)
    branches = [p for p in seen if p["stage"] == "branches"]
    lims = [p for p in seen if p["stage"] == "lim"]
    assert seen == branches + lims  # the branches are traced before their LIMs
    check_payloads(branches)
    assert all(p["total"] is None and p["eta"] is None for p in branches)  # not known ahead
    # Every accepted step is a branch point of the result (its starts and range ends are not
    # steps): the count lies between the table's rows less three per branch and the rows.
    rows, n_branches = len(r["table"]["point"]), len(r["branches"])
    assert rows - 3 * n_branches <= branches[-1]["done"] <= rows
    # One LIM per stable branch point, each once (threads report in any order).
    stable = int(r["table"]["stable"].sum())
    assert stable > 0 and sorted(p["done"] for p in lims) == list(range(1, stable + 1))
    assert all(p["total"] == stable for p in lims)
