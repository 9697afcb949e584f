"""Every compiled (numba) kernel of the solvers (internal), beside its plain-numpy twin.

:mod:`~mazeplan.solve._kernels.bellman` (Bellman sweeps, improvement, chain evaluation),
:mod:`~mazeplan.solve._kernels.blocks` (strong components and block-exact evaluation),
:mod:`~mazeplan.solve._kernels.graph` (Dijkstra to the terminals, goal-directed policies),
:mod:`~mazeplan.solve._kernels.upstream` (reverse adjacency, states upstream of a change),
:mod:`~mazeplan.solve._kernels.pattern` (the sparsity pattern of the kept factorization),
:mod:`~mazeplan.solve._kernels.local` (searches over a grid's neighbourhoods for replanning);
:mod:`~mazeplan.solve._kernels.reference` holds the numpy twins the tests compare them with.
Kernels import nothing from mazeplan but :mod:`mazeplan.jitcache`.
"""
