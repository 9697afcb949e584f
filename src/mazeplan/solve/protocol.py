"""The Solver protocol (what ``plan()``, the tuner and :func:`mazeplan.testing.check_solver` need of a solver)
and :class:`DynamicProgramming`, the base of mazeplan's own solvers (what :func:`~mazeplan.solve.batch.solve_batch`
needs besides: solving many reward columns of one prepared MDP at once)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine.prepare import check_order, check_positive

if TYPE_CHECKING:
    from mazeplan.mdp.protocol import MDPLike
    from mazeplan.solve._engine.prepare import Prepared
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


@dataclass(frozen=True, kw_only=True)
class DynamicProgramming:
    """What mazeplan's solvers share (a frozen config; the result never lives on it).

    Attributes:
        theta: The stopping tolerance (each solver says on what).
        max_iter: Iteration limit; hitting it warns (:class:`~mazeplan.solve.ConvergenceWarning`) and sets
            ``converged=False``.
        tie_tol: Policy improvement keeps the current action unless another is better by more than this
            (relative to ``max(1, |Q|)``).
        order: Sweep order, one of :data:`~mazeplan.solve._engine.prepare.ORDERS`.
    """

    theta: float
    max_iter: int
    tie_tol: float = 1e-9
    order: str = "goal"

    def __post_init__(self) -> None:
        check_positive("theta", self.theta)
        check_positive("max_iter", self.max_iter)
        check_order(self.order)

    @property
    def name(self) -> str:
        """Short label for tables."""
        raise NotImplementedError

    def solve(self, mdp: MDPLike, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        """Solve ``mdp`` (GridMDP, TabularMDP or CompactMDP), optionally warm-started ([S] policy, [S] values)."""
        return cl.solve_one(self, mdp, initial_policy, initial_values)

    def run(self, prep: Prepared, cols: cl.Columns, t0: float, seed_values: bool = True) -> list[Solution]:
        """Solve the prepared columns (``t0``: when the solve began; ``seed_values``: no start values were
        given, so a solver sweeping in ``"goal"`` order may start from the start policy's values)."""
        raise NotImplementedError
