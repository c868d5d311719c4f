"""CITATION.cff describes this release: its version is CMakeLists.txt's project VERSION (the
one the module and the CLI report), it names the code's repository and a release date."""

import datetime
import os
import re

import hopper
from conftest import SOURCE_DIR


def read(name):
    with open(os.path.join(SOURCE_DIR, name), encoding="utf-8") as f:
        return f.read()


def field(text, key):
    """The value of a top-level `key: value` line of a CFF file (quotes removed)."""
    m = re.search(r"^%s:\s*(.+?)\s*$" % re.escape(key), text, re.M)
    assert m, "CITATION.cff has no top-level %s" % key
    return m.group(1).strip("\"'")


def test_the_citation_version_is_the_projects():
    project = re.search(r"^project\(hopper VERSION (\S+)", read("CMakeLists.txt"), re.M)
    assert project, "no `project(hopper VERSION x.y.z ...)` in CMakeLists.txt"
    cff = read("CITATION.cff")
    assert field(cff, "version") == project.group(1), (
        "CITATION.cff's version differs from CMakeLists.txt's project VERSION")
    assert hopper.__version__.startswith(project.group(1))


def test_the_citation_names_the_repository_and_the_release_date():
    cff = read("CITATION.cff")
    assert field(cff, "cff-version") == "1.2.0"
    assert re.fullmatch(r"https://\S+", field(cff, "repository-code"))
    datetime.date.fromisoformat(field(cff, "date-released"))
