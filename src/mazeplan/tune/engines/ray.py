"""Engines evaluate design points: inline, a local process pool, or Ray tasks.

Every engine has ``map(fn, items) -> list`` returning results in the order of ``items``, so the
study's proposals never depend on the engine or the number of workers. A worker that dies has
its item retried (up to ``retries`` times), not lost.
"""

from __future__ import annotations

import multiprocessing
import os
import subprocess
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, runtime_checkable

from mazeplan.errors import MazeplanError
from mazeplan.limits import check_count
from mazeplan.tune.lifetime import die_with_parent
from mazeplan.tune.raywatch import adopt, release, start_watchdog, sweep_dead_sessions


@runtime_checkable
class Engine(Protocol):
    """Where a study's evaluations run: ``map`` keeps the order of ``items``; ``workers`` is how many
    items it runs at once (the study splits a batch into that many chunks)."""

    name: str
    workers: int

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """``[fn(x) for x in items]``, computed wherever the engine runs work."""
        ...

    def close(self) -> None:
        """Release the workers."""
        ...


class InlineEngine:
    """Evaluate in this process, one item after another."""

    name = "inline"
    workers = 1

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """``[fn(x) for x in items]``."""
        return [fn(x) for x in items]

    def close(self) -> None:
        """Nothing to release."""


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


class RayEngine:
    """Ray tasks (``pip install mazeplan[ray]``); starts a local Ray unless one is running or ``address`` is given.

    A task whose worker dies is retried by Ray (``max_retries``). A local Ray it starts has no dashboard
    and a watchdog (:mod:`mazeplan.tune.raywatch`): killed, this process takes that cluster with it
    within seconds, and the next local start removes the session folders of mazeplan's dead clusters.
    """

    name = "ray"

    def __init__(self, address: str | None = None, retries: int = 3, num_cpus: int | None = None):
        try:
            import ray
        except ImportError:
            raise MazeplanError("--engine ray needs Ray: pip install 'mazeplan[ray]'") from None
        self._ray = ray
        self._started = False
        self._watchdog: subprocess.Popen[bytes] | None = None
        if not ray.is_initialized():
            if address is not None:
                check_ray_address(address)
            local = address is None and not os.environ.get("RAY_ADDRESS")
            # a local cluster's watchdog starts first: a kill during ray.init takes the started part along
            self._watchdog = start_watchdog(os.path.dirname(ray.__file__)) if local else None
            try:
                context = ray.init(address=address, include_dashboard=False, num_cpus=num_cpus,
                                   log_to_driver=False, configure_logging=False)
            except (ConnectionError, ValueError, RuntimeError) as err:
                self._release()
                raise MazeplanError(f"--engine ray: cannot start or join Ray{f' at {address}' if address else ''}: "
                                    f"{str(err).splitlines()[0] if str(err) else type(err).__name__}") from None
            self._started = True
            self._adopt(getattr(context, "address_info", {}).get("session_dir"))
        self.retries = retries
        self.workers = int(ray.cluster_resources().get("CPU", 1))
        self._remote: dict[Any, Any] = {}

    def _adopt(self, session_dir: str | None) -> None:
        """A local cluster this engine started keeps its watchdog (it stops the cluster's processes when
        this process dies) and the folders of mazeplan's earlier local clusters that are gone are removed."""
        if self._watchdog is None:
            return
        if not session_dir or not adopt(self._watchdog, session_dir):
            self._watchdog = None  # joined a running cluster: not ours to watch
            return
        sweep_dead_sessions(os.path.dirname(session_dir.rstrip("/")), keep=session_dir)

    def _release(self) -> None:
        if self._watchdog is not None:  # it stops whatever is left of the cluster, then exits
            release(self._watchdog)
            self._watchdog = None

    def __enter__(self) -> RayEngine:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """Results of ``fn`` on each item, in order, one Ray task each."""
        remote = self._remote.get(fn)
        if remote is None:
            remote = self._ray.remote(max_retries=self.retries)(fn)
            self._remote[fn] = remote
        return list(self._ray.get([remote.remote(x) for x in items]))

    def close(self) -> None:
        """Shut Ray down if this engine started it."""
        if self._started:
            self._ray.shutdown()
            self._started = False
        self._release()


#: Seconds to wait for a Ray cluster's port to answer before giving up (Ray itself retries for minutes).
CONNECT_SECONDS = 5.0


def check_ray_address(address: str) -> None:
    """A clear error, within :data:`CONNECT_SECONDS`, if no Ray cluster can answer at ``address``
    (``HOST:PORT`` or ``ray://HOST:PORT``, which needs ``ray[client]``); ``auto`` and ``local`` are Ray's own.

    Example:
        >>> check_ray_address("ray://nowhere")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: --address ray://nowhere: ...
    """
    import importlib.util
    import socket

    if address in ("auto", "local"):
        return
    target = address
    if address.startswith("ray://"):
        if importlib.util.find_spec("grpc") is None:
            raise MazeplanError(f"--address {address}: a ray:// address needs the Ray Client: pip install "
                                "'ray[client]'")
        target = address[len("ray://"):]
    host, _, port = target.rpartition(":")
    if not (host and port.isdigit() and 0 < int(port) < 65536):
        raise MazeplanError(f"--address {address}: expected HOST:PORT (or ray://HOST:PORT, auto)")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_SECONDS).close()
    except OSError as err:
        reason = err.strerror or (f"no answer in {CONNECT_SECONDS:g} s" if isinstance(err, TimeoutError) else err)
        raise MazeplanError(f"--address {address}: no Ray cluster answers there ({reason})") from None


def make_engine(name: str, workers: int | None = None, address: str | None = None) -> Engine:
    """``inline``, ``local`` or ``ray``."""
    if name == "inline":
        return InlineEngine()
    if name == "local":
        return LocalEngine(workers)
    if name == "ray":
        return RayEngine(address, num_cpus=workers)
    raise MazeplanError(f"unknown engine {name!r}; expected local, ray or inline")
