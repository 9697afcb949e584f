"""The solvers' engine (internal): what every solver shares below the public API.

:mod:`~mazeplan.solve._engine.prepare` (the compact MDP, its reachability and sweep order),
:mod:`~mazeplan.solve._engine.columns` (many value columns solved at once, and the
:class:`~mazeplan.solve._engine.columns.Loop` hook a solver hands the engine),
:mod:`~mazeplan.solve._engine.loops` (the loops of policy iteration, value iteration and modified policy
iteration, each a record of a public solver's settings),
:mod:`~mazeplan.solve._engine.reachability`, :mod:`~mazeplan.solve._engine.structured` and
:mod:`~mazeplan.solve._engine.factored` (exact evaluation block by block, and the kept factorization),
:mod:`~mazeplan.solve._engine.bounded_values` (the proof before solving that the values are bounded and
defined, or the cycle that breaks it) and :mod:`~mazeplan.solve._engine.threads`. It imports nothing public
from ``solve`` but the result types of :mod:`mazeplan.solve.solution` (below it), and never calls back into a
public solver; the kernels are :mod:`mazeplan._kernels`.
"""
