"""pip's build of the Python package `hopper` (pyproject.toml holds the metadata): CMake builds
the extension hopper._core, setuptools packages it with python/hopper/ and the committed data.

    /usr/bin/python3 -m pip install --no-build-isolation .

works offline with Debian's setuptools, wheel and pip. The wheel holds hopper/__init__.py,
__init__.pyi, py.typed, plot.py, results.py, the extension _core, and hopper/data/{activations,fronts} (the
committed baselines and fronts, copied from results/ as `cmake --install` copies them to
share/hopper); the installed package reads its data from there (docs/python.md).

Environment:
  HOPPER_CMAKE_BUILD_DIR=DIR  reuse a configured build tree of this checkout: no configure,
                              only `cmake --build DIR --target hopper_python`, then copy
  HOPPER_CMAKE_ARGS="..."     extra arguments for the configure of a fresh build tree

Without HOPPER_CMAKE_BUILD_DIR a fresh tree is configured in a temporary folder (Release;
tests, benchmarks and MPI off) for the interpreter that runs pip. Every file setuptools
writes (its build/ folder, hopper.egg-info) goes to a temporary folder, removed when the
build ends, so that the source tree stays as it was (and the CMake tree build/ untouched).
"""

import atexit
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
DATA_KINDS = ("activations", "fronts")  # results/<kind> -> hopper/data/<kind> (data_dirs.hpp)


def project_version():
    """The version of CMakeLists.txt's project() call, the one place it is written."""
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        m = re.search(r"project\(\s*hopper\s+VERSION\s+([0-9][0-9A-Za-z.]*)", f.read())
    if not m:
        sys.exit("setup.py: no `project(hopper VERSION x.y.z ...)` in CMakeLists.txt")
    return m.group(1)


def scratch_dir():
    """One temporary folder per setup.py run for setuptools' build/ and egg-info."""
    path = tempfile.mkdtemp(prefix="hopper-pip-")
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def cmake_cache(build_dir):
    """{name: value} of a build tree's CMakeCache.txt."""
    cache = {}
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for line in f:
            m = re.match(r"^([^#/][^:=]*):[^=]*=(.*)$", line.rstrip("\n"))
            if m:
                cache[m.group(1)] = m.group(2)
    return cache


def run(command, **kwargs):
    print("setup.py: " + " ".join(shlex.quote(c) for c in command), flush=True)
    subprocess.run(command, check=True, **kwargs)


class CMakeExtension(Extension):
    """An extension CMake builds (the target hopper_python, output build/python/hopper/_core)."""

    def __init__(self, name, target):
        super().__init__(name, sources=[])
        self.target = target


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        reuse = os.environ.get("HOPPER_CMAKE_BUILD_DIR", "")
        if reuse:
            build_dir = os.path.abspath(reuse)
            if not os.path.isfile(os.path.join(build_dir, "CMakeCache.txt")):
                sys.exit("setup.py: HOPPER_CMAKE_BUILD_DIR=%s is not a configured CMake build "
                         "tree (no CMakeCache.txt)" % reuse)
            source = cmake_cache(build_dir).get("CMAKE_HOME_DIRECTORY", "")
            if os.path.realpath(source) != os.path.realpath(ROOT):
                sys.exit("setup.py: HOPPER_CMAKE_BUILD_DIR=%s was configured from %s, not %s"
                         % (reuse, source, ROOT))
        else:
            build_dir = os.path.join(os.path.abspath(self.build_temp), "cmake")
            run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                 "-DPython3_EXECUTABLE=" + sys.executable, "-DHOPPER_BUILD_PYTHON=ON",
                 "-DHOPPER_BUILD_TESTS=OFF", "-DHOPPER_BUILD_BENCH=OFF",
                 "-DHOPPER_BUILD_FUZZ=OFF", "-DHOPPER_WITH_MPI=OFF"]
                + shlex.split(os.environ.get("HOPPER_CMAKE_ARGS", "")))
        try:
            run(["cmake", "--build", build_dir, "--target", ext.target,
                 "-j", str(os.cpu_count() or 1)])
        except subprocess.CalledProcessError:
            sys.exit("setup.py: building %s failed; if the target is unknown, the configure "
                     "skipped the Python module (pybind11-dev, python3-dev, python3-numpy for "
                     "%s? see its messages)" % (ext.target, sys.executable))
        # The module as CMake built it, for this interpreter's extension suffix.
        name = ext.name.split(".")[-1] + sysconfig.get_config_var("EXT_SUFFIX")
        built = os.path.join(build_dir, "python", *ext.name.split(".")[:-1], name)
        if not os.path.isfile(built):
            found = os.listdir(os.path.dirname(built)) if os.path.isdir(
                os.path.dirname(built)) else []
            sys.exit("setup.py: %s is missing: the build tree is for another interpreter than "
                     "%s (it holds %s)" % (built, sys.executable,
                                           [f for f in found if f.startswith("_core")] or
                                           "no module"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built, target)


class BuildPyWithData(build_py):
    """The pure-Python package plus the committed data as hopper/data/<kind>."""

    def run(self):
        super().run()
        for kind in DATA_KINDS:
            source = os.path.join(ROOT, "results", kind)
            target = os.path.join(self.build_lib, "hopper", "data", kind)
            shutil.rmtree(target, ignore_errors=True)
            shutil.copytree(source, target)


SCRATCH = scratch_dir()
setup(
    version=project_version(),
    ext_modules=[CMakeExtension("hopper._core", target="hopper_python")],
    cmdclass={"build_ext": CMakeBuild, "build_py": BuildPyWithData},
    options={"build": {"build_base": os.path.join(SCRATCH, "build")},
             "egg_info": {"egg_base": SCRATCH}},
    zip_safe=False,
)
