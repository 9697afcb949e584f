"""What a solver can take (:class:`MDPLike`) and the capabilities an MDP may declare beside it."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from mazeplan.mdp.compact import CompactMDP
    from mazeplan.rewards import RewardPolicy


@runtime_checkable
class MDPLike(Protocol):
    """An MDP that gives its compact form (:class:`~mazeplan.mdp.compact.CompactMDP`): a
    :class:`~mazeplan.mdp.grid.GridMDP`, a :class:`~mazeplan.mdp.tabular.TabularMDP`, a
    CompactMDP itself, or a user's own type.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> isinstance(GridMDP(parse_text("S.G")), MDPLike)
        True
    """

    def compact(self) -> CompactMDP:
        """The compact form the solvers run on."""
        ...


@runtime_checkable
class CellMDP(Protocol):
    """An MDP whose states are grid cells: messages about a state name its cell."""

    def cell_of(self, state: int) -> tuple[int, int]:
        """(row, col) of a state."""
        ...


@runtime_checkable
class RewardDesignMDP(Protocol):
    """An MDP whose rewards come from a :class:`~mazeplan.rewards.RewardPolicy` (what
    :func:`~mazeplan.solve.batch.solve_batch` needs to take reward policies, not only arrays)."""

    def expected_rewards(self, rewards: RewardPolicy | None = None) -> np.ndarray:
        """Expected reward of each (state, action).  # [S, A]"""
        ...


def state_label(mdp: Any) -> Callable[[int], object] | None:
    """How messages name a state of ``mdp``: its cell for a :class:`CellMDP`, else None (``state N``).

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> state_label(GridMDP(parse_text("S.G")))(1)
        (0, 1)
    """
    return mdp.cell_of if isinstance(mdp, CellMDP) else None
