"""MDP models: the implicit grid MDP, any tabular MDP, and the compact form solvers run on."""

from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.mdp.protocol import MDPLike
from mazeplan.mdp.tabular import TabularMDP

__all__ = ["CompactMDP", "GridMDP", "MDPLike", "TabularMDP"]
