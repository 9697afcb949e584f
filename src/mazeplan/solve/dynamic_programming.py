"""The settings mazeplan's own solvers share, and how they reach the engine.

:class:`DynamicProgramming` is a frozen config that meets the :class:`~mazeplan.solve.protocol.Solver`
contract; what :func:`~mazeplan.solve.batch.solve_batch` takes besides (many reward columns of one MDP
solved at once). Each solver hands the engine (:mod:`mazeplan.solve._engine`) a record of its settings
through its private ``_loop()``; nothing of the engine appears in a public signature.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine.prepare import check_order, check_positive

if TYPE_CHECKING:
    from mazeplan.mdp.protocol import MDPLike
    from mazeplan.solve.solution import Solution


@dataclass(frozen=True, kw_only=True)
class DynamicProgramming:
    """What mazeplan's solvers share (a frozen config; the result never lives on it).

    Attributes:
        theta: The stopping tolerance (each solver says on what; ``tol`` is its old name in
            :class:`~mazeplan.solve.ValueIteration` and :class:`~mazeplan.solve.ModifiedPolicyIteration`).
        max_iter: Iteration limit; hitting it warns (:class:`~mazeplan.solve.ConvergenceWarning`) and sets
            ``converged=False``.
        tie_tol: Policy improvement keeps the current action unless another is better by more than this
            (relative to ``max(1, |Q|)``).
        order: Sweep order, ``"index"`` or ``"goal"`` (see :data:`~mazeplan.solve._engine.prepare.ORDERS`).

    Example:
        >>> from mazeplan import GridMDP, ValueIteration, parse_text
        >>> solver = ValueIteration()
        >>> isinstance(solver, DynamicProgramming), solver.solve(GridMDP(parse_text("S.G"))).converged
        (True, True)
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
        return cl.solve_one(self._loop(), mdp, initial_policy, initial_values)

    def _loop(self) -> cl.Loop:
        """The engine's record of these settings (internal: what the engine runs on prepared columns)."""
        raise NotImplementedError
