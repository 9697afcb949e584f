"""The MDPLike protocol: anything a solver can take."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from mazeplan.mdp.compact import CompactMDP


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
