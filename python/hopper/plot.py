"""hopper.plot: matplotlib drawings of what hopper's calls return (docs/python.md, "Plotting").

Every function draws from the dicts and arrays a call RETURNS, never from files: the analogues
of the paper's figures 5-11 from ``hopper.figures()`` (its ``"tables"``, ``"controllers"``,
``"lim_projection_legend"`` and ``"manifest"``), and the same drawings from single calls
(``simulate``, ``return_map``, ``pareto``, ``basin``, ``continuation``). Each takes ``ax=None``
(a new figure then) or the Axes to draw on, returns the Axes it drew on (a NumPy array of
them for a drawing of several panels) and keeps its legend off the data (beside the axes, or
below the panels of a figure). matplotlib is imported when a function is called, so neither
``import hopper`` nor ``import hopper.plot`` needs it.

    import hopper, hopper.plot
    s = hopper.System("hill", "hill")
    hopper.plot.return_map(hopper.return_map(s, points=200))
    hopper.plot.all_figures(hopper.figures())      # {"fig5": Figure, ..., "fig11": Figure}
"""

import re

import numpy as np

__all__ = ["all_figures", "basin", "bifurcation", "cycles", "force_contraction", "hysteresis",
           "lim_projection", "lim_trajectories", "pareto", "return_map", "TABLE3_BOX"]

# The LIM box of Table 3 (docs/lim.md): LIM1 on y in [l0, y_hi]; LIM2 on y in [0, y_hi] and
# t_a in [ta_lo, ta_hi]. hopper.figures() runs its LIMs in it but does not return it; a LIM
# that reaches its edge is only a lower bound (drawn hatched in lim_projection).
TABLE3_BOX = {"y_hi": 3.0, "ta_lo": -2.01, "ta_hi": 2.01}

BLUE, RED, GREEN, PURPLE, GREY = "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#555555"
# Line style of each controller kind, as `hopper figures` draws them.
_STYLE = {"sym": (BLUE, "-"), "asym": (RED, "--"), "robust": (GREEN, (0, (5, 1, 1, 1))),
          "paper": (PURPLE, ":")}
_OWN = ["#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"]


def _mpl():
    import matplotlib.pyplot as plt  # a clear ImportError without python3-matplotlib
    return plt


def _axes(ax, shape=None, figsize=None, **subplots):
    """ax, or a new figure's axes (one, or an array of `shape`)."""
    if ax is not None:
        return ax
    plt = _mpl()
    if shape is None:
        return plt.subplots(figsize=figsize or (6.4, 4.4), **subplots)[1]
    return plt.subplots(*shape, figsize=figsize, squeeze=False, **subplots)[1]


