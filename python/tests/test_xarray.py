"""hopper.to_xarray / hopper.to_netcdf: a sweep's tidy table as an xarray.Dataset over its
grid (the swept parameters as coordinates, one variable per result column, NaN where a grid
point has no such fixed point) and as a netCDF file that reads back to the same values. A
small 2-D grid on constant-linear with a coarse fixed-point scan: 3 x 2 points, the first
Fmax too weak for an a_S (no_controller), the others with two fixed points each."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import hopper
from conftest import BUILD_DIR, CLI, SOURCE_DIR

xr = pytest.importorskip("xarray", reason="xarray missing (Debian: python3-xarray)")

FMAX = (300.0, 2500.0, 3)
MASS = (75.0, 85.0, 2)
GRID = ["Fmax=%g:%g:%d" % FMAX, "m=%g:%g:%d" % MASS]


def needs_netcdf():
    try:
        import netCDF4  # noqa: F401
    except ImportError:
        pytest.skip("netCDF4 missing (Debian: python3-netcdf4)")


@pytest.fixture(scope="module")
def result():
    return hopper.sweep(hopper.System("constant", "linear"), GRID, scan_points=20)


@pytest.fixture(scope="module")
def ds(result):
    return hopper.to_xarray(result)


def test_the_grid_is_the_datasets_coordinates(result, ds):
    assert list(ds.sizes) == ["Fmax", "m", "fixed_point"]
    np.testing.assert_array_equal(ds["Fmax"].values, np.linspace(*FMAX))
    np.testing.assert_array_equal(ds["m"].values, np.linspace(*MASS))
    np.testing.assert_array_equal(ds["Fmax"].values, np.unique(result["table"]["Fmax"]))
    np.testing.assert_array_equal(ds["m"].values, np.unique(result["table"]["m"]))
    assert ds.sizes["fixed_point"] == 2
    assert ds["Fmax"].attrs["units"] == "N" and ds["m"].attrs["units"] == "kg"
    assert ds["y_star"].attrs["units"] == "m" and ds["W_CE"].attrs["units"] == "J"
    assert ds["floquet"].attrs["units"] == "1" and "units" not in ds["status"].attrs
    for name in result["columns"]:  # the CSV's: the layout (point, fixed_point) aside
        if name not in ("Fmax", "m", "point", "fixed_point"):
            assert ds[name].dims == ("Fmax", "m", "fixed_point"), name
    assert ds["point"].dims == ("Fmax", "m")
    np.testing.assert_array_equal(ds["point"].values, [[0, 1], [2, 3], [4, 5]])


def test_every_row_is_its_grid_cell(result, ds):
    table = result["table"]
    numeric = [c for c in result["columns"]
               if c not in ("Fmax", "m", "point", "fixed_point", "stable", "status")]
    failed = 0
    for r in range(result["rows"]):
        i, j = divmod(int(table["point"][r]), MASS[2])
        assert ds["Fmax"].values[i] == table["Fmax"][r] and ds["m"].values[j] == table["m"][r]
        f = int(table["fixed_point"][r])
        if f < 0:  # a grid point without orbit: every cell NaN, its status in slot 0
            failed += 1
            for c in numeric:
                assert np.isnan(ds[c].values[i, j]).all(), c
            assert ds["status"].values[i, j, 0] == table["status"][r]
            assert ds["n_fixed_points"].values[i, j] == 0
            continue
        for c in numeric:
            a, b = ds[c].values[i, j, f], table[c][r]
            assert a == b or (np.isnan(a) and np.isnan(b)), (c, r)
        assert ds["stable"].values[i, j, f] == table["stable"][r]
        assert ds["status"].values[i, j, f] == table["status"][r]
    assert failed == result["points_without_orbit"] == 2  # Fmax = 300 N: no a_S
    assert int(ds["n_fixed_points"].sum()) == result["rows"] - failed


def test_the_results_record_is_the_datasets_attrs(result, ds):
    assert ds.attrs["sweep"] == result["sweep"]
    assert ds.attrs["points"] == result["points"] == 6
    assert ds.attrs["rows"] == result["rows"]
    assert json.loads(ds.attrs["options"]) == result["options"]
    assert json.loads(ds.attrs["columns"]) == result["columns"]
    provenance = json.loads(ds.attrs["provenance"])
    assert provenance["call"] == "hopper.sweep" and provenance["arguments"]["grid"] == GRID
    assert provenance["version"] == hopper.__version__
    for value in ds.attrs.values():
        assert isinstance(value, (str, int, float)), value


def test_the_units_are_the_csvs(result, tmp_path):
    out = tmp_path / "sweep.csv"
    subprocess.run([CLI, "-q", "sweep", "--fl", "constant", "--fv", "linear", "--grid",
                    GRID[0], "--grid", GRID[1], "--scan-points", "20", "--out", str(out)],
                   check=True, capture_output=True, timeout=300)
    line = out.read_text().splitlines()[0]
    assert line.startswith("# units: ")
    csv_units = dict(u.split("=", 1) for u in line[len("# units: "):].split(", "))
    assert csv_units == result["units"]


def test_one_fixed_point_and_one_axis(result):
    one = hopper.to_xarray(result, fixed_point=1)
    assert one["y_star"].dims == ("Fmax", "m") and one.attrs["selected_fixed_point"] == 1
    np.testing.assert_array_equal(one["y_star"].values, result_cells(result, 1))
    with pytest.raises(ValueError, match="fixed_point 2"):
        hopper.to_xarray(result, fixed_point=2)
    line = hopper.sweep(hopper.System("constant", "linear"), "Fmax=2000:2500:3", scan_points=20)
    d = hopper.to_xarray(line)
    assert list(d.sizes) == ["Fmax", "fixed_point"]
    np.testing.assert_array_equal(d["Fmax"].values, [2000.0, 2250.0, 2500.0])
    with pytest.raises(ValueError, match="hopper.sweep"):
        hopper.to_xarray({"rows": 1})


def result_cells(result, f):
    """y_star of fixed point f at every grid cell, from the rows (NaN where there is none)."""
    cells = np.full((FMAX[2], MASS[2]), np.nan)
    t = result["table"]
    for r in range(result["rows"]):
        if t["fixed_point"][r] == f:
            cells[divmod(int(t["point"][r]), MASS[2])] = t["y_star"][r]
    return cells


def test_the_netcdf_file_reads_back_the_same(result, ds, tmp_path):
    needs_netcdf()
    path = tmp_path / "sweep.nc"
    written = hopper.to_netcdf(result, path)
    xr.testing.assert_identical(written, ds)
    with xr.open_dataset(path) as back:
        back = back.load()
    xr.testing.assert_identical(back, ds)  # values, coordinates, units and attrs
    assert back["stable"].dtype == bool and back["status"].values[0, 0, 0] == "no_controller"
    assert json.loads(back.attrs["options"]) == result["options"]


def test_import_hopper_does_not_import_xarray():
    code = "import sys, hopper; assert 'xarray' not in sys.modules; print('ok')"
    env = dict(os.environ, PYTHONPATH=os.environ.get("PYTHONPATH",
                                                     os.path.join(BUILD_DIR, "python")))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=env, cwd=SOURCE_DIR, timeout=60)
    assert p.stdout.strip() == "ok", p.stderr
