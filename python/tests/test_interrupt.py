"""Ctrl-C for real: a child Python process runs a long call, gets SIGINT, and must raise
KeyboardInterrupt at once; a sweep must leave a results directory that resumes."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import peel
from conftest import jsonl

# 40 periodic points of about 0.3-0.6 s each: about 10 s on 2 threads.
LONG_SWEEP = {
    "name": "py-interrupt",
    "axes": {
        "inertia": [1e-2, 2e-2],
        "mass": [0.1],
        "velocity": {"linear": {"from": 3.8, "to": 4.2, "count": 20}},
    },
}

CHILD = textwrap.dedent("""
    import json, sys, time
    import peel
    call, arg = sys.argv[1], sys.argv[2]
    try:
        if call == "sweep":
            peel.sweep(json.loads(sys.argv[3]), out=arg, threads=2,
                       progress=lambda p: print("done", p["done"], flush=True))
        else:
            print("started", flush=True)
            if call == "simulate":
                peel.simulate(1e-2, 0.1, 1, t_end=1e6, dt=1.0)
            elif call == "lyapunov":
                peel.lyapunov(1e-2, 0.1, 1, t_end=1e6, transient=0, k=2)
            elif call == "classify":
                peel.classify(1e-2, 0.1, 3)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
        # CPU time of the next second tells whether the computation went on.
        t0 = time.process_time()
        time.sleep(1.0)
        print("cpu", time.process_time() - t0, flush=True)
        sys.exit(130)
""")


def interrupt(call, arg, *extra, after_line, delay=0.3):
    """Starts the child, waits for `after_line` on its stdout (plus `delay`), sends SIGINT;
    returns (seconds from SIGINT to KeyboardInterrupt, CPU seconds of the next second)."""
    p = subprocess.Popen([sys.executable, "-c", CHILD, call, arg, *extra],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for line in p.stdout:
            if line.strip() == after_line:
                break
        else:
            pytest.fail(f"{call}: child ended early: {p.stderr.read()}")
        time.sleep(delay)
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        line = p.stdout.readline()
        took = time.monotonic() - t0
        assert line.strip() == "KeyboardInterrupt", (line, p.stderr.read())
        cpu = p.stdout.readline()
        assert p.wait(timeout=30) == 130
        return took, float(cpu.split()[1])
    finally:
        p.kill()
        p.wait()


@pytest.mark.parametrize("call", ["simulate", "lyapunov", "classify"])
def test_a_long_call_raises_keyboardinterrupt_at_once(call):
    took, cpu = interrupt(call, "-", after_line="started")
    assert took < 1.0, f"{call}: KeyboardInterrupt after {took:.2f} s"
    if call != "classify":
        # The computation stopped too (a single classification has no hook to stop it:
        # it finishes in the background, its result dropped).
        assert cpu < 0.3, f"{call}: {cpu:.2f} CPU s after the interrupt"


def test_an_interrupted_sweep_resumes(tmp_path):
    out = tmp_path / "long"
    took, _ = interrupt("sweep", str(out), json.dumps(LONG_SWEEP), after_line="done 3", delay=0)
    assert took < 1.0, f"KeyboardInterrupt after {took:.2f} s"
    before = jsonl(out / "points.jsonl")
    assert 3 <= len(before) < 40
    assert not (out / "summary.json").exists()
    summary = peel.sweep(LONG_SWEEP, out=out, threads=2)
    assert summary["resumed"] == len(before) and summary["computed"] == 40 - len(before)
    after = {(r["inertia"], r["velocity"]): r for r in jsonl(out / "points.jsonl")}
    assert len(after) == 40
    for r in before:
        assert after[(r["inertia"], r["velocity"])] == r