def _legend_beside(ax, **kwargs):
    """The legend to the right of the axes, outside the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  fontsize="small", **kwargs)


def _legend_below(fig, handles, ncol=None, bottom=0.12):
    """One key below every panel of the figure."""
    if not handles:
        return
    fig.subplots_adjust(bottom=bottom)
    fig.legend(handles=handles, loc="lower center", ncol=ncol or min(len(handles), 6),
               bbox_to_anchor=(0.5, 0.0), frameon=False, fontsize="small")


def _tex(label):
    """'robust a_H' -> 'robust $a_H$' (the controllers' labels, typeset)."""
    return re.sub(r"\ba_([SH])\b", r"$a_\1$", str(label))


def _is_figures(data):
    return isinstance(data, dict) and "tables" in data and "controllers" in data


def _systems(fig_data):
    """The systems of a hopper.figures() result, in its order."""
    out = []
    for c in fig_data["controllers"]:
        if c["system"] not in out:
            out.append(c["system"])
    return out


def _controllers(fig_data, kind, system):
    """[(controller entry, index, table)] of the figure tables `data/<kind>_<system>_<c>.csv`."""
    out = []
    for i, c in enumerate(fig_data["controllers"]):
        if c["system"] != system:
            continue
        table = fig_data["tables"].get("data/%s_%s_%s.csv" % (kind, system, c["controller"]))
        if table is not None:
            out.append((c, i, table))
    return out


def _style(controller, index):
    kind = controller["controller"]
    if kind in _STYLE:
        return _STYLE[kind]
    if kind.endswith("_sym"):
        return _STYLE["sym"]
    return _OWN[index % len(_OWN)], "--"


def _l0(data, default=1.0):
    """l0 [m] of a result's system (a call's "system" block or the figures' parameters)."""
    if isinstance(data, dict):
        system = data.get("system")
        if isinstance(system, dict) and "l0" in system.get("parameters", {}):
            return float(system["parameters"]["l0"])
        manifest = data.get("manifest")
        if isinstance(manifest, dict) and "l0" in manifest.get("parameters", {}):
            return float(manifest["parameters"]["l0"])
    return default


def _stance_mask(data):
    """Booleans: the samples in stance (a simulate result's "phase" or a cycle's "stance")."""
    if "phase" in data:
        return np.asarray(data["phase"]) == "stance"
    return np.asarray(data["stance"]) > 0.5


def _runs(mask):
    """[(start, stop)] index ranges where mask is True."""
    m = np.concatenate([[False], np.asarray(mask, bool), [False]])
    edges = np.flatnonzero(np.diff(m.astype(int)))
    return list(zip(edges[::2], edges[1::2]))


# ------------------------------------------------------------------------------------ fig. 5
def cycles(data, ax=None, system=None):
    """Fig. 5: y [m], muscle force [N] and activation a [1] against t [s], stance marked.

    `data`: a hopper.simulate() result (arrays t, y, force, a, phase: stance shaded), one cycle
    table of hopper.figures() ({t, y, force, a, stance}), or a whole hopper.figures() result
    with `system` (default: its first): every controller's cycle of that system, touch-down and
    take-off marked on each curve. `ax`: None or three Axes (y, force, a). Returns the three.
    """
    axes = np.asarray(_axes(ax, (3, 1), (7.5, 7.0), sharex=True)).ravel()
    if len(axes) != 3:
        raise ValueError("cycles: ax must be None or three Axes (y, force, activation)")
    if _is_figures(data):
        system = system or _systems(data)[0]
        curves = [(_tex(c["label"]),) + _style(c, i) + (t,)
                  for c, i, t in _controllers(data, "cycle", system)]
        if not curves:
            raise ValueError("cycles: no cycle table of system %r" % system)
        axes[0].set_title(system)
    else:
        curves = [(data.get("controller", "cycle"), BLUE, "-", data)]
    columns = (("y", "y [m]"), ("force", "F [N]"), ("a", "a [1]"))
    for label, colour, dash, table in curves:
        t = np.asarray(table["t"])
        stance = _stance_mask(table)
        edges = np.flatnonzero(np.diff(stance.astype(int)))
        for a, (key, _) in zip(axes, columns):
            values = np.asarray(table[key])
            a.plot(t, values, color=colour, linestyle=dash, lw=1.8, label=label)
            if len(edges):
                a.plot(t[edges + 1], values[edges + 1], "o", ms=4, mfc="white", mec=colour,
                       label="_nolegend_")
        if len(curves) == 1:
            for k, (start, stop) in enumerate(_runs(stance)):
                for a in axes:
                    a.axvspan(t[start], t[stop - 1], color="0.85", zorder=0,
                              label="stance" if (a is axes[0] and k == 0) else "_nolegend_")
    for a, (_, name) in zip(axes, columns):
        a.set_ylabel(name)
        a.grid(True, color="0.9")
    axes[-1].set_xlabel("t [s]")
    if len(curves) > 1:
        axes[0].plot([], [], "o", ms=4, mfc="white", mec="k", label="touch-down, take-off")
    _legend_beside(axes[0])
    return axes


# ------------------------------------------------------------------------------------ fig. 6
def _fixed_points(fixed):
    """(y, stable) arrays from return_map()'s list of dicts or a fixedpoints table."""
    if fixed is None:
        return np.array([]), np.array([], bool)
    if isinstance(fixed, dict):
        return np.asarray(fixed["y_star"], float), np.asarray(fixed["stable"]) > 0.5
    return (np.array([f["y"] for f in fixed], float),
            np.array([bool(f["stable"]) for f in fixed], bool))


def _draw_fixed_points(ax, ys, stable, labelled):
    for s, kw, name in ((True, dict(mfc=BLUE, mec=BLUE), "stable fixed point (filled)"),
                        (False, dict(mfc="none", mec=RED, mew=1.5),
                         "unstable fixed point (open)")):
        pick = stable == s
        if pick.any():
            ax.plot(ys[pick], ys[pick], "o", ms=7, zorder=5, linestyle="none",
                    label=name if name not in labelled else "_nolegend_", **kw)
            labelled.add(name)


def return_map(rm, ax=None, system=None, fixed_points=None, label=None):
    """Fig. 6: the apex return map y_{n+1} = P(y_n) with the diagonal, stable fixed points
    filled blue, unstable open red.

    `rm`: a hopper.return_map() result (y, next_apex, fixed_points), a returnmap table of
    hopper.figures() ({y, next_apex}; its fixedpoints table as `fixed_points`), or a whole
    hopper.figures() result with `system` (default: its first): a_S solid, a_H dashed.
    Returns the Axes; the map is its first line (xdata y, ydata next_apex).
    """
    ax = _axes(ax)
    labelled = set()
    if _is_figures(rm):
        system = system or _systems(rm)[0]
        curves = []
        for c, i, table in _controllers(rm, "returnmap", system):
            fixed = rm["tables"].get("data/fixedpoints_%s_%s.csv" % (system, c["controller"]))
            curves.append((table, fixed, _tex(c["label"])) + _style(c, i))
        if not curves:
            raise ValueError("return_map: no return-map table of system %r" % system)
        ax.set_title(system)
    else:
        fixed = rm.get("fixed_points") if fixed_points is None else fixed_points
        curves = [(rm, fixed, label or rm.get("controller", "P(y)"), "k", "-")]
    lo, hi = np.inf, -np.inf
    for table, fixed, name, colour, dash in curves:
        y, nxt = np.asarray(table["y"], float), np.asarray(table["next_apex"], float)
        ax.plot(y, nxt, color=colour, linestyle=dash, lw=1.8, label=name)
        lo, hi = min(lo, np.nanmin(y)), max(hi, np.nanmax(y))
    ax.plot([lo, hi], [lo, hi], color=GREY, lw=1, linestyle=(0, (4, 3)),
            label=r"$y_{n+1} = y_n$", zorder=1)
    for table, fixed, *_ in curves:
        _draw_fixed_points(ax, *_fixed_points(fixed), labelled)
    ax.set_xlabel(r"$y_n$ [m]")
    ax.set_ylabel(r"$y_{n+1}$ [m]")
    ax.grid(True, color="0.9")
    _legend_beside(ax)
    return ax


# ------------------------------------------------------------------------------------ fig. 7
def force_contraction(data, ax=None, system=None):
    """Fig. 7: muscle force [N] against contraction l0 - y [m] over the stance of the cycle.

    `data`: a hopper.simulate() result (its stance samples; l0 from its "system"), a loop
    table of hopper.figures() ({contraction, force}), or a whole hopper.figures() result with
    `system` (default: its first): a_S solid, a_H dashed. Returns the Axes.
    """
    ax = _axes(ax)
    if _is_figures(data):
        system = system or _systems(data)[0]
        curves = [(t["contraction"], t["force"], _tex(c["label"])) + _style(c, i)
                  for c, i, t in _controllers(data, "loop", system)]
        if not curves:
            raise ValueError("force_contraction: no loop table of system %r" % system)
        ax.set_title(system)
    elif "contraction" in data:
        curves = [(data["contraction"], data["force"], "F(l0 - y)", BLUE, "-")]
    else:
        stance = _stance_mask(data)
        l0 = _l0(data)
        curves = [(l0 - np.asarray(data["y"])[stance], np.asarray(data["force"])[stance],
                   data.get("controller", "stance"), BLUE, "-")]
    for x, f, name, colour, dash in curves:
        ax.plot(np.asarray(x), np.asarray(f), color=colour, linestyle=dash, lw=1.8, label=name)
    ax.set_xlabel(r"contraction $l_0 - y$ [m]")
    ax.set_ylabel("F [N]")
    ax.grid(True, color="0.9")
    _legend_beside(ax)
    return ax


# ------------------------------------------------------------------------------------ fig. 8
def hysteresis(data, ax=None):
    """Fig. 8: force against contraction over successive hops from a perturbed apex, each hop
    a line coloured from red (first) to blue (last).

    `data`: a hopper.figures() result (its hysteresis_above and hysteresis_below tables: two
    panels; `ax` None or two Axes) or one such table ({hop, contraction, force}; one Axes).
    Returns the Axes (an array of two for a figures() result). Line k holds hop k's samples.
    """
    plt = _mpl()
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    if _is_figures(data):
        tables = [(data["tables"].get("data/hysteresis_above.csv"), "start above $y^*$"),
                  (data["tables"].get("data/hysteresis_below.csv"), "start below $y^*$")]
        tables = [(t, name) for t, name in tables if t is not None]
        if not tables:
            raise ValueError("hysteresis: the figures result has no hysteresis table")
        axes = np.asarray(_axes(ax, (1, len(tables)), (11, 4.2))).ravel()
    else:
        tables = [(data, None)]
        axes = np.asarray([_axes(ax)]).ravel()
    cmap = LinearSegmentedColormap.from_list("hops", [RED, BLUE])
    hops = np.concatenate([np.asarray(t["hop"]) for t, _ in tables])
    norm = Normalize(hops.min(), max(hops.max(), hops.min() + 1))
    for a, (table, name) in zip(axes, tables):
        hop = np.asarray(table["hop"])
        x, f = np.asarray(table["contraction"]), np.asarray(table["force"])
        for k in np.unique(hop):
            pick = hop == k
            a.plot(x[pick], f[pick], color=cmap(norm(k)), lw=1.6)
        if name:
            a.set_title(name)
        a.set_xlabel(r"contraction $l_0 - y$ [m]")
        a.set_ylabel("F [N]")
        a.grid(True, color="0.9")
    mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    axes[0].figure.colorbar(mappable, ax=list(axes), label="hop",
                            ticks=np.unique(hops).astype(int))
    return axes if len(axes) > 1 else axes[0]


# ------------------------------------------------------------------------------------ fig. 9
def _legend_lines(text):
    """{index: label} of hopper.figures()'s lim_projection_legend text."""
    out = {}
    for line in (text or "").splitlines():
        head, _, label = line.partition(": ")
        if head.strip().isdigit():
            out[int(head)] = label
    return out


def lim_projection(data, ax=None, legend=None, l0=None, box=None):
    """Fig. 9: LIM1 and LIM2 of each controller as bars y* +- LIM around its periodic orbit y*
    [m] (the LIMs' Table 3 weights make them metres on y), the orbit a black tick, l0 dashed;
    a LIM at the edge of the LIM box (`box`, default TABLE3_BOX; LIM1's lower edge l0) is only
    a lower bound and drawn hatched.

    `data`: a hopper.figures() result, or its lim_projection table ({index, y_star, LIM1,
    LIM2, ...}) with `legend` (the "lim_projection_legend" text or {index: label}) and `l0`.
    Returns the Axes; its containers labelled LIM$_1$ and LIM$_2$ hold the bars in index order.
    """
    if _is_figures(data):
        legend = data.get("lim_projection_legend") if legend is None else legend
        l0 = _l0(data) if l0 is None else l0
        data = data["tables"]["data/lim_projection.csv"]
    names = _legend_lines(legend) if isinstance(legend, str) else dict(legend or {})
    l0 = 1.0 if l0 is None else float(l0)
    box = dict(TABLE3_BOX, **(box or {}))
    index = np.asarray(data["index"]).astype(int)
    y = np.asarray(data["y_star"], float)
    ax = _axes(ax, figsize=(max(6.0, 0.75 * len(index) + 3), 4.8))
    r1 = np.minimum(y - l0, box["y_hi"] - y)
    r2 = np.minimum.reduce([y, box["y_hi"] - y, np.full_like(y, -box["ta_lo"]),
                            np.full_like(y, box["ta_hi"])])
    for key, shift, colour, edge in (("LIM1", -0.12, BLUE, r1), ("LIM2", 0.12, RED, r2)):
        lim = np.asarray(data[key], float)
        bound = lim >= edge * (1 - 1e-9)
        bars = ax.bar(index + shift, 2 * lim, bottom=y - lim, width=0.2, color=colour,
                      alpha=0.45, edgecolor=colour, linewidth=1.2, label=key[:3] + "$_%s$" % key[3])
        for bar, b in zip(bars, bound):
            if b:
                bar.set_hatch("///")
                bar.set_facecolor("none")
        if bound.any():
            ax.bar([np.nan], [0], color="none", edgecolor=colour, hatch="///",
                   label=key[:3] + "$_%s$: a lower bound only (at the LIM box edge)" % key[3])
    ax.hlines(y, index - 0.27, index + 0.27, colors="k", lw=2, label="periodic orbit $y^*$")
    ax.axhline(l0, color=GREY, lw=1.2, linestyle="--", label="touch-down height $l_0$")
    ax.set_xticks(index)
    ax.set_xticklabels([_tex(names.get(i, str(i))) for i in index], rotation=35, ha="right")
    ax.set_xlim(index.min() - 0.6, index.max() + 0.6)
    ax.set_ylabel("y [m]")
    ax.grid(True, axis="y", color="0.9")
    _legend_beside(ax)
    return ax


# ----------------------------------------------------------------------------------- fig. 10
def _lim2_cases(fig_data):
    cases = []
    for key in fig_data["tables"]:
        m = re.match(r"data/lim2_(.+)_starts\.csv$", key)
        if m:
            cases.append(m.group(1))
    return cases


def lim_trajectories(fig_data, ax=None, cases=None):
    """Fig. 10: for each LIM2 case of hopper.figures(), the y-t_a plane with the LIM2 circle
    around the fixed point and the two starts (inside blue, just outside red), and beside it
    y(t) of the two trajectories.

    `fig_data`: a hopper.figures() result; `cases`: the "<system>_<controller>" names to draw
    (default: every lim2_*_starts table). LIM2 and y* are the controller's lim_projection row.
    `ax`: None or an array of (cases, 2) Axes. Returns that array.
    """
    cases = cases or _lim2_cases(fig_data)
    if not cases:
        raise ValueError("lim_trajectories: the figures result has no LIM2 trajectories")
    axes = np.asarray(_axes(ax, (len(cases), 2), (12, 4.6 * len(cases)),
                            gridspec_kw={"width_ratios": [1, 1.8]})).reshape(len(cases), 2)
    lims = fig_data["tables"].get("data/lim_projection.csv")
    by_key = {"%s_%s" % (c["system"], c["controller"]): (i, c)
              for i, c in enumerate(fig_data["controllers"])}
    for (plane, series), case in zip(axes, cases):
        t = fig_data["tables"]
        starts = t["data/lim2_%s_starts.csv" % case]
        inside, outside = t["data/lim2_%s_inside.csv" % case], t["data/lim2_%s_outside.csv" % case]
        i, c = by_key.get(case, (None, {"label": case, "system": ""}))
        y_star, lim2 = c.get("y_star"), None
        if lims is not None and i is not None:
            row = np.flatnonzero(np.asarray(lims["index"]).astype(int) == i)
            if len(row):
                y_star, lim2 = float(lims["y_star"][row[0]]), float(lims["LIM2"][row[0]])
        title = "%s %s" % (_tex(c["label"]), c["system"])
        if lim2 is not None:
            phi = np.linspace(0, 2 * np.pi, 200)
            plane.plot(y_star + lim2 * np.cos(phi), lim2 * np.sin(phi), "k", lw=1.3,
                       label="LIM$_2$ circle")
            title += ", LIM$_2$ = %.4f" % lim2
        if y_star is not None:
            plane.plot([y_star], [0], "k+", ms=12, mew=2, label="fixed point")
        inner = np.asarray(starts["inside"]) > 0.5
        plane.plot(starts["y"][inner], starts["ta"][inner], "o", color=BLUE, ms=7,
                   label="start inside")
        plane.plot(starts["y"][~inner], starts["ta"][~inner], "o", color=RED, ms=7,
                   label="start outside")
        if lim2 is not None:
            plane.set_xlim(y_star - 1.25 * lim2, y_star + 1.25 * lim2)
            plane.set_ylim(-1.25 * lim2, 1.25 * lim2)
        plane.set_title(title + ": the $y$-$t_a$ plane")
        plane.set_xlabel("y [m]")
        plane.set_ylabel("$t_a$ [s]")
        plane.grid(True, color="0.9")
        series.plot(inside["t"], inside["y"], color=BLUE, lw=1.6, label="from inside")
        series.plot(outside["t"], outside["y"], color=RED, lw=1.6, label="from outside")
        series.set_title("y(t)")
        series.set_xlabel("t [s]")
        series.set_ylabel("y [m]")
        series.grid(True, color="0.9")
        _legend_beside(series)
    return axes


# ----------------------------------------------------------------------------------- fig. 11
# The marker codes of the figures' pareto_<system>_markers tables.
_MARKERS = {0: ("o", BLUE, "$a_S$"), 1: ("s", RED, "$a_H$ ($P_H$ only)"),
            2: ("D", GREEN, "robust $a_H$"), 3: ("^", PURPLE, "paper-matched $a_H$"),
            4: ("*", "k", "paper $a_H$ at its Table 2 LIM$_2$")}


_LABEL = {"W_CE": "W$_{CE}$", "P_H": "$P_H$", "P_W": "$P_W$", "LIM2": "LIM$_2$",
          "LIM2_verified": "LIM$_2$ verified"}


def _front_table(front):
    if isinstance(front, dict) and isinstance(front.get("front"), dict):
        return front["front"]  # a hopper.pareto() result
    return front


def pareto(front, ax=None, x="P_H", y=None, c="W_CE", markers=None, norm=None, colorbar=True,
           logy=True, system=None):
    """Fig. 11: a Pareto front, `y` against `x`, every point coloured by `c` on one viridis
    scale (`norm`, a matplotlib Normalize shared by panels; default the front's range).

    `front`: a hopper.pareto() result or its "front" (arrays: measure keys), a figures pareto
    front table ({P_H, LIM2_verified, W_CE}) with its markers table as `markers` ({P_H,
    LIM2_verified, marker}: a_S, a_H, robust, paper-matched and the paper's a_H), or a whole
    hopper.figures() result with `system` (default: its first). `y` defaults to LIM2_verified
    if the front has it, else LIM2; log scale unless `logy=False`. Returns the Axes; its first
    collection is the front (offsets x, y; array c).
    """
    if _is_figures(front):
        system = system or next(s for s in _systems(front)
                                if "data/pareto_%s_front.csv" % s in front["tables"])
        markers = front["tables"].get("data/pareto_%s_markers.csv" % system)
        front = front["tables"]["data/pareto_%s_front.csv" % system]
        title = system
    else:
        title = None
    front = _front_table(front)
    if y is None:
        y = "LIM2_verified" if "LIM2_verified" in front else "LIM2"
    from matplotlib.colors import Normalize
    ax = _axes(ax)
    values = np.asarray(front[c], float)
    norm = norm or Normalize(np.nanmin(values), np.nanmax(values))
    points = ax.scatter(np.asarray(front[x]), np.asarray(front[y]), c=values, cmap="viridis",
                        norm=norm, s=22, zorder=3,
                        label="front member (colour: %s)" % _LABEL.get(c, c))
    if markers is not None:
        codes = np.asarray(markers["marker"]).astype(int)
        for code in np.unique(codes):
            shape, colour, name = _MARKERS.get(code, ("x", "k", str(code)))
            pick = codes == code
            ax.plot(np.asarray(markers[x])[pick], np.asarray(markers[y])[pick], shape,
                    color=colour, mec="k", ms=10 if shape == "*" else 8, zorder=4,
                    linestyle="none", label=name)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(_LABEL.get(x, x))
    ax.set_ylabel(_LABEL.get(y, y))
    if title:
        ax.set_title(title)
    ax.grid(True, color="0.9")
    if colorbar:
        unit = " [J]" if c == "W_CE" else ""
        ax.figure.colorbar(points, ax=ax, label=_LABEL.get(c, c) + unit)
    _legend_beside(ax)
    return ax


# ------------------------------------------------------------------------------------ basins
def basin(b, ax=None, radius=None):
    """A basin of attraction: hopper.basin()'s converged grid (converging starts dark) over its
    plane (y-t_a, y-ydot or y), the fixed point (y*, 0) a red cross, and, with `radius` (e.g.
    the LIM2), the circle of that radius around it. Returns the Axes; its image's array is
    `converged` (row j the second axis' j-th value, column i y[i]).
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    ax = _axes(ax)
    converged = np.asarray(b["converged"])
    y = np.asarray(b["y"], float)
    second = "ta" if "ta" in b else ("ydot" if "ydot" in b else None)
    v = np.asarray(b[second], float) if second else np.array([0.0])

    def edges(a):
        if len(a) < 2:
            return a[0] - 0.5, a[0] + 0.5
        d = (a[-1] - a[0]) / (len(a) - 1)
        return a[0] - d / 2, a[-1] + d / 2

    ax.imshow(converged, origin="lower", aspect="auto", interpolation="nearest",
              extent=edges(y) + edges(v), cmap=ListedColormap(["#f0f0f0", "#3b518b"]),
              vmin=0, vmax=1)
    handles = [Patch(color="#3b518b", label="converges"), Patch(color="#f0f0f0", ec="0.6",
                                                               label="does not")]
    if "y_star" in b:
        (star,) = ax.plot([b["y_star"]], [0.0], "x", color=RED, ms=10, mew=2.5,
                          label="fixed point $y^*$")
        handles.append(star)
        if radius is not None:
            phi = np.linspace(0, 2 * np.pi, 200)
            (circle,) = ax.plot(b["y_star"] + radius * np.cos(phi), radius * np.sin(phi),
                                color=RED, lw=1.3, label="radius %.4g" % radius)
            handles.append(circle)
    ax.set_xlabel("y [m]")
    ax.set_ylabel({"ta": "$t_a$ [s]", "ydot": r"$\dot y$ [m/s]"}.get(second, ""))
    if second is None:
        ax.set_yticks([])
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0,
              fontsize="small")
    return ax


# ------------------------------------------------------------------------------ continuation
def bifurcation(branch, ax=None, y="y_star"):
    """The bifurcation diagram of hopper.continuation(): `y` (y_star [m], floquet, period)
    against the varied parameter along every branch, stable stretches solid, unstable dashed,
    folds black diamonds and period doublings black triangles. Returns the Axes; its lines
    partition each branch (a stretch ends at the first point of the next).
    """
    ax = _axes(ax)
    table = branch["table"]
    parameter = branch.get("parameter") or next(
        k for k in table if k not in ("branch", "point", "y_star", "floquet", "period",
                                      "stable") and not k.startswith("LIM"))
    p = np.asarray(table[parameter], float)
    v = np.asarray(table[y], float)
    stable = np.asarray(table["stable"]).astype(bool)
    ids = np.asarray(table["branch"]).astype(int)
    labelled = set()
    for b in np.unique(ids):
        rows = np.flatnonzero(ids == b)
        rows = rows[np.argsort(np.asarray(table["point"])[rows], kind="stable")]
        start = 0
        for k in range(1, len(rows) + 1):
            if k == len(rows) or stable[rows[k]] != stable[rows[start]]:
                seg = rows[start:min(k + 1, len(rows))]
                s = bool(stable[rows[start]])
                name = "stable" if s else "unstable"
                ax.plot(p[seg], v[seg], color=BLUE if s else RED, lw=1.8,
                        linestyle="-" if s else "--",
                        label=name if name not in labelled else "_nolegend_")
                labelled.add(name)
                start = k
    shapes = {"fold": ("D", "fold"), "period_doubling": ("v", "period doubling")}
    for event in branch.get("bifurcations", []):
        shape, name = shapes.get(event.get("type"), ("o", str(event.get("type"))))
        if y in event:
            ax.plot([event["value"]], [event[y]], shape, color="k", ms=8, zorder=5,
                    linestyle="none", label=name if name not in labelled else "_nolegend_")
            labelled.add(name)
    ax.set_xlabel(parameter + {"Fmax": " [N]", "l0": " [m]", "m": " [kg]", "lopt": " [m]",
                               "vmax": " [m/s]", "g": " [m/s²]"}.get(parameter, ""))
    ax.set_ylabel({"y_star": "$y^*$ [m]", "floquet": r"Floquet multiplier $\mu$",
                   "period": "period [s]"}.get(y, y))
    ax.grid(True, color="0.9")
    _legend_beside(ax)
    return ax


# ------------------------------------------------------------------------------ all figures
def _grid(systems, title, ncols=3, size=(4.6, 3.6)):
    plt = _mpl()
    nrows = -(-len(systems) // ncols) if len(systems) > 1 else 1
    ncols = min(ncols, len(systems))
    fig, axes = plt.subplots(nrows, ncols, figsize=(size[0] * ncols, size[1] * nrows + 1.2),
                             squeeze=False)
    for a in axes.ravel()[len(systems):]:
        a.set_visible(False)
    fig.suptitle(title)
    fig.subplots_adjust(hspace=0.5, wspace=0.35)
    return fig, axes.ravel()


def _key_from(axes):
    seen, handles = set(), []
    for a in axes:
        for h, name in zip(*a.get_legend_handles_labels()):
            if name not in seen:
                seen.add(name)
                handles.append(h)
        if a.get_legend():
            a.get_legend().remove()
    return handles


def all_figures(fig_data):
    """Every figure of a hopper.figures() result: {"fig5": Figure, ..., "fig11": Figure}
    (figures 5-10 for the figures of profile files, which have no Pareto fronts; a figure
    whose tables are missing is left out). Each figure has one key below its panels."""
    plt = _mpl()
    from matplotlib.colors import Normalize
    tables = fig_data["tables"]
    systems = _systems(fig_data)
    out = {}

    with_cycles = [s for s in systems if _controllers(fig_data, "cycle", s)]
    if with_cycles:
        fig, axes = plt.subplots(3, len(with_cycles), figsize=(3.6 * len(with_cycles) + 1, 8),
                                 squeeze=False, sharex="col")
        for k, s in enumerate(with_cycles):
            cycles(fig_data, ax=axes[:, k], system=s)
            if k:
                for a in axes[:, k]:
                    a.set_ylabel("")
        fig.suptitle("Periodic hopping cycles")
        _legend_below(fig, _key_from(axes.ravel()))
        out["fig5"] = fig

    for name, kind, draw, title in (("fig6", "returnmap", return_map, "Apex return maps"),
                                    ("fig7", "loop", force_contraction,
                                     "Force against contraction on the periodic orbit")):
        these = [s for s in systems if _controllers(fig_data, kind, s)]
        if these:
            fig, axes = _grid(these, title)
            for a, s in zip(axes, these):
                draw(fig_data, ax=a, system=s)
            _legend_below(fig, _key_from(axes[:len(these)]))
            out[name] = fig

    if "data/hysteresis_above.csv" in tables or "data/hysteresis_below.csv" in tables:
        axes = hysteresis(fig_data)
        axes = np.atleast_1d(axes)
        axes[0].figure.suptitle("Successive cycles from a perturbed apex")
        out["fig8"] = axes[0].figure

    if "data/lim_projection.csv" in tables:
        ax = lim_projection(fig_data)
        ax.set_title("LIM$_1$ and LIM$_2$ projected on y around the periodic orbit $y^*$")
        ax.figure.subplots_adjust(right=0.62, bottom=0.3)
        out["fig9"] = ax.figure

    if _lim2_cases(fig_data):
        axes = lim_trajectories(fig_data)
        fig = axes.ravel()[0].figure
        fig.suptitle("Trajectories started inside and just outside the LIM$_2$ circle")
        fig.subplots_adjust(hspace=0.4)
        _legend_below(fig, _key_from(axes.ravel()), bottom=0.1)
        out["fig10"] = fig

    fronts = [s for s in systems if "data/pareto_%s_front.csv" % s in tables]
    if fronts:
        values = np.concatenate([np.asarray(tables["data/pareto_%s_front.csv" % s]["W_CE"])
                                 for s in fronts])
        norm = Normalize(np.nanmin(values), np.nanmax(values))
        fig, axes = _grid(fronts, "Height against verified robustness: the fronts (colour: "
                          "W$_{CE}$, one scale for all panels) and every controller")
        for a, s in zip(axes, fronts):
            pareto(fig_data, ax=a, system=s, norm=norm, colorbar=False)
        fig.subplots_adjust(right=0.88)
        cax = fig.add_axes([0.91, 0.2, 0.015, 0.65])
        fig.colorbar(axes[0].collections[0], cax=cax, label="W$_{CE}$ [J]")
        _legend_below(fig, _key_from(axes[:len(fronts)]))
        out["fig11"] = fig
    return out
