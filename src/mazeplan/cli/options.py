"""Argument types and option groups shared by several subcommands."""

from __future__ import annotations

import argparse

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.rewards import RewardPolicy


def cell(text: str) -> Cell:
    """Parse ``R,C``."""
    try:
        r, c = (int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected ROW,COL, got {text!r}") from None
    return (r, c)


def named_number(text: str) -> tuple[str, float]:
    """Parse ``NAME=VALUE``."""
    name, sep, value = text.partition("=")
    try:
        if not sep or not name:
            raise ValueError
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=NUMBER, got {text!r}") from None


def add_model_options(p: argparse.ArgumentParser) -> None:
    """Reward, dynamics and discount options."""
    g = p.add_argument_group("model")
    g.add_argument("--gamma", type=float, default=0.95, help="discount factor in (0, 1] (default 0.95)")
    g.add_argument("--connectivity", type=int, choices=(4, 8), default=4, help="4 or 8 moves (default 4)")
    g.add_argument("--preset", choices=("low_penalty", "high_penalty"), help="start from a reward preset")
    g.add_argument("--reward-step", type=float, help="reward per unit of move length (default -1)")
    g.add_argument("--reward-goal", type=float, help="reward on entering the goal (default 200)")
    g.add_argument("--reward-wall", type=float, help="reward for bumping into a wall (default -1)")
    g.add_argument("--penalty", type=named_number, action="append", default=[], metavar="NAME=R",
                   help="reward on entering terrain NAME (repeatable)")
    g.add_argument("--slip", type=named_number, action="append", default=[], metavar="NAME=P",
                   help="slip probability on terrain NAME (repeatable)")
    g.add_argument("--slip-model", choices=("sideways", "uniform"), default="sideways",
                   help="where a slip goes: to the perpendicular sides (default) or any other direction")
    g.add_argument("--deterministic", action="store_true", help="no slip anywhere unless set by --slip")


def rewards_from(args: argparse.Namespace) -> RewardPolicy:
    """The RewardPolicy the options describe."""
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
    return Dynamics(connectivity=args.connectivity, slip=dict(args.slip), slip_model=args.slip_model,
                    deterministic_all=args.deterministic)


def check_gamma(gamma: float) -> float:
    """gamma, or a clear error."""
    if not 0.0 < gamma <= 1.0:
        raise MazeplanError(f"--gamma must be in (0, 1], got {gamma}")
    return gamma
