"""mazeplan's public API, for type checkers; ``__init__.py`` imports each name on first use."""

from .dynamics import Dynamics
from .errors import FormatError, MazeplanError
from .formats import format_text, load_maze, parse_text, save_maze
from .generate import multi_lane, multi_modal, perfect, rooms
from .maze import Maze
from .mdp import GridMDP, TabularMDP
from .planning import Plan, plan
from .replanning import Replanner, ReplanReport, replan, replan_solution
from .rewards import RewardPolicy
from .solve import (
    ConvergenceWarning,
    ModifiedPolicyIteration,
    PolicyIteration,
    Solution,
    ValueIteration,
    evaluate_policy,
)
from .terrain import Legend, Terrain

__version__: str

__all__ = [
    "ConvergenceWarning",
    "Dynamics",
    "FormatError",
    "GridMDP",
    "Legend",
    "Maze",
    "MazeplanError",
    "ModifiedPolicyIteration",
    "Plan",
    "PolicyIteration",
    "ReplanReport",
    "Replanner",
    "RewardPolicy",
    "Solution",
    "TabularMDP",
    "Terrain",
    "ValueIteration",
    "evaluate_policy",
    "format_text",
    "load_maze",
    "multi_lane",
    "multi_modal",
    "parse_text",
    "perfect",
    "plan",
    "replan",
    "replan_solution",
    "rooms",
    "save_maze",
]
