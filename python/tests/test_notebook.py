"""examples/notebooks/hopper_tour.ipynb runs: executed with nbclient on the python3 kernel
(python3-nbclient, python3-ipykernel), in a scratch folder, against the build tree's module
(HOPPER_BUILD_DIR); it raises nothing, prints the Table 2 P_H of the Hill-Hill a_H, and the
executed copy is never written back (the committed notebook stays without outputs)."""

import hashlib
import os
import time

import pytest

from conftest import BUILD_DIR, SOURCE_DIR

nbformat = pytest.importorskip("nbformat", reason="python3-nbformat is not installed")
nbclient = pytest.importorskip("nbclient", reason="python3-nbclient is not installed")
pytest.importorskip("ipykernel", reason="python3-ipykernel is not installed (the python3 kernel)")

NOTEBOOK = os.path.join(SOURCE_DIR, "examples", "notebooks", "hopper_tour.ipynb")


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def outputs_text(cell):
    text = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            text.append(out.get("text", ""))
        elif "data" in out:
            text.append(out["data"].get("text/plain", ""))
    return "".join(text)


def test_the_committed_notebook_has_no_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)


def test_the_notebook_runs(tmp_path, monkeypatch):
    before = digest(NOTEBOOK)
    nb = nbformat.read(NOTEBOOK, as_version=4)
    # The kernel is a child process and inherits this environment: the build tree, and no
    # MPLBACKEND=Agg (ctest's), so that the kernel draws inline as a notebook does.
    monkeypatch.setenv("HOPPER_BUILD_DIR", BUILD_DIR)
    monkeypatch.delenv("MPLBACKEND", raising=False)
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # ipykernel's debugger notice
    start = time.monotonic()
    client = nbclient.NotebookClient(nb, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises CellExecutionError on the first failing cell
    elapsed = time.monotonic() - start
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors, errors
    text = [outputs_text(c) for c in nb.cells if c.cell_type == "code"]
    # The Table 2 row: the committed Hill-Hill a_H hops to P_H = 1.0708 (the paper's 1.071).
    assert any("Table 2, hill-hill a_H: P_H = 1.0708 (paper 1.071)" in t for t in text), text
    assert any("by P_H : 1. asymmetric" in t for t in text), text
    assert any("by LIM2: 1. symmetric" in t for t in text), text
    # Two figures drawn inline (fig. 6 and the basin), as images of the executed copy.
    images = [o for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) == 2, [c.get("outputs") for c in nb.cells if c.cell_type == "code"]
    assert elapsed < 120, elapsed
    # Nothing was written into the source tree: neither the notebook nor a file beside it.
    assert digest(NOTEBOOK) == before
    assert sorted(os.listdir(os.path.dirname(NOTEBOOK))) == ["hopper_tour.ipynb"]
