"""hopper.ga / hopper.pareto and `hopper ga` read their inputs through one request
(experiments/search_request.hpp): the same keywords give the same search (every key of the
CLI's --json equal to 1e-12), and an input the CLI refuses with exit status 2 raises
hopper.InputError with the same message (the option spelled as the keyword)."""

import re

import pytest

import hopper
from conftest import assert_same, baseline, cli_error, run_cli

SYSTEM = ("hill", "hill")
# Small budgets: each search takes a second or two.
BUDGET = dict(seed=7, population=8, generations=2, islands=1, threads=1, nodes=6, nlopt_evals=6)
TIMES = ("wall_time_s", "ga_time_s")


def cli_args(kwargs):
    """The CLI's options for Python keywords (a list value repeats the option)."""
    args = []
    for k, v in kwargs.items():
        option = "--" + k.replace("_", "-")
        if k == "seeds":
            args += [] if v else ["--no-seeds"]
            continue
        for item in v if isinstance(v, list) else [v]:
            args += [option, item]
    return args


def ga_both(**kwargs):
    kw = dict(BUDGET, seeds=False)
    kw.update(kwargs)
    cli = run_cli("ga", "--fl", SYSTEM[0], "--fv", SYSTEM[1], *cli_args(kw))
    py = hopper.ga(hopper.System(*SYSTEM), **kw)
    assert_same(py, cli, skip=TIMES + ("options",))
    assert_same(py["options"], cli["options"])
    return py, cli


def test_a_stimulation_family_searches_alike():
    py, _ = ga_both(family="stimulation", pulses=2, tau_act=0.02, tau_deact=0.06)
    fam = py["options"]["family"]
    assert fam["family"] == "stimulation" and fam["pulses"] == 2
    assert fam["dynamics"]["tau_act_s"] == 0.02 and fam["dynamics"]["tau_deact_s"] == 0.06
    assert py["profile"].kind == "stimulation"
    # The time constants are used: the default ones find another champion.
    default = hopper.ga(hopper.System(*SYSTEM), seeds=False, family="stimulation", pulses=2,
                        **BUDGET)
    assert py["P_H"] != default["P_H"]


def test_constraints_search_alike():
    py, _ = ga_both(constraint=["TV_a<=4", "y_max>=1.0"])
    assert py["options"]["search"]["constraints"] == ["TV_a<=4", "y_max>=1"]
    assert py["TV_a"] <= 4 and py["y_max"] >= 1.0
    # One constraint as a str is the CLI's single --constraint.
    one, _ = ga_both(constraint="TV_a<=4")
    assert one["options"]["search"]["constraints"] == ["TV_a<=4"]


def test_smoothness_searches_alike():
    py, _ = ga_both(smoothness=0.05)
    assert py["options"]["search"]["smoothness"] == 0.05
    plain = hopper.ga(hopper.System(*SYSTEM), seeds=False, **BUDGET)
    # The screening score subtracts 0.05 TV_a: not the plain search's score.
    assert py["fitness"] != plain["fitness"]


def test_weights_screening_and_several_starts_search_alike():
    # A dict of weights is the CLI's text; several starts are repeated --start files.
    starts = [baseline("hill-hill"), baseline("constant-hill")]
    cli = run_cli("ga", "--fl", "hill", "--fv", "hill", *cli_args(dict(BUDGET, seeds=False)),
                  "--objective", "weighted", "--weights", "P_H=1,W_CE=-0.0005",
                  "--screen-iterations", "20,30,40", "--start", starts[0], "--start", starts[1])
    py = hopper.ga(hopper.System("hill", "hill"), seeds=False, objective="weighted",
                   weights={"P_H": 1, "W_CE": -0.0005}, screen_iterations=(20, 30, 40),
                   start=starts, **BUDGET)
    assert_same(py, cli, skip=TIMES + ("options",))
    assert_same(py["options"], cli["options"])
    assert py["seeded_with"] == starts
    assert py["options"]["screening"]["iterations"] == [20, 30, 40]


def test_the_known_seeds_are_the_same():
    py, cli = ga_both(seeds=True, generations=1)
    assert py["seeded_with"] and py["seeded_with"] == cli["seeded_with"]


