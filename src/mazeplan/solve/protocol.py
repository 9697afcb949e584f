"""The Solver protocol: what :func:`~mazeplan.solve.batch.solve_batch`, ``plan()`` and
:func:`mazeplan.testing.check_solver` need of a solver."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from mazeplan.mdp.protocol import MDPLike
    from mazeplan.solve._engine.columns import Columns
    from mazeplan.solve._engine.prepare import Prepared
    from mazeplan.solve.solution import Solution


@runtime_checkable
class Solver(Protocol):
    """A frozen solver config. ``solve`` is :func:`~mazeplan.solve._engine.columns.solve_one` over ``run``,
    which solves K reward columns of one prepared MDP (K = 1 for a single solve).

    Attributes:
        order: Sweep order, one of :data:`~mazeplan.solve._engine.prepare.ORDERS`.
        max_iter: Iteration limit; hitting it warns (:class:`~mazeplan.solve._engine.prepare.ConvergenceWarning`).

    Example:
        >>> from mazeplan import PolicyIteration, ValueIteration
        >>> all(isinstance(s, Solver) for s in (PolicyIteration(), ValueIteration()))
        True
    """

    @property
    def order(self) -> str:
        """Sweep order."""
        ...

    @property
    def max_iter(self) -> int:
        """Iteration limit."""
        ...

    @property
    def name(self) -> str:
        """Short label for tables."""
        ...

    def solve(self, mdp: MDPLike, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        """Solve one MDP, optionally warm-started ([S] policy, [S] values)."""
        ...

    def run(self, prep: Prepared, cols: Columns, t0: float, seed: bool = True) -> list[Solution]:
        """Solve the columns (``seed``: start from the start policy's values where the solver
        sweeps in ``"goal"`` order; no start values were given)."""
        ...
