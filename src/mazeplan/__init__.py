"""mazeplan: path planning on grid maps with dynamic programming, and reward-design auto-tuning."""

from mazeplan.dynamics import Dynamics
from mazeplan.errors import FormatError, MazeplanError
from mazeplan.formats import format_text, load_maze, parse_text, save_maze
from mazeplan.generate import multi_lane, multi_modal, perfect, rooms
from mazeplan.maze import Maze
from mazeplan.mdp import GridMDP, TabularMDP
from mazeplan.planning import Plan, plan
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import (
    ConvergenceWarning,
    ModifiedPolicyIteration,
    PolicyIteration,
    Solution,
    ValueIteration,
    evaluate_policy,
)
from mazeplan.terrain import Legend, Terrain

__version__ = "0.1.0"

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
    "rooms",
    "save_maze",
]
