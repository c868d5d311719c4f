"""`hopper returnmap --enclose` and hopper.return_map(enclose=True): a proven band around the
apex map at every height (docs/proof.md). The non-validated scan lies in it; the band of a
point start is narrow; both front ends give the same bands."""

import json

import numpy

import hopper
from conftest import cli_error, run_cli


def test_the_scan_lies_in_its_proven_band_on_every_system():
    for fl, fv in [("constant", "linear"), ("hill", "hill"), ("linear", "hill")]:
        r = hopper.return_map(hopper.System(fl, fv), points=40, enclose=True)
        proven = r["enclosure"] == "proven"
        summary = r["enclosure_summary"]
        assert summary["proven"] == proven.sum() >= 35, (fl, fv, summary)
        assert summary["scan_outside_band"] == 0
        lo, hi, p = r["next_apex_lo"][proven], r["next_apex_hi"][proven], r["next_apex"][proven]
        assert numpy.all(lo <= hi)
        # The default integrator's apex (1e-10 m tolerance) lies in the band, or within 1e-8 m.
        assert numpy.all((p >= lo - 1e-8) & (p <= hi + 1e-8)), (fl, fv)
        assert numpy.max(hi - lo) <= 1e-9, (fl, fv, numpy.max(hi - lo))
        assert summary["widest_band_m"] == numpy.max(hi - lo)
        # Where the scan found no apex, no band claims one.
        assert not numpy.any(proven & numpy.isnan(r["next_apex"]))


def test_the_cli_gives_the_same_bands(hill):
    py = hopper.return_map(hill, points=8, enclose=True)
    cli = run_cli("returnmap", "--fl", "hill", "--fv", "hill", "--points", "8", "--enclose")
    assert cli["enclosure_summary"] == py["enclosure_summary"]


def test_a_proven_lim_certificate_is_checked_alike_by_both_front_ends(tmp_path):
    # A short proof on constant-linear: whatever it proved in its budget, its certificate must
    # pass the independent re-check in Python and in the CLI, and a tampered copy must fail.
    system = hopper.System("constant", "linear")
    cert = tmp_path / "cert.json"
    proof = hopper.proven_lim(system, certificate=str(cert), proof_boxes=60)
    assert proof["proven"] and proof["r_proof"] > 0 and proof["certificate"] == str(cert)
    lo, hi = proof["trap"]
    assert lo < proof["y_star"] < hi and proof["derivative_bound"] < 1
    # A budget in boxes gives the same proof again (a budget in seconds would not, on another
    # machine or under load).
    again = hopper.proven_lim(system, proof_boxes=60)
    assert (again["r_proof"], again["boxes"]) == (proof["r_proof"], proof["boxes"])
    check = hopper.proof_check(str(cert))
    assert check["accepted"] and check["r_proof"] == proof["r_proof"]
    cli = run_cli("proof-check", str(cert))
    assert cli["accepted"] and cli["boxes"] == check["boxes"]
    # Widen the trapping interval: T no longer maps into itself as claimed.
    doc = json.loads(cert.read_text())
    t = doc["trap"]["interval"]
    doc["trap"]["interval"] = [t[0] - 1e-3, t[1] + 1e-3]
    bad = tmp_path / "tampered.json"
    bad.write_text(json.dumps(doc))
    assert not hopper.proof_check(str(bad))["accepted"]
    status, stderr = cli_error("proof-check", str(bad))
    assert status == 1 and "rejected" in stderr, stderr
    status, stderr = cli_error("proof-check", str(tmp_path / "missing.json"))
    assert status == 2
