"""Figure 6 of the paper: apex return maps y_n -> y_{n+1} of the six systems, symmetric a_S
(solid) and asymmetric a_H (dashed, the GA baselines in results/activations); stable fixed
points filled blue, unstable ones hollow red.  Usage: return_maps.py [out.png]"""
import os
import sys

import matplotlib.pyplot as plt

import hopper

here = os.path.dirname(os.path.abspath(__file__))
baselines = os.path.join(here, "..", "..", "results", "activations")
fig, axes = plt.subplots(2, 3, figsize=(13, 8))
for ax, (fv, fl) in zip(axes.flat, [(v, l) for v in ("linear", "hill")
                                    for l in ("constant", "linear", "hill")]):
    s = hopper.System(fl, fv)
    sym = hopper.symmetric(s)["profile"]
    asym = hopper.load_profile(os.path.join(baselines, "asym_%s-%s.json" % (fl, fv)))
    l0 = s.parameters["l0"]
    for profile, style, label in [(sym, "-", "$a_S$"), (asym, "--", "$a_H$")]:
        r = hopper.return_map(s, profile, range=(l0 + 1e-4, profile.start_height + 0.1), points=300)
        ax.plot(r["y"], r["next_apex"], style, label=label)
        for fp in r["fixed_points"]:
            c = "blue" if fp["stable"] else "red"
            ax.plot(fp["y"], fp["y"], "o", color=c, mfc=c if fp["stable"] else "none")
    ax.plot(ax.get_xlim(), ax.get_xlim(), color="0.75", lw=0.8)
    ax.set(title=s.name, xlabel="$y_n$ [m]", ylabel="$y_{n+1}$ [m]")
    ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "fig6_return_maps.png", dpi=100)
