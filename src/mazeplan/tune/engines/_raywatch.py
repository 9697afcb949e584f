"""A local Ray cluster that goes with the program that started it, and leaves no folders piling up.

``ray.init()`` without an address starts a local cluster (GCS, raylet, log monitor, dashboard agent,
runtime-env agent, workers) as children of the driver. Killed with ``kill -9``, the driver leaves the
dashboard and runtime-env agents alive for about 75 s (they notice the raylet's death within two
seconds, then block 60 s trying to report it to the dead GCS), and every session leaves its folder
``<ray temp>/session_*`` behind. Two remedies, Linux only (they read ``/proc``):

- :func:`start_watchdog` (before ``ray.init``) starts a watchdog process holding the read end of a pipe
  whose write end only the driver has. While the driver lives, the watchdog records the PIDs (with
  their start times) of the cluster's processes: the driver's children running from Ray's package
  folder, and all their descendants; :func:`adopt` (after) marks the session folder. When the pipe
  closes (the driver closed the engine or died), it sends those processes SIGTERM, then SIGKILL to
  any left after :data:`GRACE_SECONDS`. Only those PIDs: never another user's or another driver's Ray.
- :func:`sweep_dead_sessions` removes session folders that mazeplan started (a marker file
  :data:`MARKER` in them), that belong to this user, and whose driver and watchdog are gone and whose
  name no live process's command line mentions.

A cluster given by ``--address`` (or ``RAY_ADDRESS``) is never watched, marked or swept.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

#: Seconds between two looks at the cluster's processes.
POLL_SECONDS = 0.5
#: Seconds between SIGTERM and SIGKILL.
GRACE_SECONDS = 2.0
#: The file, in a session folder, that says mazeplan started that cluster (JSON: driver and watchdog).
MARKER = "mazeplan-session.json"

_PROC = Path("/proc")
_SESSION = re.compile(r"(/\S*/session_2[^/\s]*)")


def supported() -> bool:
    """Whether this platform has ``/proc`` (the watchdog and the sweep need it)."""
    return sys.platform.startswith("linux") and _PROC.is_dir()


def _stat(pid: int) -> tuple[int, int] | None:
    """``(ppid, start time)`` of a live process, or None."""
    try:
        text = (_PROC / str(pid) / "stat").read_text()
    except OSError:
        return None
    fields = text[text.rfind(")") + 2:].split()  # after "pid (comm) "
    if fields[0] == "Z":
        return None
    return int(fields[1]), int(fields[19])


def _cmdline(pid: int) -> str:
    try:
        return (_PROC / str(pid) / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def _pids() -> list[int]:
    return [int(p.name) for p in _PROC.iterdir() if p.name.isdigit()]


def cluster_processes(driver: int, mark: str) -> dict[int, int]:
    """PIDs (to start times) of the Ray processes this driver started: its children whose command line
    contains ``mark`` (a session folder, or Ray's package folder), and every descendant of those."""
    parents: dict[int, list[int]] = {}
    starts: dict[int, int] = {}
    for pid in _pids():
        st = _stat(pid)
        if st is not None:
            parents.setdefault(st[0], []).append(pid)
            starts[pid] = st[1]
    found = {pid for pid in parents.get(driver, []) if mark in _cmdline(pid)}
    todo = list(found)
    while todo:
        for child in parents.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return {pid: starts[pid] for pid in found if pid in starts}


def _alive(pid: int, start: int) -> bool:
    st = _stat(pid)
    return st is not None and st[1] == start


def stop_processes(procs: dict[int, int], grace: float = GRACE_SECONDS) -> None:
    """SIGTERM each process still alive with its recorded start time; SIGKILL those left after ``grace``."""
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 0.0)):
        for pid, start in procs.items():
            if _alive(pid, start):
                with contextlib.suppress(OSError):
                    os.kill(pid, sig)
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline and any(_alive(p, s) for p, s in procs.items()):
            time.sleep(0.05)


