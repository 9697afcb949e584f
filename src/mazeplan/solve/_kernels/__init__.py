"""Every compiled (numba) kernel of the solvers (internal), beside its plain-numpy twin.

:mod:`~mazeplan.solve._kernels.bellman` (Bellman sweeps, improvement, chain evaluation),
:mod:`~mazeplan.solve._kernels.blocks` (strong components and block-exact evaluation),
:mod:`~mazeplan.solve._kernels.graph` (Dijkstra to the terminals, goal-directed policies),
:mod:`~mazeplan.solve._kernels.upstream` (reverse adjacency, states upstream of a change),
:mod:`~mazeplan.solve._kernels.pattern` (the sparsity pattern of the kept factorization);
each ``NAME_np`` beside them is the numpy twin of ``NAME``: the same functions with the same
arguments and results, run by the same tests. :func:`pick` chooses between them, so a small
problem never imports numba. Kernels import nothing from mazeplan but :mod:`mazeplan.jitcache`.
"""

from __future__ import annotations

import importlib
import os
import sys
from types import ModuleType

from mazeplan.errors import MazeplanError

#: Problems of at most this many states run on the numpy twins while the compiled kernel is not
#: loaded yet: importing numba and loading the compiled kernels from its cache costs more than the
#: twins' whole solve there (measured by ``benchmarks/kernel_threshold.py``, see its results).
NUMPY_MAX = 10_000

#: Values of ``MAZEPLAN_KERNELS``: ``auto`` (:func:`pick`'s rule), ``compiled`` or ``numpy`` (always).
CHOICES = ("auto", "compiled", "numpy")


def pick(name: str, n_states: int) -> ModuleType:
    """The kernel module ``name`` (``"bellman"``, ``"blocks"``, ...) for a problem of ``n_states`` states:
    its numpy twin while the problem is small (at most :data:`NUMPY_MAX` states) and the compiled
    module is not loaded, else the compiled one. ``MAZEPLAN_KERNELS`` (one of :data:`CHOICES`) overrides.

    Example:
        >>> import os
        >>> pick("graph", 100).__name__ if "MAZEPLAN_KERNELS" not in os.environ else "mazeplan.solve._kernels.graph_np"
        'mazeplan.solve._kernels.graph_np'
    """
    chosen = os.environ.get("MAZEPLAN_KERNELS", "auto")
    if chosen not in CHOICES:
        raise MazeplanError(f"MAZEPLAN_KERNELS must be one of {', '.join(CHOICES)}, got {chosen!r}")
    compiled = f"{__name__}.{name}"
    small = n_states <= NUMPY_MAX and compiled not in sys.modules
    if chosen == "numpy" or (chosen == "auto" and small):
        return importlib.import_module(compiled + "_np")
    return importlib.import_module(compiled)
