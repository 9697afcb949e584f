"""Both cores: work that splits cleanly (states improved independently, tiles of a batch) on threads.

The compiled kernels release the GIL (``nogil=True``), so plain Python threads run them side by
side. The threads live only for one call (nothing is left running when a process forks, as the
tuner's process pools do), and a task running on a worker thread runs its own splits serially
(a tile of a batch does not split its improvement again). Results never depend on the number of
threads: a split's parts touch disjoint states and their counts and maxima are combined exactly.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from contextvars import ContextVar, copy_context
from typing import Any, TypeVar

T = TypeVar("T")

#: True on a worker thread: nested splits run serially.
_nested: ContextVar[bool] = ContextVar("mazeplan_threads_nested", default=False)


def count() -> int:
    """Threads to use: numba's ``NUMBA_NUM_THREADS`` (by default the cores), at most the cores this
    process may run on, 1 inside a worker thread.

    Example:
        >>> count() >= 1
        True
    """
    if _nested.get():
        return 1
    from mazeplan.jitcache import config

    n = int(config.NUMBA_NUM_THREADS)
    if hasattr(os, "sched_getaffinity"):
        n = min(n, len(os.sched_getaffinity(0)))
    return max(1, n)


def run(tasks: Sequence[Callable[[], T]]) -> list[T]:
    """Run ``tasks`` on up to :func:`count` threads (this one included), results in task order; the
    first exception raised by a task is raised here after every thread has finished.

    Example:
        >>> run([lambda: 1, lambda: 2, lambda: 3])
        [1, 2, 3]
    """
    n = min(count(), len(tasks)) if len(tasks) > 1 else 1  # one task: no need to ask numba
    if n <= 1:
        return [task() for task in tasks]
    results: list[Any] = [None] * len(tasks)
    errors: list[BaseException] = []

    def work(first: int) -> None:
        token = _nested.set(True)
        try:
            for i in range(first, len(tasks), n):
                results[i] = tasks[i]()
        except BaseException as err:  # re-raised on the calling thread
            errors.append(err)
        finally:
            _nested.reset(token)

    # each thread runs in a copy of the caller's context, so what the caller declared (the kernel choice's
    # expected work, :func:`mazeplan._kernels.expecting`) holds there too
    threads = [threading.Thread(target=copy_context().run, args=(work, i), daemon=True) for i in range(1, n)]
    for t in threads:
        t.start()
    work(0)
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results


def pieces(n: int, parts: int) -> list[tuple[int, int]]:
    """``parts`` contiguous (start, stop) ranges covering ``range(n)``, as equal as can be.

    Example:
        >>> pieces(10, 3)
        [(0, 3), (3, 6), (6, 10)]
    """
    parts = max(1, min(parts, n))
    bounds = [i * n // parts for i in range(parts + 1)]
    return list(zip(bounds[:-1], bounds[1:]))
