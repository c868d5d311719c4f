"""hopper.baselines regenerates what `hopper baselines` regenerates, through the same request:
the same --json document (to 1e-12, wall times aside), the same profile files (provenance
aside), and the same verdict on bad input (CLI exit 2 <=> ValueError, the same words after
the field)."""

import json
import os

import pytest

import hopper
from conftest import assert_same, cli_error, run_cli

# A budget small enough for a test: one island of 8 for 2 generations, 5 NLopt evaluations.
BUDGET = dict(seed=3, population=8, generations=2, islands=1, nlopt_evals=5, threads=1)
CLI_BUDGET = ["--seed", "3", "--population", "8", "--generations", "2", "--islands", "1",
              "--nlopt-evals", "5", "--threads", "1"]
# Timings differ between two runs (and provenance names when): left out of the comparisons.
TIMES = ("elapsed_s", "evaluations_per_s", "eta_s", "written_utc", "provenance")


def without(doc, keys):
    """`doc` without the members named in `keys` or timing (`*time_s`), at every depth."""
    if isinstance(doc, dict):
        return {k: without(v, keys) for k, v in doc.items()
                if k not in keys and not k.endswith("time_s")}
    if isinstance(doc, list):
        return [without(v, keys) for v in doc]
    return doc


def profile_without_provenance(path):
    with open(path) as f:
        doc = json.load(f)
    doc.pop("provenance", None)
    return doc


def test_baselines_match_the_cli_document_and_files(tmp_path):
    # Both create their --out-dir / out_dir, as the README says (issue 34, item 11).
    cli_dir, py_dir = tmp_path / "cli" / "new", tmp_path / "py" / "new"
    cli = run_cli("baselines", "--systems", "constant-linear", *CLI_BUDGET, "--param",
                  "Fmax=2600", "--out-dir", str(cli_dir))
    py = hopper.baselines("asym", systems="constant-linear", parameters={"Fmax": 2600},
                          out_dir=str(py_dir), **BUDGET)
    skip = TIMES + ("out_dir", "profile")
    assert_same(without(py, skip), without(cli, skip))
    assert py["ok"] and py["kind"] == "asym" and len(py["systems"]) == 1
    row = py["systems"][0]
    assert row["system"] == "constant-linear"
    assert os.path.dirname(row["profile"]) == str(py_dir)
    # The written profiles are the same controller on the same (overridden) system.
    name = "asym_constant-linear.json"
    py_doc = profile_without_provenance(py_dir / name)
    assert py_doc == profile_without_provenance(cli_dir / name)
    assert py_doc["system"]["parameters"]["Fmax"] == 2600
    # The file is a controller the other calls read: its orbit has the champion's P_H.
    measures = hopper.analyze(None, str(py_dir / name))
    assert measures["P_H"] == pytest.approx(row["P_H"], rel=1e-9)


@pytest.mark.parametrize("kwargs,cli_args,field", [
    (dict(systems="hill-bogus"), ["--systems", "hill-bogus"], "systems"),
    (dict(screen_iterations="1,2"), ["--screen-iterations", "1,2"], "screen_iterations"),
    (dict(out_dir="/dev/null/folder"), ["--out-dir", "/dev/null/folder"], "out_dir"),
])
def test_baselines_refuse_what_the_cli_refuses(kwargs, cli_args, field):
    status, stderr = cli_error("baselines", *cli_args)
    assert status == 2, stderr
    with pytest.raises(ValueError) as e:
        hopper.baselines(**kwargs)
    message = str(e.value)
    assert message.startswith(field + ":"), message
    assert "--" + field.replace("_", "-") + ":" in stderr, stderr
    assert message.split(": ", 1)[1] in stderr, (message, stderr)


def test_an_unknown_task_is_bad_input():
    with pytest.raises(ValueError,
                       match="task: 'best' is not one of asym, robust, paper, fronts, verdict"):
        hopper.baselines("best")


def test_fronts_match_the_cli(tmp_path):
    # The front of one system from a small nsga2 (8 x 2), seeded from the committed baselines.
    activations = os.path.join(os.environ["HOPPER_SOURCE_DIR"], "results", "activations")
    small = ["--systems", "constant-linear", "--pareto-population", "8", "--pareto-generations",
             "2", "--seed", "3", "--threads", "1", "--out-dir", activations]
    cli = run_cli("baselines", "--fronts", *small, "--fronts-dir", str(tmp_path / "cli"))
    py = hopper.baselines("fronts", systems=["constant-linear"], pareto_population=8,
                          pareto_generations=2, seed=3, threads=1, out_dir=activations,
                          fronts_dir=str(tmp_path / "py"))
    skip = TIMES + ("csv", "manifest")
    assert_same(without(py, skip), without(cli, skip))
    (row,) = py["fronts"]
    assert row["profiles"] > 0 and len(row["seeded_with"]) == 4
    # The same front, member for member, in the CSV both wrote.
    with open(row["csv"]) as a, open(cli["fronts"][0]["csv"]) as b:
        assert a.read() == b.read()
