"""Argument types and option groups shared by several subcommands.

Groups: :func:`add_problem_options` (which maze cells are start and goal), :func:`add_model_options`
(rewards, dynamics, discount). A subcommand adds the groups it needs and its own; a new option
goes into the group it belongs to. Nothing here imports numpy or the solvers at import time.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from mazeplan.errors import MazeplanError

if TYPE_CHECKING:
    from mazeplan.dynamics import Dynamics
    from mazeplan.maze import Maze
    from mazeplan.rewards import RewardPolicy

#: Help of a command's maze argument.
MAZE_HELP = ("maze file: mazeplan text (.txt or any other suffix), .json, Moving AI .map, a ROS map .yaml, or - "
             "for mazeplan text or JSON on standard input")
#: Suffixes whose moves default to 8-connected (the Moving AI benchmark's rule).
EIGHT_CONNECTED_SUFFIXES = (".map",)
#: ROS maps (as :data:`mazeplan.formats.ros.SUFFIXES`; not imported, to keep ``--help`` free of numpy): 8-connected
#: without corner cutting by default, the moves of robots' grid planners (Nav2's NavFn and Smac 2D).
ROS_SUFFIXES = (".yaml", ".yml")


def cell(text: str) -> tuple[int, int]:
    """Parse ``R,C`` (whole numbers; negative ones are refused later, by the maze, with its size).

    Example:
        >>> cell("3,-1")
        (3, -1)
    """
    try:
        r, c = (int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected ROW,COL (two whole numbers), got {text!r}") from None
    return (r, c)


def named_number(text: str) -> tuple[str, float]:
    """Parse ``NAME=VALUE``.

    Example:
        >>> named_number("oil=-5")
        ('oil', -5.0)
    """
    name, sep, value = text.partition("=")
    try:
        if not sep or not name:
            raise ValueError
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=NUMBER, got {text!r}") from None


def whole(minimum: int | None) -> Any:
    """An argparse type: a whole number >= ``minimum`` (None: any, the command states its own limit).

    Example:
        >>> whole(0)("7")
        7
    """
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if minimum is not None and value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        return value

    parse.__name__ = "whole number"
    return parse


def add_problem_options(p: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Start and goal: from the maze, given as cells, or from a Moving AI scenario (the group, returned)."""
    g = p.add_argument_group("start and goal")
    g.add_argument("--start", type=cell, metavar="R,C", help="override the start cell")
    g.add_argument("--goal", type=cell, metavar="R,C", help="override the goal cell")
    g.add_argument("--scen", help="Moving AI .scen file (start and goal for a .map)")
    g.add_argument("--scen-index", type=whole(0), metavar="K", help="problem line of --scen (0 = first; default 0)")
    return g


def add_model_options(p: argparse.ArgumentParser) -> None:
    """Reward, dynamics and discount options."""
    g = p.add_argument_group("model")
    g.add_argument("--gamma", type=float, default=0.95, help="discount factor in (0, 1] (default 0.95)")
    g.add_argument("--connectivity", type=int, choices=(4, 8),
                   help="4 or 8 moves (default 8 for a Moving AI .map, with --scen or on a ROS map .yaml, else 4)")
    g.add_argument("--preset", choices=("low_penalty", "high_penalty"), help="start from a reward preset")
    g.add_argument("--reward-step", type=float, help="reward per unit of move length (default -1)")
    g.add_argument("--reward-goal", type=float, help="reward on entering the goal (default 200)")
    g.add_argument("--reward-wall", type=float, help="reward for bumping into a wall (default -1)")
    from mazeplan.terrain import Legend

    built_in = [t for t in Legend.default().terrains if t.passable]
    penalties = ", ".join(f"{t.name} {t.penalty:g}" for t in built_in if t.penalty)
    slips = ", ".join(f"{t.name} {t.slip:g}" for t in built_in if t.slip)
    g.add_argument("--penalty", type=named_number, action="append", default=[], metavar="NAME=R",
                   help=f"reward on entering terrain NAME (repeatable; default: the --preset's, else the terrain's "
                   f"own: {penalties}, others 0 or as their file declares)")
    g.add_argument("--slip", type=named_number, action="append", default=[], metavar="NAME=P",
                   help=f"slip probability on terrain NAME (repeatable; default: the terrain's own: {slips}, "
                   "others 0 or as their file declares)")
    g.add_argument("--slip-model", choices=("sideways", "uniform"), default="sideways",
                   help="where a slip goes: to the perpendicular sides (default) or any other direction")
    g.add_argument("--deterministic", action="store_true", help="no slip anywhere unless set by --slip")


