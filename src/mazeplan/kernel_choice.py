"""Which implementation of a compiled module runs: numba's, or its plain-numpy twin ``NAME_np``.

Importing numba and loading compiled kernels from its cache costs more than a small problem's
whole run on the twins (tenths of a second), but the twins are about 4x (24 x 24) to 10x (70 x 70)
slower a solve, so the choice goes by the work a call will do: a small problem takes the twin unless
the caller expects to solve it many times (:func:`expecting`: a study's budget, a table's points).
The choice depends on the problem's size and the declared count alone (never on what this process
loaded before), so the same problem gives the same bits in every process, worker and resumed run that
declares the same count; ``MAZEPLAN_KERNELS`` overrides. Each twin has the compiled module's
functions with the same arguments and results, and the same tests run both.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from types import ModuleType

from mazeplan.errors import MazeplanError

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

#: Values of ``MAZEPLAN_KERNELS``: ``auto`` (:func:`choose`'s rule), ``compiled`` or ``numpy`` (always).
CHOICES = ("auto", "compiled", "numpy")


@contextmanager
def expecting(solves: int) -> Iterator[None]:
    """Within the block, each problem counts as solved ``solves`` times (a study's budget, a table's
    points), so :func:`choose` takes the compiled kernels when that work repays their start-up.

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


def choose(module: str, size: int) -> ModuleType:
    """The compiled module ``module`` (a full name) or its twin ``module + "_np"`` for a problem of
    ``size`` states: the twin while ``size`` is at most :data:`NUMPY_MAX` and ``size`` times the expected
    solves (:func:`expecting`) at most :data:`NUMPY_WORK`.

    Example:
        >>> choose("mazeplan.bfs", 10**9).__name__ if os.environ.get("MAZEPLAN_KERNELS") != "numpy" else "mazeplan.bfs"
        'mazeplan.bfs'
    """
    return importlib.import_module(module if compiled(size) else module + "_np")


def compiled(size: int) -> bool:
    """Whether :func:`choose` takes the compiled modules for a problem of ``size`` states.

    Example:
        >>> compiled(10**9) == (os.environ.get("MAZEPLAN_KERNELS") != "numpy")
        True
    """
    chosen = os.environ.get("MAZEPLAN_KERNELS", "auto")
    if chosen not in CHOICES:
        raise MazeplanError(f"MAZEPLAN_KERNELS must be one of {', '.join(CHOICES)}, got {chosen!r}")
    small = size <= NUMPY_MAX and size * _SOLVES.get() <= NUMPY_WORK
    return not (chosen == "numpy" or (chosen == "auto" and small))
