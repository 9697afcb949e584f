"""Where a study's work runs: in this process, a local process pool, or Ray tasks.

A new engine goes here, one module each: a class with ``name``, ``workers``, ``map(fn, items)`` (results in
the order of ``items``) and ``close()`` (:class:`~mazeplan.tune.engines.inline.Engine`; ``check_engine`` in
:mod:`mazeplan.testing` checks one), and its name in :func:`make_engine`. The engines know nothing of
studies, strategies or stores: they run a function over items. Private: ``_lifetime`` (pool workers that die
with their parent) and ``_raywatch`` (a local Ray cluster that goes with the program that started it).
"""

from mazeplan.errors import MazeplanError
from mazeplan.tune.engines.inline import Engine, InlineEngine
from mazeplan.tune.engines.pool import LocalEngine
from mazeplan.tune.engines.ray import RayEngine, check_ray_address


def make_engine(name: str, workers: int | None = None, address: str | None = None) -> Engine:
    """The engine of that name: ``inline``, ``local`` (``workers`` processes, None: automatic) or ``ray``
    (joining ``address``, else a local Ray of ``workers`` CPUs).

    Example:
        >>> make_engine("inline").name
        'inline'
    """
    if name == "inline":
        return InlineEngine()
    if name == "local":
        return LocalEngine(workers)
    if name == "ray":
        return RayEngine(address, num_cpus=workers)
    raise MazeplanError(f"unknown engine {name!r}; expected local, ray or inline")


__all__ = ["Engine", "InlineEngine", "LocalEngine", "RayEngine", "check_ray_address", "make_engine"]
