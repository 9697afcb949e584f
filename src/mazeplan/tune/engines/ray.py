"""Ray tasks, on a local Ray this engine starts (watched, see :mod:`mazeplan.tune.engines._raywatch`) or a
cluster it joins; a task whose worker dies is retried by Ray."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Callable, Sequence
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.engines._raywatch import adopt, release, start_watchdog, sweep_dead_sessions


class RayEngine:
    """Ray tasks (``pip install mazeplan[ray]``); starts a local Ray unless one is running or ``address`` is given.

    A task whose worker dies is retried by Ray (``max_retries``). A local Ray it starts has no dashboard
    and a watchdog (:mod:`mazeplan.tune.engines._raywatch`): killed, this process takes that cluster with it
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
