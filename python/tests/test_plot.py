"""hopper.plot draws from what the calls return: every function runs on real results (small
grids, few points) and its artists carry those numbers; `import hopper` needs no matplotlib."""

import os
import subprocess
import sys

import numpy as np
import pytest

import hopper

plt = pytest.importorskip("matplotlib.pyplot", reason="python3-matplotlib is not installed")
P = hopper.plot


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def fig_data():
    return hopper.figures()


@pytest.fixture(scope="module")
def design(hill):
    return hopper.symmetric(hill)


def lines_with(ax, x, y):
    """The lines of ax whose data is (x, y)."""
    return [l for l in ax.get_lines()
            if len(l.get_xdata()) == len(x) and np.array_equal(l.get_xdata(), x, equal_nan=True)
            and np.array_equal(l.get_ydata(), y, equal_nan=True)]


def legend_outside(ax):
    """The legend of ax lies beside the axes, not over the data."""
    box = ax.get_legend().get_window_extent(ax.figure.canvas.get_renderer())
    return box.x0 >= ax.get_window_extent().x1


def test_import_hopper_does_not_import_matplotlib():
    code = ("import sys, hopper; assert 'matplotlib' not in sys.modules; import hopper.plot; "
            "assert 'matplotlib' not in sys.modules; hopper.plot.cycles; print('ok')")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ), timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr
    assert hopper.plot.__name__ == "hopper.plot"


def test_cycles_of_a_simulation(hill, design):
    sim = hopper.simulate(hill, design["profile"], hops=2)
    axes = P.cycles(sim)
    assert len(axes) == 3
    for ax, key in zip(axes, ("y", "force", "a")):
        assert lines_with(ax, sim["t"], sim[key]), key
    # The stance phase is shaded: one span per stance.
    spans = [p for p in axes[0].patches]
    assert len(spans) == 2
    assert legend_outside(axes[0])


def test_cycles_of_the_figures(fig_data):
    axes = P.cycles(fig_data, system="hill-hill")
    for c in ("sym", "asym", "robust", "paper"):
        table = fig_data["tables"]["data/cycle_hill-hill_%s.csv" % c]
        assert lines_with(axes[1], table["t"], table["force"]), c


def test_return_map(design, hill):
    rm = hopper.return_map(hill, design["profile"], points=40)
    ax = P.return_map(rm)
    first = ax.get_lines()[0]
    np.testing.assert_array_equal(first.get_xdata(), rm["y"])
    np.testing.assert_array_equal(first.get_ydata(), rm["next_apex"])
    stable = [l for l in ax.get_lines() if l.get_label().startswith("stable fixed")]
    assert len(stable) == 1 and stable[0].get_markerfacecolor() == P.BLUE
    np.testing.assert_allclose(stable[0].get_xdata(), [rm["fixed_points"][0]["y"]])
    assert legend_outside(ax)


def test_return_map_of_the_figures_marks_unstable_points_open(fig_data):
    ax = P.return_map(fig_data, system="constant-linear")
    table = fig_data["tables"]["data/returnmap_constant-linear_sym.csv"]
    assert lines_with(ax, table["y"], table["next_apex"])
    unstable = [l for l in ax.get_lines() if l.get_label().startswith("unstable")]
    assert unstable and unstable[0].get_markerfacecolor() == "none"
    assert unstable[0].get_markeredgecolor() == P.RED


def test_force_contraction(fig_data, hill, design):
    ax = P.force_contraction(fig_data, system="linear-hill")
    for c in ("sym", "asym"):
        t = fig_data["tables"]["data/loop_linear-hill_%s.csv" % c]
        assert lines_with(ax, t["contraction"], t["force"]), c
    sim = hopper.simulate(hill, design["profile"], hops=1)
    ax = P.force_contraction(sim)
    stance = sim["phase"] == "stance"
    assert lines_with(ax, 1.0 - sim["y"][stance], sim["force"][stance])


def test_hysteresis(fig_data):
    axes = P.hysteresis(fig_data)
    assert len(axes) == 2
    table = fig_data["tables"]["data/hysteresis_above.csv"]
    lines = axes[0].get_lines()
    assert len(lines) == len(np.unique(table["hop"]))
    np.testing.assert_array_equal(np.concatenate([l.get_xdata() for l in lines]),
                                  table["contraction"])
    np.testing.assert_array_equal(np.concatenate([l.get_ydata() for l in lines]),
                                  table["force"])


def test_lim_projection(fig_data):
    ax = P.lim_projection(fig_data)
    table = fig_data["tables"]["data/lim_projection.csv"]
    n = len(table["index"])
    bars = {c.get_label(): list(c) for c in ax.containers}
    lim1, lim2 = bars["LIM$_1$"], bars["LIM$_2$"]
    assert len(lim1) == len(lim2) == n
    np.testing.assert_allclose([b.get_height() for b in lim1], 2 * table["LIM1"])
    np.testing.assert_allclose([b.get_y() for b in lim2], table["y_star"] - table["LIM2"])
    # LIM1 at l0 (the LIM box edge: y* - LIM1 = l0) is hatched, as `hopper figures` draws it.
    hatched = [i for i, b in enumerate(lim1) if b.get_hatch()]
    at_edge = np.flatnonzero(table["LIM1"] >= (table["y_star"] - 1.0) * (1 - 1e-9))
    assert hatched == list(at_edge) and hatched
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels[0] == "$a_S$ constant-linear" and len(labels) == n
    assert legend_outside(ax)


