"""Every compiled (numba) kernel of mazeplan (internal), beside its plain-numpy twin, and the one picker.

:mod:`~mazeplan._kernels.bellman` (Bellman sweeps, improvement, chain evaluation),
:mod:`~mazeplan._kernels.blocks` (strong components and block-exact evaluation),
:mod:`~mazeplan._kernels.graph` (Dijkstra to the terminals, goal-directed policies),
:mod:`~mazeplan._kernels.upstream` (reverse adjacency, states upstream of a change),
:mod:`~mazeplan._kernels.pattern` (the sparsity pattern of the kept factorization),
:mod:`~mazeplan._kernels.local` (searches over a grid's neighbourhoods for replanning),
:mod:`~mazeplan._kernels.bfs` (breadth-first search on a grid) and
:mod:`~mazeplan._kernels.horizon` (a policy's state distribution pushed over a finite horizon);
each ``NAME_np`` beside them is the numpy twin of ``NAME``: the same functions with the same
arguments and results, run by the same tests. Kernels import nothing from mazeplan but
:mod:`mazeplan.jitcache` and this package; every package of mazeplan may use this one (a private
package of mazeplan itself, not of one of its packages).

:func:`pick` chooses between a kernel and its twin. Importing numba and loading compiled kernels from
its cache costs more than a small problem's whole run on the twins (tenths of a second), but the twins
are about 4x (24 x 24) to 10x (70 x 70) slower a solve, so the choice goes by the work a call will do:
a small problem takes the twin unless the caller expects to solve it many times (:func:`expecting`: a
study's budget, a table's points). The choice depends on the problem's size and the declared count
alone (never on what this process loaded before), so the same problem gives the same bits in every
process, worker and resumed run that declares the same count; ``MAZEPLAN_KERNELS`` overrides.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from types import ModuleType
from typing import Literal, get_args

from mazeplan.errors import MazeplanError

#: The kernels :func:`pick` chooses among: each a compiled module of this package with its twin ``NAME_np``.
Kernel = Literal["bellman", "bfs", "blocks", "graph", "horizon", "local", "pattern", "upstream"]
KERNELS: tuple[str, ...] = get_args(Kernel)

#: Problems of at most this many states (or cells) run on the numpy twins: a 64 x 64 maze
#: (4,096 cells) solves on the twins in less time than importing numba
#: takes (``benchmarks/startup.py``). Not higher: the twins' Python lists use more memory per state than
#: :func:`mazeplan.limits.estimate_for` allows for (1.3x its estimate at 8,100 states, tests/test_limits.py).
NUMPY_MAX = 5_000

#: Work (states times the solves a caller expects, :func:`expecting`) up to which a small problem still takes
#: the twins: where the compiled kernels' start-up (about 0.35 s: numba's import and the cached kernels' load)
#: is repaid (``benchmarks/kernel_choice.py``: 48 x 48 after about 16-20 solves, 24 x 24 after about 100).
NUMPY_WORK = 40_000

_SOLVES: ContextVar[int] = ContextVar("mazeplan_expected_solves", default=1)

#: Values of ``MAZEPLAN_KERNELS``: ``auto`` (:func:`pick`'s rule), ``compiled`` or ``numpy`` (always).
CHOICES = ("auto", "compiled", "numpy")


@contextmanager
def expecting(solves: int) -> Iterator[None]:
    """Within the block, each problem counts as solved ``solves`` times (a study's budget, a table's
    points), so :func:`pick` takes the compiled kernels when that work repays their start-up.

    Example:
        >>> with expecting(10_800):
        ...     work = expected_solves()
        >>> work, expected_solves()
        (10800, 1)
    """
    token = _SOLVES.set(max(1, int(solves)))
    try:
        yield
    finally:
        _SOLVES.reset(token)


def expected_solves() -> int:
    """The count declared by the innermost :func:`expecting` block (1 outside any)."""
    return _SOLVES.get()


def pick(name: Kernel, size: int) -> ModuleType:
    """The kernel ``name`` (one of :data:`KERNELS`) for a problem of ``size`` states (or cells): its numpy
    twin while ``size`` is at most :data:`NUMPY_MAX` and ``size`` times the expected solves (:func:`expecting`)
    at most :data:`NUMPY_WORK`, else the compiled module; ``MAZEPLAN_KERNELS`` (:data:`CHOICES`) overrides.

    Example:
        >>> numpy_only = os.environ.get("MAZEPLAN_KERNELS") == "numpy"
        >>> pick("graph", 10**6).__name__ == ("mazeplan._kernels.graph_np" if numpy_only else "mazeplan._kernels.graph")
        True
    """
    if name not in KERNELS:
        raise MazeplanError(f"no kernel {name!r}; the kernels are {', '.join(KERNELS)}")
    return importlib.import_module(f"{__name__}.{name}{'' if compiled(size) else '_np'}")


def compiled(size: int) -> bool:
    """Whether :func:`pick` takes the compiled kernels (not the twins) for a problem of ``size`` states.

    Example:
        >>> compiled(10**9) == (os.environ.get("MAZEPLAN_KERNELS") != "numpy")
        True
    """
    chosen = os.environ.get("MAZEPLAN_KERNELS", "auto")
    if chosen not in CHOICES:
        raise MazeplanError(f"MAZEPLAN_KERNELS must be one of {', '.join(CHOICES)}, got {chosen!r}")
    small = size <= NUMPY_MAX and size * _SOLVES.get() <= NUMPY_WORK
    return not (chosen == "numpy" or (chosen == "auto" and small))


__all__ = ["CHOICES", "KERNELS", "NUMPY_MAX", "NUMPY_WORK", "Kernel", "compiled", "expected_solves", "expecting",
           "pick"]
