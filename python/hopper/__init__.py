"""hopper: dynamics and control of muscle-driven vertical hopping.

Python interface to the `hopper` C++ library (Patko & Zelei 2024, after Haeufle et al.
2010): a point mass on one Hill-type muscle, F = Fmax a(t_a) f_l(y) f_v(ydot). The
functions mirror the command-line tool: same names, same defaults, and the same keys as
each command's ``--json`` output, with NumPy arrays for what the CLI writes as CSV.

    import hopper
    s = hopper.System("hill", "hill")          # f_l, f_v, Table 1 parameters
    design = hopper.symmetric(s)              # a_S, kappa, y0 and every measure
    r = hopper.analyze(s, design["profile"])  # periodic orbit and measures
    r["floquet"]                              # 0.7486...

Functions: System, symmetric, analyze, apex_map, return_map, simulate, lim, verified_lim,
basin, ga, pareto, sweep, continuation (alias continue_), compare, load_profile, save_profile,
tabulated, nodal, constant; Problem (the search problem for your own optimiser). Units: SI, in the key names where they are not
the measure keys (y_max [m], frequency [Hz], period [s], W_CE [J]). Bad input raises
ValueError (hopper.InputError), a computation that cannot deliver RuntimeError
(hopper.ComputationError). Long calls release the GIL; Ctrl-C raises KeyboardInterrupt.
See docs/python.md.
"""

from ._core import (  # noqa: F401
    MEASURE_KEYS,
    ComputationError,
    InputError,
    Problem,
    Profile,
    System,
    __commit__,
    __version__,
    analyze,
    apex_map,
    baselines,
    basin,
    compare,
    constant,
    continuation,
    continue_,
    figures,
    ga,
    lim,
    load_profile,
    nodal,
    pareto,
    return_map,
    save_profile,
    simulate,
    sweep,
    verified_lim,
    symmetric,
    tabulated,
)

__all__ = [
    "MEASURE_KEYS",
    "ComputationError",
    "InputError",
    "Problem",
    "Profile",
    "System",
    "analyze",
    "apex_map",
    "baselines",
    "basin",
    "compare",
    "constant",
    "continuation",
    "continue_",
    "figures",
    "ga",
    "lim",
    "load_profile",
    "nodal",
    "pareto",
    "return_map",
    "save_profile",
    "simulate",
    "sweep",
    "symmetric",
    "tabulated",
    "verified_lim",
]
