"""MDP models: the implicit grid MDP, any tabular MDP, and the compact form solvers run on.

``TabularMDP`` (and with it scipy.sparse) is imported on first use: solving a maze needs neither.
"""

from typing import TYPE_CHECKING, Any

from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.mdp.protocol import MDPLike

if TYPE_CHECKING:
    from mazeplan.mdp.tabular import TabularMDP

__all__ = ["CompactMDP", "GridMDP", "MDPLike", "TabularMDP"]


def __getattr__(name: str) -> Any:
    if name == "TabularMDP":
        from mazeplan.mdp.tabular import TabularMDP

        return TabularMDP
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
