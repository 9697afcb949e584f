"""Solution: what a solver returns, and the warning it gives when it stopped short (``converged=False``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mazeplan.jupyter import NotebookHTML


class ConvergenceWarning(UserWarning):
    """A solver stopped at its iteration limit before its stopping rule was met (its solution has
    ``converged=False``)."""


@dataclass(frozen=True, eq=False)
class Solution(NotebookHTML):
    """Values and policy of a solved MDP, with how the solver got there.

    Attributes:
        values: Value of each state; 0 at terminal states, -inf (gamma = 1 only) at states
            that cannot surely reach a terminal state.  # [S] float64
        policy: Chosen action of each state; -1 at terminal states and at states with value -inf.  # [S] int64
        iterations: Policy-improvement steps (policy iteration) or sweeps (value iteration).
        sweeps: Bellman backups per state, summed over the run (evaluation and improvement sweeps;
            an exact linear solve counts none).
        residuals: Largest change (VI) or Bellman residual (PI, MPI) after each iteration.  # [iterations]
        converged: Whether the stopping rule was met before the iteration limit.
        seconds: Wall time of the solve.
        unreachable: States that cannot surely reach a terminal state.  # [S] bool
        algorithm: Which solver produced it.
    """

    values: np.ndarray  # [S]
    policy: np.ndarray  # [S]
    iterations: int
    sweeps: int
    residuals: np.ndarray  # [iterations]
    converged: bool
    seconds: float
    unreachable: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))  # [S]
    algorithm: str = ""

