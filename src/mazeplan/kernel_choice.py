"""Which implementation of a compiled module runs: numba's, or its plain-numpy twin ``NAME_np``.

Importing numba and loading compiled kernels from its cache costs more than a small problem's
whole run on the twins (tenths of a second), so a small problem takes the twin; the choice depends on
the problem's size alone (never on what this process loaded before), so the same problem gives the
same bits in every process, worker and resumed run; ``MAZEPLAN_KERNELS`` overrides. Each twin has the compiled module's
functions with the same arguments and results, and the same tests run both.
"""

from __future__ import annotations

import contextlib
import contextvars
import importlib
import os
from collections.abc import Iterator
from types import ModuleType

from mazeplan.errors import MazeplanError

#: Problems of at most this many states (or cells) run on the numpy twins: a 64 x 64 maze
#: (4,096 cells) solves on the twins in less time than importing numba
#: takes (``benchmarks/startup.py``). Not higher: the twins' Python lists use more memory per state than
#: :func:`mazeplan.limits.estimate_for` allows for (1.3x its estimate at 8,100 states, tests/test_limits.py).
NUMPY_MAX = 5_000

#: Values of ``MAZEPLAN_KERNELS``: ``auto`` (:func:`choose`'s rule), ``compiled`` or ``numpy`` (always).
CHOICES = ("auto", "compiled", "numpy")


_AT_LEAST: contextvars.ContextVar[int] = contextvars.ContextVar("mazeplan_kernel_size", default=0)


@contextlib.contextmanager
def sized_as(size: int) -> Iterator[None]:
    """Within it, :func:`choose` takes every problem to have at least ``size`` states: a small part of a large
    problem (a replanner's region of a large grid) runs on the kernels the whole would (still a choice by the
    problem's size alone).

    Example:
        >>> with sized_as(10**9):
        ...     choose("mazeplan.bfs", 1).__name__ if os.environ.get("MAZEPLAN_KERNELS") != "numpy" else "mazeplan.bfs"
        'mazeplan.bfs'
    """
    token = _AT_LEAST.set(size)
    try:
        yield
    finally:
        _AT_LEAST.reset(token)


def choose(module: str, size: int) -> ModuleType:
    """The compiled module ``module`` (a full name) or its twin ``module + "_np"`` for a problem of
    ``size`` states: the twin while ``size`` is at most :data:`NUMPY_MAX`.

    Example:
        >>> choose("mazeplan.bfs", 10**9).__name__ if os.environ.get("MAZEPLAN_KERNELS") != "numpy" else "mazeplan.bfs"
        'mazeplan.bfs'
    """
    chosen = os.environ.get("MAZEPLAN_KERNELS", "auto")
    if chosen not in CHOICES:
        raise MazeplanError(f"MAZEPLAN_KERNELS must be one of {', '.join(CHOICES)}, got {chosen!r}")
    small = max(size, _AT_LEAST.get()) <= NUMPY_MAX
    if chosen == "numpy" or (chosen == "auto" and small):
        return importlib.import_module(module + "_np")
    return importlib.import_module(module)
