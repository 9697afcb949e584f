"""What every solver does first: get the compact MDP, find the states to update."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve.reachability import Reach, analyse


class ConvergenceWarning(UserWarning):
    """A solver stopped at its iteration limit before its stopping rule was met."""


def as_compact(mdp: Any) -> CompactMDP:
    """The compact form of a GridMDP, TabularMDP or CompactMDP."""
    if isinstance(mdp, CompactMDP):
        return mdp
    if hasattr(mdp, "compact"):
        return mdp.compact()  # type: ignore[no-any-return]
    raise MazeplanError(f"expected a GridMDP, TabularMDP or CompactMDP, got {type(mdp).__name__}")


@dataclass(frozen=True, eq=False)
class Prepared:
    """A compact MDP with its reachability analysis and the states a sweep updates.

    Attributes:
        mdp: The compact MDP.
        reach: Reachability analysis (proper states, goal-directed policy).
        active: States updated by sweeps: non-terminal, and proper when gamma = 1.  # [n] int64
        unreachable: States that cannot surely reach a terminal state.  # [S] bool
    """

    mdp: CompactMDP
    reach: Reach
    active: np.ndarray  # [n]
    unreachable: np.ndarray  # [S]

    def initial_values(self) -> np.ndarray:
        """0 everywhere, -inf on unreachable states when gamma = 1."""
        values = np.zeros(self.mdp.n_states)
        if self.mdp.discount == 1.0:
            values[self.unreachable] = -np.inf
        return values

    def finish_policy(self, policy: np.ndarray) -> np.ndarray:
        """-1 where no action is meaningful (terminal states; unreachable ones when gamma = 1)."""
        out = policy.astype(np.int64, copy=True)
        out[self.mdp.terminal] = -1
        if self.mdp.discount == 1.0:
            out[self.unreachable] = -1
        return out


def prepare(mdp: Any) -> Prepared:
    """Analyse an MDP before solving it."""
    compact = as_compact(mdp)
    reach = analyse(compact)
    unreachable = ~reach.proper
    if compact.discount == 1.0:
        if not reach.proper.any():
            raise MazeplanError("with gamma = 1 some terminal state must be reachable; none is")
        active = np.flatnonzero(reach.proper & ~compact.terminal)
    else:
        active = np.flatnonzero(~compact.terminal)
    return Prepared(compact, reach, active.astype(np.int64), unreachable)


def check_positive(name: str, value: float) -> None:
    """A clear error unless value > 0 and finite."""
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
        raise MazeplanError(f"{name} must be a positive number, got {value!r}")


def warn_not_converged(algorithm: str, limit: int, residual: float) -> None:
    """Say loudly that a solver hit its limit."""
    warnings.warn(f"{algorithm} stopped after {limit} iterations without converging "
                  f"(last residual {residual:.3g}); raise max_iter or check the MDP", ConvergenceWarning, stacklevel=3)
