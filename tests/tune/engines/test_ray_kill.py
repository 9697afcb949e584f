"""A driver that started a local Ray and is killed with SIGKILL takes that cluster with it within
seconds (the watchdog), and the next local start removes the dead session's folder."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from mazeplan.tune.engines import _raywatch as raywatch

pytest.importorskip("ray")
pytestmark = pytest.mark.skipif(not raywatch.supported(), reason="the watchdog reads /proc (Linux)")

# a driver that starts a local Ray through the engine, then keeps it busy
DRIVER = """
import sys, time
from mazeplan.tune.engines import RayEngine
def nap(seconds):
    time.sleep(seconds)
    return seconds
engine = RayEngine(num_cpus=1)
print("up", flush=True)
engine.map(nap, [float(sys.argv[1])])
engine.close()
print("done", flush=True)
"""


def _driver(root: str, seconds: float) -> subprocess.Popen[str]:
    env = dict(os.environ, RAY_TMPDIR=root)
    env.pop("RAY_ADDRESS", None)
    return subprocess.Popen([sys.executable, "-c", DRIVER, str(seconds)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)


def _session(root: str, driver: int) -> Path:
    (folder,) = [p for p in Path(root, "ray").glob("session_2*") if p.name.endswith(f"_{driver}")]
    return folder


def test_a_killed_driver_takes_its_local_ray_along_and_the_next_run_removes_its_folder() -> None:
    root = tempfile.mkdtemp(prefix="mzr", dir="/tmp")  # short: Ray's socket paths must fit 107 bytes
    try:
        first = _driver(root, 120)
        assert first.stdout is not None and first.stdout.readline().strip() == "up"
        session = _session(root, first.pid)
        assert (session / raywatch.MARKER).is_file()
        time.sleep(2)  # the task runs; the watchdog has seen the agents and the worker
        procs = raywatch.cluster_processes(first.pid, str(session))
        assert len(procs) >= 3  # GCS, raylet, agents, the worker, ...
        first.send_signal(signal.SIGKILL)
        first.wait()
        first.stdout.close()
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and any(raywatch._alive(p, s) for p, s in procs.items()):
            time.sleep(0.25)
        left = [p for p, s in procs.items() if raywatch._alive(p, s)]
        assert not left, f"processes of the killed driver's Ray still alive after 20 s: {left}"
        assert session.is_dir()  # kept (its logs) until the next start

        second = _driver(root, 0)
        out, _ = second.communicate(timeout=120)
        assert out.split() == ["up", "done"]
        assert not session.exists()  # the dead session's folder went at the next start
        assert _session(root, second.pid).is_dir()  # the new one stays until the one after
    finally:
        shutil.rmtree(root, ignore_errors=True)
