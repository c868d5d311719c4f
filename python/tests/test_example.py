"""examples/python/return_maps.py reproduces figure 6 to a PNG with matplotlib (Agg)."""

import os
import subprocess
import sys

from conftest import BUILD_DIR, SOURCE_DIR


def test_return_maps_example_writes_figure_6(tmp_path):
    out = tmp_path / "fig6.png"
    script = os.path.join(SOURCE_DIR, "examples", "python", "return_maps.py")
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, script, str(out)], capture_output=True, text=True,
                       env=env, timeout=600, cwd=str(tmp_path))
    assert p.returncode == 0, p.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    with open(script) as f:
        code = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    assert len(code) <= 40  # a short script: the module does the work
