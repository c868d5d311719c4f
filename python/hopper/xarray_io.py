"""A sweep's tidy table (hopper.sweep: one row per fixed point of a grid point) as an
xarray.Dataset over the grid, and as a netCDF file (docs/python.md, "hopper.to_xarray").

xarray (Debian: python3-xarray) is imported when a function is called, so `import hopper`
does not need it; netCDF files need netCDF4 (python3-netcdf4) as well.
"""

import json
import math
from numbers import Integral, Real

import numpy as np

# Table keys that are not data variables: the grid point's index and the fixed point's
# index become the Dataset's layout (the grid's coordinates and the fixed_point dimension).
_LAYOUT = ("point", "fixed_point")


def _xarray():
    try:
        import xarray
    except ImportError as e:  # a clear message instead of a bare ModuleNotFoundError
        raise ImportError("hopper.to_xarray needs xarray (Debian: apt-get install "
                          "python3-xarray; netCDF files also python3-netcdf4)") from e
    return xarray


def _attribute(value):
    """A netCDF-safe attribute: a str, int or float as it is; anything else (None, a bool,
    a list, a dict) as its JSON text."""
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, str):
        return value
    if isinstance(value, Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value)
    return json.dumps(value, sort_keys=True, default=_jsonable)


def _jsonable(value):
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        return value.tolist()
    return repr(value)


def _grid(result):
    """[(name, points)] of the sweep's axes, from its options."""
    if not isinstance(result, dict) or not isinstance(result.get("table"), dict):
        raise ValueError("to_xarray: expected the dict hopper.sweep returns (with a 'table')")
    try:
        axes = [(str(a["name"]), int(a["points"])) for a in result["options"]["axes"]]
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError("to_xarray: the result has no options.axes (is it hopper.sweep's?)") \
            from e
    if not 1 <= len(axes) <= 2:
        raise ValueError("to_xarray: a sweep over one or two parameters, not %d" % len(axes))
    return axes


def to_xarray(sweep_result, *, fixed_point=None):
    """to_xarray(sweep_result: dict, *, fixed_point: Optional[int] = None) -> object

The dict hopper.sweep returns as an xarray.Dataset over its grid (xarray imported on the
call: python3-xarray). Dimensions: the swept parameters in grid order (coordinates: their
values at the grid points, with the unit as attrs["units"]), then "fixed_point" (0 .. the
most fixed points any grid point has - 1; they are ascending in y* within a point). Data
variables, of shape (axis 1, [axis 2,] fixed_point): y_star [m] and every measure column
(float, NaN where the grid point has no such fixed point or the measure was not computed),
stable (bool, False there) and status (str, "" there); of the grid's shape: point (the grid
index k, row-major) and n_fixed_points. Units as each variable's attrs["units"] where the
result gives one (result["units"]). fixed_point=i keeps the i-th fixed point of every grid
point only (no fixed_point dimension: every variable has the grid's shape). Attrs: the
result's other keys (sweep fingerprint, points, rows, points_without_orbit, options,
columns, provenance), strings and numbers as they are, the rest as JSON text, so
ds.to_netcdf(path) writes it. Raises ValueError for a dict that is not a sweep's and
ImportError without xarray.
"""
    xr = _xarray()
    axes = _grid(sweep_result)
    table = sweep_result["table"]
    units = sweep_result.get("units") or {}
    names = [n for n, _ in axes]
    shape = tuple(p for _, p in axes)
    size = math.prod(shape)
    point = np.asarray(table["point"], dtype=np.int64)
    slot = np.asarray(table["fixed_point"], dtype=np.int64)
    if point.size and (point.min() < 0 or point.max() >= size):
        raise ValueError("to_xarray: a row's point lies outside the %s grid" %
                         "x".join(map(str, shape)))
    has = slot >= 0
    count = np.bincount(point[has], minlength=size) if point.size else np.zeros(size, int)
    slots = max(1, int(count.max()) if count.size else 0)

    # The grid coordinates: each axis's value at its grid index, read off the rows.
    index = np.unravel_index(point, shape) if point.size else [np.array([], int)] * len(axes)
    coords = {}
    for d, (name, n) in enumerate(axes):
        values = np.full(n, np.nan)
        values[index[d]] = np.asarray(table[name], dtype=float)
        coords[name] = (name, values, {"units": units[name]} if units.get(name, "-") != "-"
                        else {})
    coords["fixed_point"] = ("fixed_point", np.arange(slots, dtype=np.int64))

    dims = tuple(names) + ("fixed_point",)
    flat = (point * slots + np.where(has, slot, 0))[has]  # a fixed point's cell
    variables = {}
    for key, column in table.items():
        if key in _LAYOUT or key in names:
            continue
        column = np.asarray(column)
        if column.dtype.kind == "b":
            data = np.zeros(size * slots, dtype=bool)
        elif column.dtype.kind in "iuf":
            data = np.full(size * slots, np.nan)
        else:  # text: the status
            data = np.full(size * slots, "", dtype=object)
            column = column.astype(object)
        data[flat] = column[has]
        if key == "status":  # a point without any fixed point: its status in slot 0
            none = ~has
            data[point[none] * slots] = column[none]
        attrs = {"units": units[key]} if units.get(key, "-") != "-" else {}
        variables[key] = (dims, data.reshape(shape + (slots,)), attrs)
    variables["point"] = (tuple(names), np.arange(size, dtype=np.int64).reshape(shape),
                          {"long_name": "grid point index k (row-major)"})
    variables["n_fixed_points"] = (tuple(names), count.reshape(shape),
                                   {"long_name": "fixed points found at the grid point"})

    attrs = {key: _attribute(value) for key, value in sweep_result.items()
             if key not in ("table", "units")}
    ds = xr.Dataset(variables, coords=coords, attrs=attrs)
    if fixed_point is not None:
        if isinstance(fixed_point, bool) or not isinstance(fixed_point, Integral):
            raise ValueError("to_xarray: fixed_point must be None or an index 0, 1, ...")
        if not 0 <= fixed_point < slots:
            raise ValueError("to_xarray: fixed_point %d, but the grid points have at most %d"
                             % (fixed_point, slots))
        ds = ds.isel(fixed_point=int(fixed_point))
        ds.attrs["selected_fixed_point"] = int(fixed_point)
    return ds


def to_netcdf(sweep_result, path, *, fixed_point=None):
    """to_netcdf(sweep_result: dict, path: object, *, fixed_point: Optional[int] = None) -> object

Writes hopper.to_xarray(sweep_result, fixed_point=fixed_point) to the netCDF file `path`
(xarray with netCDF4: python3-xarray, python3-netcdf4) and returns the Dataset; read it
back with xarray.open_dataset(path).
"""
    ds = to_xarray(sweep_result, fixed_point=fixed_point)
    ds.to_netcdf(path)
    return ds
