"""Feedback controllers at the front door: `hopper analyze --activation CONTROLLER.json` and
hopper.analyze(system, "CONTROLLER.json") read one controller file the same way; a reflex without
feedback terms is the feed-forward constant profile (an independent path through the library);
every other command refuses a controller file with one clear message."""

import json

import numpy
import pytest

import hopper
from conftest import cli_error, run_cli

HILL = {"fl": "hill", "fv": "hill"}


def controller_file(tmp_path, name, controller, system=HILL, start=None):
    doc = {"format": "hopper-controller", "format_version": 1,
           "system": hopper.System(system["fl"], system["fv"]).to_dict(),
           "controller": controller}
    if start:
        doc["start"] = start
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return str(path)


def test_the_default_reflex_has_a_stable_orbit_alike_in_both_front_ends(tmp_path):
    path = controller_file(tmp_path, "reflex.json", {"kind": "reflex"}, start={"y": 1.05, "a": 0.3})
    py = hopper.analyze(None, path)
    cli = run_cli("analyze", "--activation", path)
    assert py["kind"] == cli["kind"] == "reflex"
    assert py["section_dimension"] == 2 and len(py["multipliers"]) == 2
    assert py["y_star"] == cli["y_star"] and py["a_star"] == cli["a_star"]
    assert numpy.allclose(py["multipliers"], [complex(*m) for m in cli["multipliers"]], 0, 0)
    assert py["abs_floquet"] == max(abs(m) for m in py["multipliers"]) and py["abs_floquet"] < 1
    assert py["stable"] and py["jacobian"] == "variational"
    assert py["provenance"]["call"] == "hopper.analyze"
    # The apex is the orbit's highest point; P_H is eq. (21) of it.
    assert py["y_max"] == py["y_star"] > 1.0
    assert py["P_H"] == (py["y_max"] if py["period"] <= 0.5
                         else 2 * py["y_max"] * (1 - py["period"]))


def test_a_combined_controller_without_feedback_is_its_feed_forward_part(tmp_path, hill,
                                                                        hill_design):
    # No gains, no dynamics, u0 = 0: the controller is its feed-forward a_S, which the
    # feed-forward path analyses on its own (secant on the apex map, not the feedback Newton).
    a_s = hill_design["profile"]
    path = controller_file(tmp_path, "flat.json", {
        "kind": "combined", "u0": 0, "G_F": 0, "G_L": 0, "G_V": 0, "dynamics": False,
        "feed_forward": a_s.to_dict()}, start={"y": hill_design["y_max"] + 1e-3})
    feedback = hopper.analyze(hill, path)
    forward = hopper.analyze(hill, a_s)
    assert feedback["section_dimension"] == 1 and "a_star" not in feedback
    # Both orbit searches stop within 1e-10 m of the fixed point.
    assert abs(feedback["y_star"] - forward["y_max"]) < 1e-9
    assert abs(feedback["period"] - forward["period"]) < 1e-9
    # Without dynamics the multiplier is a central difference of returns computed to the
    # default tolerances (1e-10 m over a 1e-5 m step: ~1e-5), the feed-forward one a monodromy
    # with saltation matrices.
    assert feedback["jacobian"] == "finite_differences"
    assert abs(feedback["multipliers"][0] - forward["floquet"]) < 2e-5
    assert abs(feedback["W_CE"] - forward["W_CE"]) < 1e-6


def test_a_controller_file_is_refused_where_it_is_not_read_yet(tmp_path, hill):
    path = controller_file(tmp_path, "reflex.json", {"kind": "reflex"})
    message = "a feedback controller"
    status, stderr = cli_error("lim", "--activation", path)
    assert status == 2 and message in stderr, stderr
    with pytest.raises(ValueError, match=message):
        hopper.lim(hill, path)
    with pytest.raises(ValueError, match="the LIM of a feedback controller is not computed yet"):
        hopper.analyze(hill, path, lim=True)


