"""Ctrl-C during a long call raises KeyboardInterrupt in the caller, cleanly (no crash, the
interpreter carries on); calls whose library loop polls the stop flag end promptly."""

import os
import signal
import subprocess
import sys
import time

import pytest

import hopper
from conftest import BUILD_DIR

CHILD = r"""
import sys, time, hopper
s = hopper.System("hill", "hill")
p = hopper.symmetric(s)["profile"]
call = sys.argv[1]
print("ready", flush=True)
t0 = time.monotonic()
try:
    if call == "basin":
        hopper.basin(s, p, grid=sys.argv[2], threads=2)
    elif call == "lim":
        hopper.lim(s, p, dim=3, iterations=int(sys.argv[2]))
    elif call == "simulate":
        hopper.simulate(s, p, hops=int(sys.argv[2]), dt=1e-3)
    elif call == "sweep":
        hopper.sweep(s, "Fmax=1500:3000:" + sys.argv[2], threads=2)
    elif call == "continuation":
        hopper.continuation(s, p, from_=1000, to=4000, max_step=0.002, lim=[1],
                            lim_iterations=int(sys.argv[2]))
    elif call == "pareto":
        hopper.pareto(s, population=16, generations=int(sys.argv[2]))
    else:
        hopper.ga(s, population=16, generations=int(sys.argv[2]), islands=2, nlopt_evals=0)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted %.3f" % (time.monotonic() - t0), flush=True)
    # The interpreter is fine afterwards: the module still works.
    print("after", round(hopper.analyze(s, p)["floquet"], 4), flush=True)
"""

# (call, a budget of a few seconds, a budget of about a minute whose work items stay short)
CASES = [("basin", "101x101", "401x401"), ("lim", "60000", "100000"), ("ga", "150", "2000"),
         ("pareto", "150", "2000"), ("simulate", "2000", "19000"), ("sweep", "3", "300"),
         ("continuation", "1", "500")]


def interrupt_child(call, budget, delay):
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"))
    child = subprocess.Popen([sys.executable, "-c", CHILD, call, budget], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "ready"
    time.sleep(delay)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=300)
    return child.returncode, out, err, time.monotonic() - sent


@pytest.mark.parametrize("call,short,long", CASES)
def test_ctrl_c_raises_keyboard_interrupt(call, short, long):
    stoppable = call in hopper._core._STOPPABLE
    status, out, err, waited = interrupt_child(call, long if stoppable else short, 0.5)
    assert status == 0, err
    assert "interrupted" in out, out + err
    assert "after 0.7486" in out, out + err
    if stoppable:
        # simulate: the bound, 2 s after SIGINT; the others within 10 s.
        assert waited < (2 if call == "simulate" else 10), "took %.1f s to stop" % waited
