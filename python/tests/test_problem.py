"""hopper.Problem is the search problem of hopper.ga and hopper.pareto for an optimiser of the
user's own: the GA's champion has the fitness the GA reported, a front point the objectives
the front reported, batch evaluation equals one-at-a-time evaluation, and the measures behind
a fitness agree with a separate hopper.analyze of the same profile."""

import copy

import numpy as np
import pytest

import hopper


@pytest.fixture(scope="module")
def hill():
    return hopper.System("hill", "hill")


def test_the_ga_champion_has_the_fitness_the_ga_reported(hill):
    r = hopper.ga(hill, population=8, generations=2, islands=1, nlopt_evals=10, seeds=False)
    p = hopper.Problem(hill)
    assert p.objectives == ["P_H"] and p.get_nobj() == 1
    assert p.fitness(r["nodes"])[0] == pytest.approx(-r["fitness"], rel=1e-12, abs=1e-12)


def test_a_front_point_has_the_objectives_the_front_reported(hill):
    r = hopper.pareto(hill, population=8, generations=2)  # seeded with a_S and the baselines
    p = hopper.Problem(hill, objectives="P_H,min:W_CE")
    assert p.get_nobj() == 2 and p.objectives == ["P_H", "W_CE"]
    front = r["front"]
    for i, x in enumerate(front["nodes"]):
        f = p.fitness(x)
        # The front reports full re-analyses (default tolerances), the problem the search's
        # orbit stage: equal to the orbit's accuracy.
        assert f[0] == pytest.approx(-front["P_H"][i], abs=1e-7)
        assert f[1] == pytest.approx(front["W_CE"][i], rel=1e-6, abs=1e-6)


def test_batch_fitness_is_fitness_one_at_a_time_on_any_thread_count(hill):
    p = hopper.Problem(hill, threads=2)
    lo, hi = p.get_bounds()
    assert list(lo) == [0.0] * 12 and list(hi) == [1.0] * 12  # nodal: a in [0, 1]
    xs = np.random.default_rng(3).uniform(lo, hi, (24, 12))
    one_by_one = np.array([p.fitness(x) for x in xs])
    rows = p.batch_fitness(xs)
    assert rows.shape == (24, 1) and np.array_equal(rows, one_by_one)
    flat = hopper.Problem(hill, threads=1).batch_fitness(xs.ravel())  # pygmo's flat form
    assert flat.shape == (24,) and np.array_equal(flat, one_by_one.ravel())
    assert (one_by_one >= 1e6).any() and (one_by_one < 1e6).any()  # both kinds were drawn


def test_the_measures_behind_a_fitness_are_those_of_analyze(hill):
    p = hopper.Problem(hill)
    x = hopper.symmetric(hill)  # a nodal x near a_S: its values sampled at the nodes
    nodes = np.linspace(0.05, 0.45, 12)
    xs = np.clip(x["profile"](nodes + x["profile"].window[0] - 0.05), 0, 1)
    e = p.evaluate(xs)
    assert e["status"] == "ok" and e["feasible"], e
    a = hopper.analyze(hill, p.profile(xs))
    assert e["values"]["P_H"] == pytest.approx(a["P_H"], abs=1e-8)
    assert e["values"]["floquet"] == pytest.approx(a["floquet"], abs=1e-6)
    assert e["minimised"][0] == pytest.approx(-e["values"]["P_H"], abs=1e-15)


def test_constraints_and_families_are_the_searchs(hill):
    p = hopper.Problem(hill, constraint="P_H>=1.5")  # no hop of this system reaches 1.5 m
    e = p.evaluate(np.full(12, 0.7))
    assert not e["feasible"] and p.fitness(np.full(12, 0.7))[0] >= 1e6
    s = hopper.Problem(hill, family="stimulation", pulses=2)
    assert len(s.get_bounds()[0]) == len(s.parameter_names) > 0
    assert "stimulation" in s.get_name()


def test_a_user_optimiser_drives_it_and_copies_share_it(hill):
    # A random search of 64 candidates and a coordinate step: any optimiser will do.
    p = copy.deepcopy(hopper.Problem(hill))
    lo, hi = p.get_bounds()
    xs = np.random.default_rng(7).uniform(lo, hi, (64, 12))
    f = p.batch_fitness(xs)[:, 0]
    best = xs[np.argmin(f)].copy()
    for i in range(12):
        trial = best.copy()
        trial[i] = min(1.0, trial[i] + 0.05)
        if p.fitness(trial)[0] < p.fitness(best)[0]:
            best = trial
    e = p.evaluate(best)
    assert e["feasible"] and e["values"]["P_H"] >= -f.min() - 1e-12


@pytest.mark.parametrize("kwargs", [dict(objective="speed"), dict(objective="distance"),
                                    dict(weights={"P_H": 1}), dict(family="quadratic"),
                                    dict(objectives="P_H", objective="W_CE")])
def test_bad_problems_are_value_errors(hill, kwargs):
    with pytest.raises(ValueError):
        hopper.Problem(hill, **kwargs)


def test_bad_parameters_are_value_errors(hill):
    p = hopper.Problem(hill)
    with pytest.raises(ValueError, match="12 parameters"):
        p.fitness([0.5] * 5)
    with pytest.raises(ValueError):
        p.batch_fitness(np.zeros((3, 5)))
    with pytest.raises(ValueError):
        p.fitness([np.nan] * 12)