def test_a_bad_controller_file_names_the_field(tmp_path):
    path = controller_file(tmp_path, "bad.json", {"kind": "reflex", "delay_s": 0.5})
    with pytest.raises(ValueError, match="delay"):
        hopper.analyze(None, path)
    status, stderr = cli_error("analyze", "--activation", path)
    assert status == 2 and "delay" in stderr, stderr


def test_continuation_of_a_reflex_alike_in_both_front_ends(tmp_path):
    # The fold where raising the flight stimulation ends the stable hops (the stable and the
    # unstable orbit meet): both front ends locate it from the same request.
    path = controller_file(tmp_path, "reflex.json", {"kind": "reflex"}, start={"y": 1.01, "a": 0.39})
    args = dict(vary="u_flight", from_=0.05, to=0.4)
    py = hopper.continuation(None, path, **args)
    out = tmp_path / "branch.csv"
    cli = run_cli("continue", "--activation", path, "--vary", "u_flight", "--from", "0.05",
                  "--to", "0.4", "--out", str(out))
    assert py["parameter"] == cli["parameter"] == "u_flight"
    assert py["section_dimension"] == 2
    assert [b["type"] for b in py["bifurcations"]] == ["fold"]
    assert py["bifurcations"][0]["value"] == cli["bifurcations"][0]["value"]
    assert 0.2 < py["bifurcations"][0]["value"] < 0.23
    table = py["table"]
    assert len(table["u_flight"]) == len(py["points"]) == len(cli["points"])
    assert numpy.all(table["abs_floquet"] == [p["abs_floquet"] for p in cli["points"]])
    # The CSV is the table: one record per branch point, the multipliers' parts as columns.
    rows = numpy.genfromtxt(out, delimiter=",", names=True, skip_header=1)
    assert rows.dtype.names == ("branch", "point", "u_flight", "y_star", "a_star", "abs_floquet",
                                "mu1_re", "mu1_im", "mu2_re", "mu2_im", "period", "stable")
    assert numpy.allclose(rows["y_star"], table["y_star"], rtol=0, atol=1e-14)
    # Options a controller's branch does not read are refused, not ignored.
    with pytest.raises(ValueError, match="LIM of a feedback controller"):
        hopper.continuation(None, path, vary="G_F", lim=[1])
    status, stderr = cli_error("continue", "--activation", path, "--vary", "gain")
    assert status == 2 and "unknown parameter" in stderr, stderr


def test_return_map_of_a_controller_crosses_the_diagonal_at_its_orbit(tmp_path):
    # Without activation dynamics the scan is the whole 1-D map: the bisected sign change of
    # P(y) - y is the fixed point analyze's Newton finds (two methods on one map).
    path = controller_file(tmp_path, "flat.json", {
        "kind": "reflex", "u0": 0.2, "u_flight": 0.2, "G_F": 1.0, "dynamics": False},
        start={"y": 1.02})
    orbit = hopper.analyze(None, path)
    scan = hopper.return_map(None, path, range=(1.001, 1.1), points=60)
    assert scan["section"] == "y" and "next_a" not in scan
    assert len(scan["crossings"]) == 1
    assert abs(scan["crossings"][0] - orbit["y_star"]) < 1e-9
    assert scan["y"].shape == scan["next_apex"].shape == (60,)
    # With dynamics: the slice at a = a*, and the CLI's report is Python's.
    path = controller_file(tmp_path, "reflex.json", {"kind": "reflex"}, start={"y": 1.01, "a": 0.39})
    py = hopper.return_map(None, path, points=40)
    cli = run_cli("returnmap", "--activation", path, "--points", "40")
    assert py["section"] == cli["section"] == "y at a = a*"
    assert py["a_star"] == cli["a_star"] and py["crossings"] == cli["crossings"]
    assert numpy.allclose(py["multipliers"], [complex(*m) for m in cli["multipliers"]], 0, 0)
    assert py["next_a"].shape == (40,)
    with pytest.raises(ValueError, match="feed-forward profiles only"):
        hopper.return_map(None, path, enclose=True)
