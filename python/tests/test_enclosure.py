"""`hopper returnmap --enclose` and hopper.return_map(enclose=True): a proven band around the
apex map at every height (docs/proof.md). The non-validated scan lies in it; the band of a
point start is narrow; both front ends give the same bands."""

import numpy

import hopper
from conftest import run_cli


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
