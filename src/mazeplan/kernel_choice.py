"""Which implementation of a compiled module runs: numba's, or its plain-numpy twin ``NAME_np``.

Importing numba and loading compiled kernels from its cache costs more than a small problem's
whole run on the twins (tenths of a second), so a small problem takes the twin; the choice depends on
the problem's size alone (never on what this process loaded before), so the same problem gives the
same bits in every process, worker and resumed run; ``MAZEPLAN_KERNELS`` overrides. Each twin has the compiled module's
functions with the same arguments and results, and the same tests run both. Work that solves many small
problems (a study of hundreds of solves) pays the import once and gains from the compiled kernels:
inside :func:`compiled_kernels` the automatic choice is the compiled one at every size.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType

from mazeplan.errors import MazeplanError

#: Problems of at most this many states (or cells) run on the numpy twins: a 64 x 64 maze
#: (4,096 cells) solves on the twins in less time than importing numba
#: takes (``benchmarks/startup.py``). Not higher: the twins' Python lists use more memory per state than
#: :func:`mazeplan.limits.estimate_for` allows for (1.3x its estimate at 8,100 states, tests/test_limits.py).
NUMPY_MAX = 5_000

#: Values of ``MAZEPLAN_KERNELS``: ``auto`` (:func:`choose`'s rule), ``compiled`` or ``numpy`` (always).
CHOICES = ("auto", "compiled", "numpy")

#: Set inside :func:`compiled_kernels`: the automatic choice is the compiled module at every size.
_many_solves = 0


@contextmanager
def compiled_kernels() -> Iterator[None]:
    """Within this block the automatic choice (``MAZEPLAN_KERNELS`` unset or ``auto``) takes the compiled
    kernels whatever the problem's size: for work of many small solves, where one import of numba is
    small beside them (an explicit ``MAZEPLAN_KERNELS=numpy`` still wins). What runs inside depends only
    on the code that asks for it, never on what ran before.

    Example:
        >>> with compiled_kernels():
        ...     inside = choose("mazeplan.bfs", 10).__name__
        >>> inside == ("mazeplan.bfs_np" if os.environ.get("MAZEPLAN_KERNELS") == "numpy" else "mazeplan.bfs")
        True
    """
    global _many_solves
    _many_solves += 1
    try:
        yield
    finally:
        _many_solves -= 1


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
    small = size <= NUMPY_MAX and not _many_solves
    if chosen == "numpy" or (chosen == "auto" and small):
        return importlib.import_module(module + "_np")
    return importlib.import_module(module)
