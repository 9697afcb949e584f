"""A local pool of worker processes; a worker that dies has its item retried (up to ``retries`` times), not lost."""

from __future__ import annotations

import multiprocessing
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.limits import check_count
from mazeplan.tune.engines._lifetime import die_with_parent

#: An automatic :class:`LocalEngine` evaluates in this process until a call other than the first (which
#: pays one-off imports) has taken longer than this many seconds, then starts its pool: spawning workers
#: that each import the planner costs about a second, which a small study (``mazeplan tune --budget 16``
#: on 48 x 48: tens of milliseconds of evaluations) would spend for nothing (``benchmarks/startup.py``).
POOL_AFTER_S = 1.0


class LocalEngine:
    """A pool of worker processes (``spawn``ed, so safe beside threads); ``workers=1`` runs inline.

    ``workers=None`` (automatic) runs inline while the work is small and starts a pool of all cores
    once a call after the first has taken more than :data:`POOL_AFTER_S` seconds; ``workers`` (how many items run at
    once) says which. Results never depend on it.

    Example:
        >>> with LocalEngine(workers=1) as engine:
        ...     engine.map(abs, [-1, 2])
        [1, 2]
    """

    name = "local"

    def __init__(self, workers: int | None = None, retries: int = 3):
        self.cores = check_count("workers", (os.cpu_count() or 1) if workers is None else workers)
        self.auto = workers is None
        self.workers = 1 if self.auto else self.cores
        self._calls = 0
        self.retries = retries
        self.restarts = 0
        self._pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> LocalEngine:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=die_with_parent, initargs=(os.getpid(),))
        return self._pool

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """Results of ``fn`` on each item, in order; items whose worker died are retried."""
        if self.workers == 1:
            t0 = time.perf_counter()
            out = [fn(x) for x in items]
            self._calls += 1
            if self.auto and self._calls > 1 and time.perf_counter() - t0 > POOL_AFTER_S:
                self.workers = self.cores  # the pool pays from now on
            return out
        results: dict[int, Any] = {}
        tries = dict.fromkeys(range(len(items)), 0)
        while len(results) < len(items):
            pending = [i for i in range(len(items)) if i not in results]
            pool = self._executor()
            futures: dict[int, Future[Any]] = {i: pool.submit(fn, items[i]) for i in pending}
            broken = False
            for i, fut in futures.items():
                try:
                    results[i] = fut.result()
                except BrokenProcessPool:
                    broken = True
                    tries[i] += 1
                    if tries[i] > self.retries:
                        raise MazeplanError(f"a worker died {tries[i]} times evaluating item {i}; giving up") from None
            if broken and self._pool is not None:
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
                self.restarts += 1
        return [results[i] for i in range(len(items))]

    def close(self) -> None:
        """Shut the pool down."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
