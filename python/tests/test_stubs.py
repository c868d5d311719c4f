"""The type stubs (python/hopper/__init__.pyi) and the API headings of docs/python.md say what
the built module is: the stubs are regenerated from it and must equal the committed file,
and every documented signature names the module's parameters, in order, with its defaults."""

import ast
import os
import re

import hopper
from conftest import SOURCE_DIR, load_make_stubs, signature_parameters


def test_the_committed_stubs_are_the_modules():
    with open(os.path.join(SOURCE_DIR, "python", "hopper", "__init__.pyi")) as f:
        committed = f.read()
    assert committed == load_make_stubs().stubs(), (
        "python/hopper/__init__.pyi is out of date: run "
        "PYTHONPATH=build/python /usr/bin/python3 scripts/generators/make_stubs.py")


def test_the_stubs_cover_every_public_name_and_parse():
    tree = ast.parse(load_make_stubs().stubs())
    defined = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            defined.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            defined.update(t.id for t in targets if isinstance(t, ast.Name))
    assert set(hopper.__all__) <= defined, set(hopper.__all__) - defined
    sweep = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "sweep")
    assert [a.arg for a in sweep.args.args] == ["system", "grid"]
    assert "Fmax=1500:3000:31" in ast.get_docstring(sweep)  # the docstring travels along


def module_parameters(name):
    """[(parameter, default text or None)] of a function or class of the built module."""
    obj = getattr(hopper, name.split(".")[0])
    for part in name.split(".")[1:]:
        obj = getattr(obj, part)
    return signature_parameters(obj)


def literal(text):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return None


def test_the_documented_signatures_are_the_modules():
    with open(os.path.join(SOURCE_DIR, "docs", "python.md")) as f:
        headings = re.findall(r"^### `hopper\.([A-Za-z_.]+)\((.*)\)`", f.read(), re.M)
    assert len(headings) >= 12
    for name, args in headings:
        documented = []
        for a in load_make_stubs().split_top(args):
            arg, _, default = a.partition("=")
            if arg.strip() in ("*", "/"):
                continue
            documented.append((arg.strip().lstrip("*"), default.strip() or None))
        actual = module_parameters(name)
        actual_names = [("params" if n == "kwargs" else n) for n, _ in actual]
        assert [n for n, _ in documented] == actual_names, name
        for (arg, doc_default), (_, real_default) in zip(documented, actual):
            if doc_default is None or doc_default == "…":
                continue
            assert real_default is not None, "%s: %s has no default" % (name, arg)
            if literal(doc_default) is not None or doc_default == "None":
                assert literal(doc_default) == literal(real_default), (
                    "%s: %s = %s documented, %s in the module" % (name, arg, doc_default,
                                                                  real_default))
