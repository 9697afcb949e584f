"""Worker processes that die with their parent.

A ``ProcessPoolExecutor`` worker blocks on its task queue, whose pipe it holds both ends of, so
when the parent is killed (``kill -9``) it waits forever, and keeps the parent's stdout open: a
program reading that pipe hangs. :func:`die_with_parent`, run as the pool's initializer, makes a
worker follow its parent out: on Linux the kernel sends it SIGKILL when the parent dies
(``PR_SET_PDEATHSIG``); everywhere, a daemon thread polls the parent and exits when it is gone.
Workers also ignore Ctrl-C (the terminal sends it to the whole process group): the parent decides
when to stop and shuts the pool down. SIGTERM keeps its default, which the pool uses to end workers.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import signal
import sys
import threading

#: Seconds between two looks at the parent.
POLL_SECONDS = 0.5
_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """Pool initializer: this process ends when process ``parent`` does (pass ``os.getpid()`` of the parent).

    Example:
        >>> import multiprocessing, os
        >>> from concurrent.futures import ProcessPoolExecutor
        >>> spawn = multiprocessing.get_context("spawn")
        >>> with ProcessPoolExecutor(1, spawn, initializer=die_with_parent, initargs=(os.getpid(),)) as pool:
        ...     pool.submit(abs, -3).result()
        3
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)
    threading.Thread(target=_watch, args=(parent,), name="mazeplan-parent-watch", daemon=True).start()


def _watch(parent: int) -> None:
    while not threading.Event().wait(POLL_SECONDS):
        if os.getppid() != parent:
            os._exit(1)


__all__ = ["POLL_SECONDS", "die_with_parent"]