def scen_index_of(args: argparse.Namespace) -> int:
    """``--scen-index`` (default 0), refused without ``--scen``: it would be ignored."""
    if args.scen_index is not None and args.scen is None:
        raise MazeplanError(f"--scen-index {args.scen_index} needs --scen FILE (the scenario file it indexes)")
    return 0 if args.scen_index is None else int(args.scen_index)


def check_model_options_need(args: argparse.Namespace, partner: str, given: bool) -> None:
    """Refuse the model options (rewards, dynamics, discount) set away from their defaults without ``partner``,
    the option that makes them matter (``show --gamma 5`` without ``--path``): they would be ignored."""
    if given:
        return
    probe = argparse.ArgumentParser(add_help=False)
    add_model_options(probe)
    for dest, default in vars(probe.parse_args([])).items():
        if getattr(args, dest, default) != default:
            raise MazeplanError(f"--{dest.replace('_', '-')} needs {partner}: without it nothing is solved and the "
                                "value would be ignored")


def connectivity_of(args: argparse.Namespace) -> tuple[int, str]:
    """(connectivity, why): the flag if given, else 8 for a Moving AI map or a ROS map, else 4."""
    if args.connectivity is not None:
        return args.connectivity, "--connectivity"
    if args.maze.endswith(EIGHT_CONNECTED_SUFFIXES) or getattr(args, "scen", None) is not None:
        return 8, "the default for Moving AI maps; --connectivity 4 to change"
    if args.maze.endswith(ROS_SUFFIXES):
        return 8, "the default for ROS maps, as robots' grid planners move; --connectivity 4 to change"
    return 4, "the default; --connectivity 8 for diagonals"


def rewards_from(args: argparse.Namespace) -> RewardPolicy:
    """The RewardPolicy the options describe."""
    from mazeplan.rewards import RewardPolicy

    base = RewardPolicy.preset(args.preset) if args.preset else RewardPolicy()
    return RewardPolicy(
        step=base.step if args.reward_step is None else args.reward_step,
        goal=base.goal if args.reward_goal is None else args.reward_goal,
        wall_bump=base.wall_bump if args.reward_wall is None else args.reward_wall,
        penalty={**base.penalty, **dict(args.penalty)},
        name=base.name,
    )


def dynamics_from(args: argparse.Namespace) -> Dynamics:
    """The Dynamics the options describe."""
    from mazeplan.dynamics import Dynamics

    return Dynamics(connectivity=connectivity_of(args)[0], slip=dict(args.slip), slip_model=args.slip_model,
                    deterministic_all=args.deterministic)


def check_terrain_options(args: argparse.Namespace, maze: Maze) -> None:
    """Refuse ``--penalty`` and ``--slip`` on terrain that is never entered (walls): they would be ignored."""
    for flag, pairs in (("--penalty", args.penalty), ("--slip", args.slip)):
        for name, _ in pairs:
            terrain = maze.legend.terrains[maze.legend.code(name)]
            if not terrain.passable:
                raise MazeplanError(f"{flag} {name}=...: {name} is impassable, so it is never entered and the "
                                    f"value would be ignored" + ("; --reward-wall sets the reward for bumping "
                                                                 "into it" if flag == "--penalty" else ""))


def check_gamma(gamma: float) -> float:
    """gamma, or a clear error.

    Example:
        >>> check_gamma(0.0)
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: --gamma must be in (0, 1], got 0.0
    """
    if not (math.isfinite(gamma) and 0.0 < gamma <= 1.0):
        raise MazeplanError(f"--gamma must be in (0, 1], got {gamma}")
    return gamma
