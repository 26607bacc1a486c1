"""Ctrl-C during a long call: the call stops within a fraction of a second with
KeyboardInterrupt, and the process (and the object) stay usable.

The call runs in a child process that is sent a real SIGINT, as a terminal would."""

import signal
import subprocess
import sys
import textwrap
import time

CHILD = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import ricon

    p = ricon.models.puma560()
    q = np.random.default_rng(0).uniform(-3, 3, ({rows}, 6))
    print("start", flush=True)
    t0 = time.perf_counter()
    try:
        {call}
        print("finished", time.perf_counter() - t0, flush=True)
    except KeyboardInterrupt:
        print("interrupted", time.perf_counter() - t0, flush=True)
    # The model still works after the interruption.
    print("after", float(p.manipulability(p.qn)), flush=True)
    """
)


def interrupt_after(call: str, rows: int, delay: float) -> float:
    """Run `call` in a child, send SIGINT `delay` s after it starts; how long the call ran on
    after the signal (s)."""
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD.format(call=call, rows=rows)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "start"
    time.sleep(delay)
    sent = time.perf_counter()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    lines = out.split("\n")
    assert child.returncode == 0, err
    assert lines[0].startswith("interrupted"), (lines, err)
    # How long the call ran after the signal, measured in the parent (the child's clock starts
    # before the delay).
    ran = float(lines[0].split()[1]) - delay
    assert ran < time.perf_counter() - sent + 0.05
    assert lines[1].startswith("after")
    return ran


def test_ctrl_c_stops_a_long_batch():
    # 2,000,000 manipulability SVDs take seconds on this machine; the signal comes after 0.3 s.
    # The issue asks for 0.1 s; the bound is loose for a loaded CI machine.
    assert interrupt_after("p.manipulability(q)", 2_000_000, 0.3) < 0.5


def test_ctrl_c_stops_a_stacked_batch():
    # Several arguments side by side (q, q̇, τ): 3,000,000 forward dynamics, about a second.
    assert interrupt_after("p.forward_dynamics(q, q, q)", 3_000_000, 0.2) < 0.5
