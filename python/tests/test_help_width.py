"""`hopper --help` and every command's --help fit in 100 columns (the CLI's formatter wraps
long option help under its column), and the wrapping loses no word."""

import re
import subprocess

import pytest

from conftest import CLI, cli_help


def commands():
    out = subprocess.run([CLI, "--help"], capture_output=True, text=True, timeout=60).stdout
    listed = out.split("Subcommands:", 1)[1]
    return [m.group(1) for m in re.finditer(r"^  ([a-z]+) ", listed, re.M)]


def test_every_command_is_listed():
    assert {"analyze", "basin", "lim", "returnmap", "simulate", "sweep", "ga"} <= set(commands())


@pytest.mark.parametrize("command", [None] + commands())
def test_help_fits_in_100_columns(command):
    text = (subprocess.run([CLI, "--help"], capture_output=True, text=True, timeout=60).stdout
            if command is None else cli_help(command))
    assert text.strip()
    wide = [line for line in text.splitlines() if len(line) > 100]
    assert not wide, wide


def test_a_wrapped_help_keeps_its_words():
    text = cli_help("basin")
    option = text.split("--wide-lanes", 1)[1].split("\n  --", 1)[0]
    words = " ".join(option.split())
    assert words.startswith("four returns per AVX2 operation (FMA, glibc's vector exp): faster,")
    assert words.endswith('the result\'s "lanes" says which ran')
    assert len(option.strip().splitlines()) >= 2  # it was wrapped, under its column
    for line in option.strip().splitlines()[1:]:
        assert line.startswith(" " * 30)
