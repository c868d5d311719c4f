"""The examples in examples/python run and draw their PNG with matplotlib (Agg): figure 6, and
the Fmax study (a sweep and a continuation branch)."""

import os
import subprocess
import sys

from conftest import BUILD_DIR, SOURCE_DIR, run_cli


def run_example(name, tmp_path):
    """Runs examples/python/<name> writing a PNG; returns (the script's path, its stdout)."""
    out = tmp_path / "figure.png"
    script = os.path.join(SOURCE_DIR, "examples", "python", name)
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, script, str(out)], capture_output=True, text=True,
                       env=env, timeout=600, cwd=str(tmp_path))
    assert p.returncode == 0, p.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    return script, p.stdout


def test_return_maps_example_writes_figure_6(tmp_path):
    script, _ = run_example("return_maps.py", tmp_path)
    with open(script) as f:
        code = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    assert len(code) <= 40  # a short script: the module does the work


def test_fmax_study_example_sweeps_and_draws_the_branch_through_its_fold(tmp_path):
    _, stdout = run_example("fmax_study.py", tmp_path)
    # The fold it reports is the one `hopper continue` locates for the same frozen signal.
    cli = run_cli("continue", "--fl", "constant", "--fv", "linear", "--vary", "Fmax", "--from",
                  "2000", "--to", "3000")
    folds = [round(b["Fmax"], 3) for b in cli["bifurcations"] if b["type"] == "fold"]
    assert folds and stdout.strip() == "folds: %s" % folds