def _watch(driver: int, mark: str) -> None:
    """The watchdog's body: record the driver's Ray processes until stdin closes, then stop them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    seen: dict[int, int] = {}
    sessions: set[str] = set()
    lock = threading.Lock()
    done = threading.Event()

    def poll() -> None:
        while not done.is_set():
            found = cluster_processes(driver, mark)
            found.pop(os.getpid(), None)  # this watchdog names the mark too
            for pid in found.keys() - seen.keys():  # the session folder, while the command line names it
                match = _SESSION.search(_cmdline(pid))
                if match:
                    sessions.add(match.group(1))
            with lock:
                seen.update(found)
            done.wait(POLL_SECONDS)

    poller = threading.Thread(target=poll, name="mazeplan-ray-poll", daemon=True)
    poller.start()
    with contextlib.suppress(OSError):
        while sys.stdin.buffer.read(1):
            pass
    done.set()
    poller.join()
    with lock:
        procs = dict(seen)
    stop_processes(procs)
    for folder in sessions:  # killed during ray.init, before adopt() marked it: mark it for the sweep
        marker = Path(folder) / MARKER
        with contextlib.suppress(OSError):
            if Path(folder).is_dir() and Path(folder).stat().st_uid == os.getuid() and not marker.exists():
                marker.write_text(json.dumps({"driver": [driver, None], "watchdog": [os.getpid(), None]}))


def start_watchdog(ray_dir: str) -> subprocess.Popen[bytes] | None:
    """Start, before ``ray.init``, the watchdog of the Ray processes this process is about to start:
    its children running from ``ray_dir`` (Ray's package folder) and their descendants. None where
    unsupported. Close the returned process's ``stdin`` to stop them (the driver's death closes it too)."""
    if not supported():
        return None
    return subprocess.Popen([sys.executable, "-c", "import sys; from mazeplan.tune.engines._raywatch import _watch; "
                             "_watch(int(sys.argv[1]), sys.argv[2])", str(os.getpid()), ray_dir],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def release(watchdog: subprocess.Popen[bytes], wait: float = GRACE_SECONDS + 3) -> None:
    """Close the watchdog's pipe (it stops what is left of the processes it saw) and wait for it."""
    with contextlib.suppress(OSError):
        if watchdog.stdin is not None:
            watchdog.stdin.close()
    with contextlib.suppress(subprocess.TimeoutExpired):
        watchdog.wait(wait)


def adopt(watchdog: subprocess.Popen[bytes], session_dir: str) -> bool:
    """After ``ray.init``: if this process started the cluster at ``session_dir``, mark the folder as
    mazeplan's (the sweep's marker) and return True; else (it joined a running cluster) release the
    watchdog and return False."""
    if not cluster_processes(os.getpid(), session_dir):
        release(watchdog)
        return False
    marker = {"driver": [os.getpid(), _stat(os.getpid())], "watchdog": [watchdog.pid, _stat(watchdog.pid)]}
    with contextlib.suppress(OSError):
        (Path(session_dir) / MARKER).write_text(json.dumps(marker))
    return True


def _owner_alive(entry: object) -> bool:
    if not (isinstance(entry, list) and len(entry) == 2 and isinstance(entry[0], int)):
        return False
    pid, stat = entry
    now = _stat(pid)
    return now is not None and isinstance(stat, list) and len(stat) == 2 and now[1] == stat[1]


def sweep_dead_sessions(temp_root: str, keep: str | None = None) -> list[str]:
    """Remove the session folders under ``temp_root`` that mazeplan started and whose cluster is gone
    (see the module's docstring); ``keep`` is never removed. Returns the removed folders."""
    if not supported():
        return []
    root = Path(temp_root)
    keep_name = os.path.basename(keep.rstrip("/")) if keep else None
    candidates = []
    for folder in sorted(root.glob("session_2*")):
        if folder.name == keep_name or folder.is_symlink() or not folder.is_dir():
            continue
        try:
            if folder.stat().st_uid != os.getuid():
                continue
            marker = json.loads((folder / MARKER).read_text())
        except (OSError, ValueError):
            continue  # not ours
        if not isinstance(marker, dict) or any(_owner_alive(marker.get(k)) for k in ("driver", "watchdog")):
            continue
        candidates.append(folder)
    if not candidates:
        return []
    commands = [_cmdline(pid) for pid in _pids()]
    removed = []
    for folder in candidates:
        if any(folder.name in cmd for cmd in commands):
            continue
        shutil.rmtree(folder, ignore_errors=True)
        removed.append(str(folder))
    latest = root / "session_latest"
    if latest.is_symlink() and not latest.exists():
        with contextlib.suppress(OSError):
            latest.unlink()
    return removed


__all__ = ["GRACE_SECONDS", "MARKER", "POLL_SECONDS", "adopt", "cluster_processes", "release", "start_watchdog",
           "stop_processes", "supported", "sweep_dead_sessions"]
