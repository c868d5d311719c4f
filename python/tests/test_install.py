"""`pip install --no-build-isolation .` offline (pyproject.toml, setup.py): into a fresh venv
with the system site packages, reusing the suite's build tree (HOPPER_CMAKE_BUILD_DIR), the
package installs with the project's version, reads the committed baselines and fronts from
its own hopper/data folder (not from the source tree it was built from), and leaves the
source tree as it was."""

import importlib.util
import json
import os
import re
import subprocess
import sys

import pytest
from conftest import BUILD_DIR, SOURCE_DIR

# What the installed package answers, run by the venv's interpreter from a folder without
# results/ (so neither ./results nor the source tree may be what it reads).
PROBE = r"""
import importlib.metadata, json, os, hopper
r = hopper.compare(systems="hill-hill", controllers="asym", lim=False)
print(json.dumps({
    "version": importlib.metadata.version("hopper"),
    "module_version": hopper.__version__,
    "package": os.path.dirname(os.path.abspath(hopper.__file__)),
    "activations": hopper._core._data_dir("activations"),
    "fronts": hopper._core._data_dir("fronts"),
    "compare_dir": r["options"]["activations_dir"],
    "sources": [c["source"] for c in r["controllers"]],
    "P_H": r["controllers"][0]["measures"]["P_H"]["value"],
}))
"""


def project_version():
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt")) as f:
        return re.search(r"project\(\s*hopper\s+VERSION\s+([0-9.]+)", f.read()).group(1)


def source_tree_state():
    """What an install could leave behind: git's view of the tree (untracked files too), and
    the setuptools folders (build/lib.*, build/bdist.*, *.egg-info) git ignores or not."""
    status = subprocess.run(["git", "-C", SOURCE_DIR, "status", "--porcelain"],
                            capture_output=True, text=True).stdout
    leftovers = []
    for folder in (SOURCE_DIR, os.path.join(SOURCE_DIR, "python"),
                   os.path.join(SOURCE_DIR, "build")):
        if os.path.isdir(folder):
            leftovers += [os.path.join(folder, n) for n in os.listdir(folder)
                          if n.endswith(".egg-info") or re.match(r"(lib|bdist|temp)\.", n)]
    return status, sorted(leftovers)


def clean_env(**extra):
    """The environment without the suite's PYTHONPATH (it points at build/python) or
    HOPPER_DATA, so that the venv imports and reads only what it installed."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "HOPPER_DATA", "PYTHONHOME")}
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    for module in ("venv", "pip", "setuptools", "wheel"):
        if importlib.util.find_spec(module) is None:
            pytest.skip("%s is missing for %s (Debian: python3-venv python3-pip "
                        "python3-setuptools python3-wheel)" % (module, sys.executable))
    root = tmp_path_factory.mktemp("pip_install")
    env_dir = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(env_dir)],
                   check=True, timeout=120)
    return root, str(env_dir / "bin" / "python")


@pytest.fixture(scope="module")
def installed(venv):
    root, python = venv
    before = source_tree_state()
    done = subprocess.run(
        [python, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
         "--no-cache-dir", "--disable-pip-version-check", SOURCE_DIR],
        cwd=str(root), env=clean_env(HOPPER_CMAKE_BUILD_DIR=BUILD_DIR),
        capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    after = source_tree_state()
    return root, python, before, after


def probe(python, cwd, **extra):
    done = subprocess.run([python, "-c", PROBE], cwd=str(cwd), env=clean_env(**extra),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_the_install_leaves_the_source_tree_as_it_was(installed):
    _, _, before, after = installed
    assert after == before


def test_the_installed_package_has_the_projects_version(installed):
    root, python, _, _ = installed
    answer = probe(python, root)
    assert answer["version"] == project_version()
    assert answer["module_version"] == project_version()
    site = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"],
                          env=clean_env(), capture_output=True, text=True).stdout.strip()
    assert answer["package"] == os.path.join(site, "hopper"), "not the installed package"


def test_the_installed_package_reads_its_own_data(installed):
    root, python, _, _ = installed
    answer = probe(python, root)
    data = os.path.join(answer["package"], "data")
    # The source tree's results/ exists, later in the lookup: the package's data comes first.
    assert os.path.isdir(os.path.join(SOURCE_DIR, "results", "activations"))
    assert answer["activations"] == os.path.join(data, "activations")
    assert answer["fronts"] == os.path.join(data, "fronts")
    assert answer["compare_dir"] == os.path.join(data, "activations")
    assert answer["sources"] == [os.path.join(data, "activations", "asym_hill-hill.json")]
    assert answer["P_H"] > 0
    # The data is the committed data, every file of it (what `cmake --install` puts in
    # share/hopper).
    for kind in ("activations", "fronts"):
        committed = os.path.join(SOURCE_DIR, "results", kind)
        files = sorted(os.path.relpath(os.path.join(d, f), committed)
                       for d, _, fs in os.walk(committed) for f in fs)
        copied = os.path.join(data, kind)
        assert files == sorted(os.path.relpath(os.path.join(d, f), copied)
                               for d, _, fs in os.walk(copied) for f in fs)
        for f in files:
            with open(os.path.join(committed, f), "rb") as a, open(os.path.join(copied, f),
                                                                   "rb") as b:
                assert a.read() == b.read(), f


def test_hopper_data_and_a_local_results_folder_still_come_first(installed):
    root, python, _, _ = installed
    mine = root / "mine"
    (mine / "results").mkdir(parents=True)
    os.symlink(os.path.join(SOURCE_DIR, "results", "activations"),
               str(mine / "results" / "activations"))
    os.symlink(os.path.join(SOURCE_DIR, "results", "fronts"), str(mine / "results" / "fronts"))
    local = probe(python, mine)
    assert local["activations"] == "results/activations"
    assert local["sources"] == ["results/activations/asym_hill-hill.json"]
    given = probe(python, root, HOPPER_DATA=str(mine / "results"))
    assert given["activations"] == str(mine / "results" / "activations")