def test_a_moead_front_under_a_constraint_matches_the_cli():
    kw = dict(seed=5, threads=1, nodes=6, constraint="TV_a<=5", seeds=False)
    cli = run_cli("ga", "--fl", "hill", "--fv", "hill", *cli_args(kw), "--objectives",
                  "P_H,min:W_CE", "--pareto-algorithm", "moead", "--pareto-population", 8,
                  "--pareto-generations", 2)["pareto"]
    py = hopper.pareto(hopper.System("hill", "hill"), objectives="P_H,min:W_CE",
                       algorithm="moead", population=8, generations=2, **kw)
    assert_same(py["options"], cli["options"])
    assert py["options"]["algorithm"] == "pagmo::moead"
    assert len(cli["front"]) == len(py["profiles"]) > 0
    for i, row in enumerate(cli["front"]):
        for key in ("P_H", "W_CE", "TV_a", "y_max", "floquet"):
            assert_same(py["front"][key][i], row[key], path="front[%d].%s" % (i, key))
        assert_same(list(py["front"]["nodes"][i]), row["parameters"])
        assert row["TV_a"] <= 5
    assert py["evaluations"] == cli["evaluations"]


def cli_message(stderr):
    """The CLI's error line with its options spelled as Python keywords."""
    line = [l for l in stderr.splitlines() if l.startswith("[error] ")][-1]
    line = line[len("[error] "):].replace(" (see hopper ga --help)", "")
    return re.sub(r"--([a-z][a-z-]*)", lambda m: m.group(1).replace("-", "_"), line)


# (CLI options, Python call): the CLI exits 2, Python raises InputError, same message.
S = hopper.System("hill", "hill")
BAD = [
    (["--weights", "P_H=1"], lambda: hopper.ga(S, weights="P_H=1")),
    (["--objective", "weighted"], lambda: hopper.ga(S, objective="weighted")),
    (["--objective", "distance"], lambda: hopper.ga(S, objective="distance")),
    (["--objective", "speed"], lambda: hopper.ga(S, objective="speed")),
    (["--family", "spline"], lambda: hopper.ga(S, family="spline")),
    (["--family", "stimulation", "--pulses", "11"],
     lambda: hopper.ga(S, family="stimulation", pulses=11)),
    (["--family", "stimulation", "--tau-act", "-1"],
     lambda: hopper.ga(S, family="stimulation", tau_act=-1)),
    (["--constraint", "P_H>>1"], lambda: hopper.ga(S, constraint="P_H>>1")),
    (["--constraint", "P_H>=1", "--constraint", "speed<=2"],
     lambda: hopper.ga(S, constraint=["P_H>=1", "speed<=2"])),
    (["--smoothness", "-1"], lambda: hopper.ga(S, smoothness=-1)),
    (["--screen-iterations", "1,2"], lambda: hopper.ga(S, screen_iterations="1,2")),
    (["--screen-iterations", "1,2,0"], lambda: hopper.ga(S, screen_iterations=[1, 2, 0])),
    (["--nlopt-algorithm", "GN_DIRECT"], lambda: hopper.ga(S, nlopt_algorithm="GN_DIRECT")),
    (["--objectives", ""], lambda: hopper.pareto(S, objectives="")),
    (["--objectives", "P_H,P_H"], lambda: hopper.pareto(S, objectives="P_H,P_H")),
    (["--objectives", "P_H,W_CE", "--smoothness", "0.1"],
     lambda: hopper.pareto(S, smoothness=0.1)),
    (["--objectives", "P_H,W_CE", "--pareto-algorithm", "foo"],
     lambda: hopper.pareto(S, algorithm="foo")),
    (["--objectives", "P_H,W_CE", "--pareto-population", "10"],
     lambda: hopper.pareto(S, population=10)),
    (["--objectives", "P_H,W_CE", "--family", "spline"],
     lambda: hopper.pareto(S, family="spline")),
]


@pytest.mark.parametrize("options,call", BAD, ids=[" ".join(b[0]) for b in BAD])
def test_what_the_cli_refuses_python_refuses_alike(options, call):
    status, stderr = cli_error("ga", "--fl", "hill", "--fv", "hill", "--no-seeds", *options)
    assert status == 2, stderr
    with pytest.raises(hopper.InputError) as e:
        call()
    expected = cli_message(stderr)
    # Python's pareto() names the front's budget without the CLI's "pareto_".
    assert str(e.value) == expected.replace("pareto_", ""), stderr


def test_a_list_of_numbers_is_one_start_of_node_values():
    r = hopper.ga(S, seeds=False, start=[0.2, 0.4, 0.6, 0.4, 0.2, 0.1], **BUDGET)
    assert r["seeded_with"] == [] and len(r["nodes"]) == 6
    with pytest.raises(hopper.InputError, match="start"):
        hopper.ga(S, seeds=False, start=[[0.2] * 6, [float("nan")] * 6], **BUDGET)


def test_keywords_of_the_wrong_type_are_input_errors():
    for call in (lambda: hopper.ga(S, screen_iterations=5),
                 lambda: hopper.ga(S, objective="weighted", weights=3),
                 lambda: hopper.ga(S, constraint=["P_H>=1", 2]),
                 lambda: hopper.pareto(S, constraint=7)):
        with pytest.raises(hopper.InputError):
            call()
