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
proven_lim, proof_check, basin, ga, pareto, sweep, merge, continuation (alias continue_), compare, load_profile, save_profile,
tabulated, nodal, constant, to_xarray, to_netcdf (a sweep as an xarray.Dataset / netCDF file);
Problem (the search problem for your own optimiser). Units: SI, in the key names where they are not
the measure keys (y_max [m], frequency [Hz], period [s], W_CE [J]). Bad input raises
ValueError (hopper.InputError), a computation that cannot deliver RuntimeError
(hopper.ComputationError). Long calls release the GIL; Ctrl-C raises KeyboardInterrupt.
Every dict result carries "provenance": version, commit, time, the call and its arguments.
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
    merge,
    nodal,
    pareto,
    proof_check,
    proven_lim,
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
    "merge",
    "nodal",
    "pareto",
    "proof_check",
    "proven_lim",
    "return_map",
    "save_profile",
    "simulate",
    "sweep",
    "symmetric",
    "tabulated",
    "verified_lim",
]


# Every result says what produced it, as every file and --json document of the CLI does: the
# library's provenance block (tool, version, commit, written_utc) with the call and its
# arguments, defaults included (docs/python.md, "Provenance"). The wrapper also gives each
# call a real inspect.signature, read from the signature line pybind11 puts atop its docstring.
import ast as _ast
import functools as _functools
import inspect as _inspect
import os as _os

from . import _core
from . import results  # noqa: E402 (the TypedDicts of the dict results)

import types as _types

# A package installed by pip (`pip install --no-build-isolation .`, setup.py) carries the
# committed baselines and fronts beside itself, in hopper/data/{activations,fronts}: the
# library looks there after $HOPPER_DATA and ./results, before an install prefix and the
# source tree (include/hopper/experiments/data_dirs.hpp; `hopper._core._data_dir()` answers
# the lookup). The build tree's package has no data/ folder, so nothing changes there.
_DATA = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "data")
if _os.path.isdir(_DATA):
    _core._set_package_data_dir(_DATA)

# Every module-level function of the extension (not the classes, not the alias continue_).
_RECORDED = tuple(n for n in __all__ if n != "continue_" and
                  isinstance(getattr(_core, n), _types.BuiltinFunctionType))


def _signature(function):
    """inspect.Signature of a pybind11 function from its docstring's first line, or None."""
    head = (function.__doc__ or "").split("\n", 1)[0]
    try:
        args = _ast.parse("def f" + head[head.index("("):head.rindex(")") + 1] + ": pass")
        args = args.body[0].args
        positional = args.posonlyargs + args.args
        defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
        kind = _inspect.Parameter
        params = []
        for i, (a, d) in enumerate(zip(positional, defaults)):
            params.append(kind(a.arg, kind.POSITIONAL_ONLY if i < len(args.posonlyargs)
                               else kind.POSITIONAL_OR_KEYWORD,
                               default=kind.empty if d is None else _ast.literal_eval(d),
                               annotation=_ast.unparse(a.annotation) if a.annotation else
                               kind.empty))
        for a, d in zip(args.kwonlyargs, args.kw_defaults):
            params.append(kind(a.arg, kind.KEYWORD_ONLY,
                               default=kind.empty if d is None else _ast.literal_eval(d),
                               annotation=_ast.unparse(a.annotation) if a.annotation else
                               kind.empty))
        returns = head[head.rindex(")") + 1:].partition("->")[2].strip()
        return _inspect.Signature(params, return_annotation=returns or _inspect.Signature.empty)
    except (SyntaxError, ValueError, TypeError):
        return None


def _describe(value):
    """A JSON-ready account of one argument."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, _os.PathLike):
        return _os.fspath(value)
    if isinstance(value, (System, Profile)):
        return value.to_dict()
    if isinstance(value, dict):
        return {str(k): _describe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_describe(v) for v in value]
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        return value.tolist()
    if callable(value):
        return "<callable>"
    return repr(value)


def _recorded(function):
    signature = _signature(function)

    @_functools.wraps(function)
    def call(*args, **kwargs):
        result = function(*args, **kwargs)
        if isinstance(result, dict):
            record = result.get("provenance")
            record = dict(record) if isinstance(record, dict) else {}
            record.update(_core._provenance())
            record["call"] = "hopper." + function.__name__
            if signature is not None:
                bound = signature.bind(*args, **kwargs)
                bound.apply_defaults()
                record["arguments"] = {k: _describe(v) for k, v in bound.arguments.items()}
            else:
                record["arguments"] = {"args": _describe(list(args)), **_describe(kwargs)}
            result["provenance"] = record
        return result

    if signature is not None:
        result_type = results.RESULT_TYPES.get(function.__name__)
        if result_type is not None:  # the TypedDict of its keys (hopper/results.py)
            signature = signature.replace(return_annotation=result_type)
        call.__signature__ = signature
    return call


def tqdm_progress(**options):
    """tqdm_progress(**options: Any) -> object

A `progress` callable for every long call (lim, ga, pareto, sweep, compare, baselines,
figures) that draws a tqdm bar (python3-tqdm) from the one progress payload: the bar's total
is the payload's "total", its position "done", its postfix "stage". `options` go to
tqdm.tqdm (desc, leave, file, ...). The bar closes when done reaches total; `.close()` closes
it earlier. Raises ImportError without tqdm.
"""
    from tqdm import tqdm  # a clear ImportError when python3-tqdm is missing

    state = {"bar": None}

    def progress(p):
        bar = state["bar"]
        if bar is None:
            bar = state["bar"] = tqdm(total=p.get("total"), **options)
        if p.get("total") is not None and bar.total != p["total"]:
            bar.total = p["total"]
        bar.n = p["done"]
        bar.set_postfix_str(str(p.get("stage", "")), refresh=False)
        bar.refresh()
        if p.get("total") is not None and p["done"] >= p["total"]:
            bar.close()

    progress.close = lambda: state["bar"] is not None and state["bar"].close()
    return progress


__all__.append("tqdm_progress")

# A sweep as an xarray.Dataset / netCDF file (pure Python; xarray is imported on the call).
from .xarray_io import to_netcdf, to_xarray  # noqa: E402

__all__ += ["to_netcdf", "to_xarray"]

for _name in _RECORDED:
    globals()[_name] = _recorded(getattr(_core, _name))
continue_ = continuation  # noqa: F821 (the alias, recorded as its target)
del _name


def __getattr__(name):
    # hopper.plot (matplotlib drawings of the results, docs/python.md "Plotting") is imported
    # on first use, so `import hopper` needs no matplotlib.
    if name == "plot":
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError("module 'hopper' has no attribute %r" % name)