def test_lim_trajectories(fig_data):
    axes = P.lim_trajectories(fig_data)
    assert axes.shape == (2, 2)
    inside = fig_data["tables"]["data/lim2_linear-hill_sym_inside.csv"]
    outside = fig_data["tables"]["data/lim2_linear-hill_sym_outside.csv"]
    row = next(r for r in axes if lines_with(r[1], inside["t"], inside["y"]))
    assert lines_with(row[1], outside["t"], outside["y"])
    circle = next(l for l in row[0].get_lines() if l.get_label() == "LIM$_2$ circle")
    lims = fig_data["tables"]["data/lim_projection.csv"]
    lim2 = lims["LIM2"][8]  # index 8: a_S linear-hill (the legend's order)
    assert "8: a_S linear-hill" in fig_data["lim_projection_legend"]
    np.testing.assert_allclose(np.ptp(circle.get_xdata()), 2 * lim2, rtol=1e-3)


def test_pareto_of_the_figures_and_of_a_search(fig_data, hill):
    ax = P.pareto(fig_data, system="hill-hill")
    front = fig_data["tables"]["data/pareto_hill-hill_front.csv"]
    points = ax.collections[0]
    np.testing.assert_array_equal(points.get_offsets()[:, 0], front["P_H"])
    np.testing.assert_array_equal(points.get_offsets()[:, 1], front["LIM2_verified"])
    np.testing.assert_array_equal(points.get_array(), front["W_CE"])
    assert points.get_cmap().name == "viridis" and ax.get_yscale() == "log"
    result = hopper.pareto(hill, population=8, generations=1, seeds=False)
    ax = P.pareto(result, y="W_CE", logy=False)
    np.testing.assert_array_equal(ax.collections[0].get_offsets()[:, 1], result["front"]["W_CE"])


def test_all_figures_share_one_w_ce_scale(fig_data):
    figs = P.all_figures(fig_data)
    assert sorted(figs) == ["fig10", "fig11", "fig5", "fig6", "fig7", "fig8", "fig9"]
    from matplotlib.collections import PathCollection
    fronts = [c for a in figs["fig11"].axes for c in a.collections if isinstance(c, PathCollection)]
    assert len(fronts) == 6
    assert len({(c.norm.vmin, c.norm.vmax) for c in fronts}) == 1
    everything = np.concatenate([fig_data["tables"][k]["W_CE"] for k in fig_data["tables"]
                                 if k.endswith("_front.csv")])
    assert fronts[0].norm.vmin == everything.min() and fronts[0].norm.vmax == everything.max()
    # One key per figure, below the panels.
    for name in ("fig5", "fig6", "fig7", "fig10", "fig11"):
        assert len(figs[name].legends) == 1, name
        assert not any(a.get_legend() for a in figs[name].axes), name
    for fig in figs.values():
        fig.canvas.draw()


def test_all_figures_of_an_own_profile(tmp_path, hill, design):
    path = str(tmp_path / "sym.json")
    design["profile"].save(path)
    figs = P.all_figures(hopper.figures(path))
    assert "fig11" not in figs and {"fig5", "fig6", "fig7", "fig9", "fig10"} <= set(figs)


def test_basin(hill, design):
    b = hopper.basin(hill, design["profile"], grid=(15, 11))
    ax = P.basin(b, radius=0.05)
    image = ax.get_images()[0]
    np.testing.assert_array_equal(image.get_array(), b["converged"])
    assert image.get_array().shape == (11, 15)
    star = next(l for l in ax.get_lines() if l.get_label().startswith("fixed point"))
    np.testing.assert_allclose(star.get_xdata(), [b["y_star"]])
    assert legend_outside(ax)
    line = hopper.basin(hill, design["profile"], plane="y", grid=21)
    ax = P.basin(line)
    np.testing.assert_array_equal(ax.get_images()[0].get_array(), line["converged"])


def test_bifurcation():
    branch = hopper.continuation(hopper.System(), vary="Fmax")
    ax = P.bifurcation(branch)
    table = branch["table"]
    solid = [l for l in ax.get_lines() if l.get_linestyle() == "-"]
    dashed = [l for l in ax.get_lines() if l.get_linestyle() == "--"]
    assert solid and dashed
    # Every branch point is on a line, stable ones on solid lines, unstable on dashed ones.
    for lines, stable in ((solid, True), (dashed, False)):
        pick = table["stable"].astype(bool) == stable
        drawn = np.concatenate([l.get_xdata() for l in lines])
        assert set(table["Fmax"][pick]) <= set(drawn)
    folds = [l for l in ax.get_lines() if l.get_label() == "fold"]
    fold = next(b for b in branch["bifurcations"] if b["type"] == "fold")
    assert folds and folds[0].get_xdata()[0] == fold["value"]
    assert folds[0].get_ydata()[0] == fold["y_star"]
    assert legend_outside(ax)


def test_plots_draw_on_given_axes(fig_data, hill, design):
    fig, axes = plt.subplots(2, 3)
    assert P.return_map(fig_data, ax=axes[0, 0]) is axes[0, 0]
    assert P.basin(hopper.basin(hill, design["profile"], grid=(9, 9)), ax=axes[0, 1]) is axes[0, 1]
    assert P.lim_projection(fig_data, ax=axes[0, 2]) is axes[0, 2]
    got = P.cycles(fig_data, ax=[axes[1, 0], axes[1, 1], axes[1, 2]])
    assert list(got) == [axes[1, 0], axes[1, 1], axes[1, 2]]
    with pytest.raises(ValueError, match="three Axes"):
        P.cycles(fig_data, ax=axes[0, :2])
