"""The solvers' engine (internal): what every solver shares below the public API.

:mod:`~mazeplan.solve._engine.prepare` (the compact MDP, its reachability and sweep order),
:mod:`~mazeplan.solve._engine.columns` (many value columns solved at once),
:mod:`~mazeplan.solve._engine.reachability`, :mod:`~mazeplan.solve._engine.structured` and
:mod:`~mazeplan.solve._engine.factored` (exact evaluation block by block, and the kept factorization),
:mod:`~mazeplan.solve._engine.wellposed` (the check before solving) and
:mod:`~mazeplan.solve._engine.threads`. It imports only :mod:`mazeplan._kernels` from ``solve``,
besides the result type :mod:`mazeplan.solve.solution`.
"""
