"""Every compiled (numba) kernel of the solvers (internal), beside its plain-numpy twin.

:mod:`~mazeplan.solve._kernels.bellman` (Bellman sweeps, improvement, chain evaluation),
:mod:`~mazeplan.solve._kernels.blocks` (strong components and block-exact evaluation),
:mod:`~mazeplan.solve._kernels.graph` (Dijkstra to the terminals, goal-directed policies),
:mod:`~mazeplan.solve._kernels.upstream` (reverse adjacency, states upstream of a change),
:mod:`~mazeplan.solve._kernels.pattern` (the sparsity pattern of the kept factorization),
:mod:`~mazeplan.solve._kernels.local` (searches over a grid's neighbourhoods for replanning);
each ``NAME_np`` beside them is the numpy twin of ``NAME``: the same functions with the same
arguments and results, run by the same tests. :func:`pick` chooses between them, so a small
problem never imports numba (:mod:`mazeplan.kernel_choice` holds the rule). Kernels import nothing from
mazeplan but :mod:`mazeplan.jitcache` (and this package, :mod:`mazeplan.kernel_choice`).
"""

from __future__ import annotations

from types import ModuleType

from mazeplan.kernel_choice import NUMPY_MAX, choose


def pick(name: str, n_states: int) -> ModuleType:
    """The kernel module ``name`` (``"bellman"``, ``"blocks"``, ...) for a problem of ``n_states`` states:
    its numpy twin while the problem is small (at most :data:`~mazeplan.kernel_choice.NUMPY_MAX` states),
    else the compiled one (:func:`mazeplan.kernel_choice.choose`).

    Example:
        >>> import os
        >>> numpy_only = os.environ.get("MAZEPLAN_KERNELS") == "numpy"
        >>> pick("graph", 10**6).__name__ == ("mazeplan.solve._kernels.graph_np" if numpy_only else
        ...                                   "mazeplan.solve._kernels.graph")
        True
    """
    return choose(f"{__name__}.{name}", n_states)


__all__ = ["NUMPY_MAX", "pick"]
