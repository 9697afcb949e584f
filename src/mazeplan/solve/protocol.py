"""The Solver protocol: the one contract of a solver, what ``plan()``, the tuner
(:class:`~mazeplan.tune.scenario.Scenario`'s ``planner``) and :func:`mazeplan.testing.check_solver` take, and
what a user implements to bring a solver of their own. mazeplan's own solvers meet it
(:class:`~mazeplan.solve.dynamic_programming.DynamicProgramming` is their shared settings)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from mazeplan.mdp.protocol import MDPLike
    from mazeplan.solve.solution import Solution


@runtime_checkable
class Solver(Protocol):
    """Anything that solves an MDP: a name for tables and ``solve``.

    Example:
        >>> from mazeplan import PolicyIteration, ValueIteration
        >>> all(isinstance(s, Solver) for s in (PolicyIteration(), ValueIteration()))
        True
    """

    @property
    def name(self) -> str:
        """Short label for tables."""
        ...

    def solve(self, mdp: MDPLike, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        """Solve one MDP, optionally warm-started ([S] policy, [S] values)."""
        ...
