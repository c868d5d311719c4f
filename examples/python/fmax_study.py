"""How the hopping of constant-linear depends on the muscle's maximal force Fmax, as a
notebook would study it: a sweep of the a_S designed at every Fmax (left: its stable orbit's
apex height and Floquet multiplier) and the continuation of the orbits of one frozen signal,
the a_S of Fmax = 2500 N, through its fold (right: stable solid, unstable dashed).
Usage: fmax_study.py [out.png]"""
import sys

import matplotlib.pyplot as plt
import numpy as np

import hopper

s = hopper.System("constant", "linear")
fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.5))

# 1. The sweep: every fixed point at 11 values of Fmax; keep the stable ones.
t = hopper.sweep(s, "Fmax=2000:3000:11")["table"]
stable = t["stable"]
left.plot(t["Fmax"][stable], t["y_star"][stable], "o-", label="y* [m]")
twin = left.twinx()
twin.plot(t["Fmax"][stable], t["floquet"][stable], "s--", color="tab:red", label="mu")
left.set(title="a_S redesigned at every Fmax", xlabel="Fmax [N]", ylabel="y* [m]")
twin.set_ylabel("Floquet multiplier mu")

# 2. The continuation: one frozen signal, both branches, the fold located.
c = hopper.continuation(s, vary="Fmax", from_=2000, to=3000)
b = c["table"]
for branch in np.unique(b["branch"]):
    on = b["branch"] == branch
    y = np.where(b["stable"][on], b["y_star"][on], np.nan)
    right.plot(b["Fmax"][on], y, "-", color="tab:blue")
    right.plot(b["Fmax"][on], np.where(b["stable"][on], np.nan, b["y_star"][on]), "--",
               color="tab:red")
for f in c["bifurcations"]:
    right.plot(f["Fmax"], f["y_star"], "ko")
    right.annotate("%s at %.1f N" % (f["type"], f["Fmax"]), (f["Fmax"], f["y_star"]))
right.set(title="frozen a_S of Fmax = 2500 N", xlabel="Fmax [N]", ylabel="y* [m]")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "fmax_study.png", dpi=100)
print("folds:", [round(f["Fmax"], 3) for f in c["bifurcations"] if f["type"] == "fold"])
